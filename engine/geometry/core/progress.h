#pragma once

//! \file Progress of long work and its cancellation. A long loop (ARAP's iterations, the
//! eigensolver's phases, a factorization's before and after) is handed a `Progress*` (null: no
//! one listens) and calls report_progress at each step: the sink hears the stage and how far it
//! is, and a cancelled Progress stops the work there with CancelledException. Reporting never
//! changes the arithmetic: results are bitwise the same with a sink, without one, or cancelled
//! and run again.

#include <atomic>
#include <string_view>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

//! The message of CancelledException, and the `failed` reason a cancelled command is recorded
//! with (a session replays such a command cancelled again, engine/edit/editor.h).
inline constexpr const char* kCancelled = "cancelled";

//! Thrown at the next check after Progress::cancel(); the work's results are discarded.
class CancelledException : public Exception {
public:
    CancelledException() : Exception(kCancelled) {}
};

//! A sink for progress reports, and a cancellation flag. The work calls report() and
//! cancelled() from its own thread; any thread may call cancel(). Derived sinks must make
//! report() thread-safe against their readers; the base ignores reports.
class Progress {
public:
    virtual ~Progress() = default;

    //! `stage` ("arap", "eigenpairs: Lanczos", ...) is `fraction` done: in [0, 1] and
    //! non-decreasing within one stage, or negative when unknown (a call that cannot report
    //! inside, such as a factorization: -1 before it). `detail` says where in words
    //! ("iteration 120 of 10000"). Called often: a sink that prints throttles itself.
    virtual void report(std::string_view stage, double fraction, std::string_view detail) {
        (void)stage, (void)fraction, (void)detail;
    }

    //! Asks the work to stop at its next check. Never undone.
    void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
    bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> cancelled_{false};
};

//! Throws CancelledException if `progress` was cancelled (null: never).
inline void check_cancelled(const Progress* progress) {
    if (progress && progress->cancelled())
        throw CancelledException();
}

//! Checks for cancellation, then reports to `progress` (null: nothing).
inline void report_progress(Progress* progress, std::string_view stage, double fraction,
                            std::string_view detail = {}) {
    if (!progress)
        return;
    check_cancelled(progress);
    progress->report(stage, fraction, detail);
}

}  // namespace lapedit
