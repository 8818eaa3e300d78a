#pragma once

//! \file The steps `lap -batch` runs, each a thin call into engine/geometry. A step reads the
//! options and the current mesh, and queues the files it wants written; lap_batch writes them
//! only after every step succeeded.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "app/lap/lap_options.h"
#include "engine/edit/operations.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit::lap {

//! Prints "lap: <what> <ms> ms" under -v.
class Timer {
public:
    Timer(bool verbose, std::ostream& out) : verbose_(verbose), out_(out) {}
    template <class F>
    auto operator()(const char* what, F&& f) {
        const auto start = std::chrono::steady_clock::now();
        auto finish = [&] {
            if (!verbose_)
                return;
            const std::chrono::duration<double, std::milli> ms =
                std::chrono::steady_clock::now() - start;
            out_ << "lap: " << what << " " << ms.count() << " ms\n";
        };
        if constexpr (std::is_void_v<decltype(f())>) {
            f();
            finish();
        } else {
            auto result = f();
            finish();
            return result;
        }
    }

private:
    bool verbose_;
    std::ostream& out_;
};

//! Progress of the long steps under -v: a line when a stage starts ("lap: eigenpairs:
//! factoring...") and then at most one a second ("lap: arap: iteration 120 of 10000, 12.3 s").
//! Silent without -v.
class LapProgress : public Progress {
public:
    LapProgress(bool verbose, std::ostream& out) : verbose_(verbose), out_(out) {}
    void report(std::string_view stage, double fraction, std::string_view detail) override;

private:
    bool verbose_;
    std::ostream& out_;
    std::mutex mutex_;
    std::string stage_;
    std::chrono::steady_clock::time_point stage_start_{}, printed_{};
};

//! While alive, repeats `stage` to `progress` (null: does nothing) from a thread of its own, so a
//! step that cannot report from inside (a factorization in CHOLMOD) still shows its elapsed time:
//! LapProgress prints it under -v at most once a second ("lap: build and factorization, 12.0 s").
class LapHeartbeat {
public:
    LapHeartbeat(Progress* progress, std::string stage);
    ~LapHeartbeat();
    LapHeartbeat(const LapHeartbeat&) = delete;
    LapHeartbeat& operator=(const LapHeartbeat&) = delete;

private:
    Progress* progress_;
    std::string stage_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool done_ = false;
    std::thread thread_;
};

//! The state of one `lap -batch` run.
struct BatchRun {
    const LapOptions& options;
    Timer& time;
    std::ostream& out;
    Mesh mesh;  //!< positions change as steps deform it
    std::vector<std::pair<std::string, std::function<void()>>> writes;
    MatrixXd uv;           //!< #V by 2 once parameterized (written as vt into an .obj output)
    VectorXd function;     //!< #V, the (interpolated) input function
    VectorXd point_flags;  //!< #V, 1 at the membrane's fixed vertices
    Progress* progress = nullptr;  //!< the long steps report here (LapProgress)
};

//! The requests of engine/edit/operations.h the options ask for (the editor's jobs build the
//! same ones from a session): the membrane (-membrane, over -roi's disk, the anchors or -seed's
//! sample) and the parameterization (-param_method, cut at -param_edge or the first anchor).
MembraneRequest membrane_request(const LapOptions& options);
ParameterizeRequest parameterize_request(const LapOptions& options);

//! Refuses contradictory or not-yet-available options, and flags that would do nothing in their
//! combination (docs/cli.md, "Which flags need which"), with a message naming them and what
//! they need.
void check_option_combinations(const LapOptions& options);

//! Runs every step the options ask for, in a fixed order: membrane / interpolation /
//! parameterization / deformation, then curvature, spectra and the matrix dump.
void run_steps(BatchRun& run);

}  // namespace lapedit::lap
