#pragma once
// The Editor's background-work machinery: the positions a state will have once its work is done
// (PoseFuture), the record of one posted work (PendingWork), progress reports (ProgressBoard)
// and the in-order worker thread for membranes, parameterizations and fields (JobRunner).

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/edit/jobs/jobs.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/core/types.h"

namespace lapedit {
//! Positions with their normals (null = the mesh's own positions).
struct Pose {
    std::shared_ptr<const MatrixXd> positions, normals;
};

//! The positions a state will have once the work it waits for (a solve, a membrane) is done:
//! that work's result, or, if it failed, what was there before it. Later work (jobs, the
//! starting point of ARAP commits) reads it on the worker threads, so a job posted right after
//! a command sees that command's result, as a replay (which waits for each command) does.
class PoseFuture {
public:
    explicit PoseFuture(Pose known) : done_(true), ok_(true), value_(std::move(known)) {}
    explicit PoseFuture(std::shared_ptr<PoseFuture> before) : before_(std::move(before)) {}

    //! The work ended: its result, or nullopt if it failed. Only the first call counts.
    void finish(std::optional<Pose> result) {
        {
            std::lock_guard lock(mutex_);
            if (done_)
                return;
            done_ = true;
            if (result) {
                ok_ = true;
                value_ = std::move(*result);
                before_.reset();
            }
        }
        ready_.notify_all();
    }

    //! Blocks until the work ended. Only worker threads call it: the UI thread never waits.
    Pose get() {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return done_; });
        if (ok_)
            return value_;
        const std::shared_ptr<PoseFuture> before = before_;
        lock.unlock();
        // A failed work keeps what was before it. That one ended earlier (work is ordered and
        // each work read its own starting point first), so this neither waits nor recurses deep.
        Pose p = before ? before->get() : Pose{};
        lock.lock();
        ok_ = true;
        value_ = p;
        before_.reset();
        return value_;
    }

private:
    std::mutex mutex_;
    std::condition_variable ready_;
    bool done_ = false, ok_ = false;
    Pose value_;
    std::shared_ptr<PoseFuture> before_;
};

//! Marks a PoseFuture failed when the work that should finish it is dropped unfinished
//! (a service shutting down), so nothing waits for it forever.
struct PoseGuard {
    std::shared_ptr<PoseFuture> future;
    ~PoseGuard() {
        if (future)
            future->finish(std::nullopt);
    }
};

//! The last progress report of the Editor's background work, for the progress line.
class ProgressBoard {
public:
    void set(std::string text) {
        std::lock_guard lock(mutex_);
        text_ = std::move(text);
    }
    std::string get() const {
        std::lock_guard lock(mutex_);
        return text_;
    }

private:
    mutable std::mutex mutex_;
    std::string text_;
};

//! One work's Progress: its reports go to the board (the newest report wins, a finished stage
//! clears it); cancel_work() cancels it.
class WorkProgress : public Progress {
public:
    explicit WorkProgress(std::shared_ptr<ProgressBoard> board) : board_(std::move(board)) {}
    void report(std::string_view stage, double fraction, std::string_view detail) override {
        if (fraction >= 1.0) {
            board_->set({});
            return;
        }
        std::string text(stage);
        if (!detail.empty())
            text.append(": ").append(detail);
        board_->set(std::move(text));
    }

private:
    std::shared_ptr<ProgressBoard> board_;
};

//! One piece of posted background work: the states waiting for it hold it in their slot.
struct PendingWork {
    int slot = 0;
    int kind = 0;  //!< the Editor's ProblemKind: whose problem its failure or success decides
    uint64_t origin = 0;               //!< id of the state whose command posted it
    std::shared_ptr<PoseFuture> pose;  //!< positions slot: what later work reads
    //! uv slot: the uvs it made, set on the job thread when it succeeded. Later jobs run on
    //! that thread after it (JobRunner is in order), so a field posted meanwhile reads them.
    std::shared_ptr<const MatrixXd> uv;
    std::shared_ptr<const MatrixXi> uv_faces;
};

//! One worker thread running jobs in order (membranes, parameterizations, fields).
class JobRunner {
public:
    using Job = std::function<JobOutput()>;
    JobRunner() : worker_([this] { run(); }) {}
    ~JobRunner() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        worker_.join();
        for (Item& item : queue_) {
            if (item.work->pose)
                item.work->pose->finish(std::nullopt);  // never run: nothing may wait for it
        }
    }
    void post(std::shared_ptr<PendingWork> work, Job job) {
        std::lock_guard lock(mutex_);
        queue_.push_back({std::move(work), std::move(job)});
        wake_.notify_all();
    }
    std::vector<JobOutput> take() {
        std::lock_guard lock(mutex_);
        return std::exchange(done_, {});
    }
    void wait_idle() {
        std::unique_lock lock(mutex_);
        idle_.wait(lock, [&] { return queue_.empty() && !running_; });
    }

private:
    struct Item {
        std::shared_ptr<PendingWork> work;
        Job job;
    };

    void run();

    std::mutex mutex_;
    std::condition_variable wake_, idle_;
    std::deque<Item> queue_;
    std::vector<JobOutput> done_;
    bool running_ = false, stop_ = false;
    std::thread worker_;
};

}  // namespace lapedit
