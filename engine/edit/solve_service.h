#pragma once

//! \file The asynchronous SolveService: a worker thread that owns the factorizations and turns
//! drag requests into new positions, so the UI thread never waits on a factorization or a
//! solve (DESIGN.md "Threads and real time").
//!
//! - Previews (drag moves) coalesce: the latest wins, older ones not yet started are dropped.
//!   Commits (the end of a drag, a command) are never dropped and run in order, before any
//!   queued preview.
//! - Each result carries the sequence number of the request that made it.
//! - Prepared solvers are cached by their constraint structure (its key); moving a handle only
//!   solves. A key that differs from a cached one only in its basis blocks (anchor kinds,
//!   groups) or its anchors (added, removed: a low-rank correction of the factor) is derived
//!   from it (PreparedSolver::adopt), without a factorization. A structure
//!   change prepares in the background; if yet another request arrives while preparing, the stale
//!   preparation's result is not solved or published.
//! - A structure whose correction reaches half its bound (kMaxChangedAnchors changed anchors
//!   since its factorization) has its own structure factored on a background thread while the
//!   correction keeps answering; when the correction would pass its bound, the background
//!   factorization takes over (corrected to the anchors of that request), so no request waits
//!   for a full preparation unless the bound is reached before the background one is done.
//!   Where it takes over depends on the requests only, never on timing: the results are the
//!   same in the editor and in a replay, bit for bit.
//! - When a mesh opens (open()), the system of the default method, whose sparsity pattern the
//!   mesh alone fixes, is analysed on a low-priority thread and its analysis kept, so the first
//!   anchor's preparation only factors. A kept analysis gives the factor the direct path gives,
//!   bit for bit, so whether it was ready changes the time of the first anchor, never its result.
//! - Replay uses wait() to run each request to completion, through the same code.
//! - No exception leaves the worker: std::bad_alloc and anything else thrown while preparing or
//!   solving becomes the request's error.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/edit/editing_methods.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/core/types.h"
#include "engine/geometry/linalg/system_correction.h"

namespace lapedit {

//! Builds the PreparedSolver for a structure key. Runs on the worker thread. `cancelled`
//! becomes true when a newer structure has been posted; a factory may poll it between phases
//! and return nullptr to give up early.
class SolverFactory {
public:
    virtual ~SolverFactory() = default;
    virtual std::unique_ptr<PreparedSolver> prepare(const StructureKey& key,
                                                    const std::atomic<bool>& cancelled) = 0;
    //! Analyses the system prepare(key) would factor and keeps its symbolic analysis
    //! (keep_analysis, engine/geometry/linalg/factorization.h) without factoring it. Runs on a
    //! thread of its own, possibly while prepare() runs on the worker; `cancelled` says the
    //! SolveService has gone. Default: nothing.
    virtual void analyse(const StructureKey& key, const std::atomic<bool>& cancelled) {
        (void)key;
        (void)cancelled;
    }
};

struct SolveResult;

//! A request: which structure (its key: method, weights, anchor ids, ROI, rest pose), where the
//! anchors should go and the values the solve reads (ARAP's iterations and tolerance).
struct SolveRequest {
    uint64_t seq = 0;
    bool commit = false;
    StructureKey structure_key;
    MatrixXd targets;  //!< #anchors by 3
    SolveValues values;
    std::shared_ptr<const MatrixXd> initial;  //!< commits: where an iterative method starts
    //! Commits: start from the result of this earlier commit instead of `initial`, if it is the
    //! last commit solved and it succeeded (0 = use `initial`).
    uint64_t initial_from = 0;
    //! Commits: called on the worker before anything else; its result (if not null) is where an
    //! iterative method starts, instead of `initial` and `initial_from`. It may block until
    //! earlier background work has finished (the Editor's order rule: a membrane posted before).
    std::function<std::shared_ptr<const MatrixXd>()> initial_source;
    //! Commits: hears the solve's iterations and cancels the request (checked before the
    //! preparation, after it, and by an iterative method between iterations; a preparation
    //! runs to its end and stays cached). Null: none.
    std::shared_ptr<Progress> progress;
    //! Called on the worker once the result is published (also when it failed).
    std::function<void(const std::shared_ptr<const SolveResult>&)> on_done;
};

//! What the worker publishes: immutable, shared with the UI thread by shared_ptr swap.
struct SolveResult {
    uint64_t seq = 0;
    bool commit = false;
    StructureKey structure_key;
    MatrixXd positions;     //!< #V by 3
    MatrixXd normals;       //!< #V by 3, computed on the worker
    double prepare_ms = 0;  //!< 0 when the structure came from the cache
    double solve_ms = 0;
    std::vector<double> energies;
    double residual = std::numeric_limits<double>::quiet_NaN();  //!< PreparedSolver's
    SolvePath path = SolvePath::None;  //!< what answered the solve (PreparedSolver::last_path)
    StructurePath structure = StructurePath::Cached;  //!< how the structure was had
    std::string error;  //!< non-empty if preparing or solving failed; positions then empty
};

//! What the worker is doing now, for the progress indicator.
struct SolveStatus {
    enum class Phase { Idle, Preparing, Solving } phase = Phase::Idle;
    std::chrono::steady_clock::time_point since{};
    uint64_t seq = 0;
};

class SolveService {
public:
    //! Default bound of the prepared structures' bytes (PreparedSolver::bytes).
    static constexpr std::int64_t default_cache_bytes = std::int64_t(1) << 30;

