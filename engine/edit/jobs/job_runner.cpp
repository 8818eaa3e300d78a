#include "engine/edit/jobs/job_runner.h"

#include "engine/edit/jobs/error_text.h"

namespace lapedit {

void JobRunner::run() {
    for (;;) {
        Item item;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
            if (stop_) {
                return;
            }
            item = std::move(queue_.front());
            queue_.pop_front();
            running_ = true;
        }
        // Nothing may escape this thread: std::bad_alloc and anything else thrown becomes
        // the job's error (the last-resort messages fit std::string's small buffer).
        JobOutput out;
        try {
            out = item.job();
        } catch (...) {
            out = JobOutput{};
            out.error = current_error_text();
        }
        out.work = item.work;
        if (out.error.empty() && out.kind == JobOutput::Kind::Parameterization) {
            item.work->uv = out.uv;
            item.work->uv_faces = out.uv_faces;
        }
        if (item.work->pose) {
            if (out.error.empty())
                item.work->pose->finish(Pose{out.positions, out.normals});
            else
                item.work->pose->finish(std::nullopt);
        }
        {
            std::lock_guard lock(mutex_);
            try {
                done_.push_back(std::move(out));
            } catch (...) {
                // Out of memory: the result is lost, the thread goes on.
            }
            running_ = false;
        }
        idle_.notify_all();
    }
}

}  // namespace lapedit