    //! `normals` computes vertex normals of the solved positions (on the worker thread).
    //! At most `cache_size` structures stay prepared, and together at most `cache_bytes`
    //! (least recently used goes first; the newest always stays). Before a preparation, older
    //! entries go until the cache plus one more of its largest entry fits, so the peak while
    //! preparing stays near the bound too.
    SolveService(std::unique_ptr<SolverFactory> factory,
                 std::function<MatrixXd(const MatrixXd&)> normals, size_t cache_size = 4,
                 std::int64_t cache_bytes = default_cache_bytes);
    //! Stops the worker; a preparation in flight finishes (it cannot be interrupted inside
    //! CHOLMOD) and is discarded.
    ~SolveService();
    SolveService(const SolveService&) = delete;
    SolveService& operator=(const SolveService&) = delete;

    //! The mesh is open with `key`'s structure (its anchors, if any, are ignored): a least-squares
    //! key's system, whose pattern no anchor changes, is analysed on a thread of its own at nice
    //! 10 (SolverFactory::analyse, with one placeholder anchor: the system is singular without
    //! one) and the analysis kept for the preparations to come. Never blocks; other methods'
    //! patterns depend on their anchors, so nothing is done for them. The destructor does not
    //! wait for it: a running analysis ends on its own thread.
    void open(StructureKey key);
    //! Blocks until the analysis open() started has ended (at once if none); its wall time in
    //! seconds, 0 if none ran. For the bench and tests: requests never wait for it.
    double wait_opened();

    //! Queues a preview (replacing any queued preview) and returns its sequence number.
    //! Never blocks on work.
    uint64_t post(StructureKey structure_key, MatrixXd targets, SolveValues values = {});

    //! Queues a commit: never dropped, solved in order. Returns its sequence number.
    uint64_t post_commit(StructureKey structure_key, MatrixXd targets, SolveValues values = {},
                         std::shared_ptr<const MatrixXd> initial = nullptr,
                         uint64_t initial_from = 0);
    //! The same with every field of the request (its seq and commit flag are set here).
    uint64_t post_commit(SolveRequest request);

    //! The newest published result if it is newer than `after_seq`, else nullptr. Never blocks.
    std::shared_ptr<const SolveResult> take_newer(uint64_t after_seq) const;

    //! The commit results published since the last call, in order. Never blocks.
    std::vector<std::shared_ptr<const SolveResult>> take_commits();

    //! Blocks until the result of request `seq` (or a newer one) is published and returns it.
    std::shared_ptr<const SolveResult> wait(uint64_t seq);

    SolveStatus status() const;

    //! Number of preparations actually run (cache misses), for tests and the Info panel.
    int prepare_count() const;
    //! Number of structures derived from a cached one that shares their factorization
    //! (same_factorization, PreparedSolver::adopt) instead of prepared.
    int adopt_count() const;
    //! What answered the results published so far (failed ones not counted).
    SolvePathCounts path_counts() const;
    //! Factorizations started in the background (a correction near its bound) and the times a
    //! request had to wait for one (its bound reached before it was done).
    int background_count() const;
    int background_waits() const;

    //! Changed anchors at which a corrected structure starts its background factorization.
    static constexpr int background_after = kMaxChangedAnchors / 2;

private:
    void run();
    //! Prepares (or finds) and solves one request into `result`; throws on failure.
    //! \return false if the request was dropped (a stale preview, shutting down).
    bool process(SolveRequest& request, SolveResult& result);
    void publish(const SolveRequest& request, std::shared_ptr<SolveResult> result);
    void cancel_stale_preparation(const StructureKey& structure_key);  // mutex_ held
    void evict(std::int64_t room);                                     // worker thread
    // The background factorization (worker thread only): whether it can be corrected to
    // `key`; waiting for it to end; starting one for `key` unless the one there serves it;
    // taking it, corrected to `key` (null if there is none, it failed or cannot serve `key`).
    bool background_serves(const StructureKey& key) const;
    void join_background();
    void start_background(const StructureKey& key);
    std::unique_ptr<PreparedSolver> take_background(const StructureKey& key);

    //! One factorization on the background thread; `done` and `solver` under mutex_.
    struct Background {
        StructureKey key;
        std::unique_ptr<PreparedSolver> solver;  // null when it failed
        bool done = false;
        std::atomic<bool> cancelled{false};
        std::thread thread;
    };

    //! The analysis at open (open()); shared with its detached thread.
    struct OpenWork {
        std::atomic<bool> cancelled{false};
        std::mutex mutex;
        std::condition_variable ended;
        bool done = false;
        double seconds = 0;
    };

    struct CacheEntry {
        StructureKey key;
        std::unique_ptr<PreparedSolver> solver;
    };

    std::shared_ptr<SolverFactory> factory_;  // shared with the analysis at open
    std::function<MatrixXd(const MatrixXd&)> normals_;
    size_t cache_size_;
    std::int64_t cache_bytes_;
    std::vector<CacheEntry> cache_;                   // worker thread only; front = most recent
    std::shared_ptr<const SolveResult> last_commit_;  // worker thread only
    std::shared_ptr<SolveResult> spare_;  // worker thread only: used when allocating fails

    mutable std::mutex mutex_;
    std::condition_variable wake_;              // worker waits for requests
    std::condition_variable published_;         // wait() waits for results
    std::condition_variable background_done_;   // the background factorization finished
    std::optional<SolveRequest> pending_;       // the latest preview
    std::deque<SolveRequest> pending_commits_;  // every commit, in order
    std::vector<std::shared_ptr<const SolveResult>> finished_commits_;
    std::shared_ptr<const SolveResult> latest_;
    SolveStatus status_;
    StructureKey preparing_key_;  // the structure being prepared, for post()'s staleness test
    bool preparing_commit_ = false;
    uint64_t next_seq_ = 1;
    int prepare_count_ = 0;
    int adopt_count_ = 0;
    SolvePathCounts path_counts_;
    int background_count_ = 0;
    int background_waits_ = 0;
    std::unique_ptr<Background> background_;  // the pointer: worker thread (and destructor)
    std::shared_ptr<OpenWork> open_;          // the caller's thread (open, wait_opened)
    bool stop_ = false;
    std::atomic<bool> newer_structure_{false};
    std::thread worker_;
};

}  // namespace lapedit
