#include "engine/edit/solve_service.h"

#include <algorithm>
#include <atomic>
#include <iterator>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "engine/edit/jobs/error_text.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"

namespace lapedit {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer the analyses at open that outlive their SolveService are joined at
// exit: LeakSanitizer's check at exit stops every thread, and a thread ending meanwhile crashed
// its tracer. A function-local static is destroyed before that check (registered later). The
// threads that have ended are joined as new ones come, so they do not pile up. Other builds
// detach them: quitting never waits for an analysis.
class OpenThreads {
public:
    ~OpenThreads() {
        std::lock_guard lock(mutex_);
        for (Entry& e : threads_)
            e.thread.join();
    }
    void keep(std::thread t, std::shared_ptr<std::atomic<bool>> ended) {
        std::lock_guard lock(mutex_);
        for (auto it = threads_.begin(); it != threads_.end();) {
            if (*it->ended) {
                it->thread.join();
                it = threads_.erase(it);
            } else {
                ++it;
            }
        }
        threads_.push_back({std::move(t), std::move(ended)});
    }

private:
    struct Entry {
        std::thread thread;
        std::shared_ptr<std::atomic<bool>> ended;
    };
    std::mutex mutex_;
    std::vector<Entry> threads_;
};

void release_open_thread(std::thread t, std::shared_ptr<std::atomic<bool>> ended) {
    static OpenThreads threads;
    threads.keep(std::move(t), std::move(ended));
}
#else
void release_open_thread(std::thread t, std::shared_ptr<std::atomic<bool>>) {
    t.detach();
}
#endif

}  // namespace

SolveService::SolveService(std::unique_ptr<SolverFactory> factory,
                           std::function<MatrixXd(const MatrixXd&)> normals, size_t cache_size,
                           std::int64_t cache_bytes)
    : factory_(std::move(factory)),
      normals_(std::move(normals)),
      cache_size_(std::max<size_t>(cache_size, 1)),
      cache_bytes_(cache_bytes),
      spare_(std::make_shared<SolveResult>()),
      worker_([this] { run(); }) {}

SolveService::~SolveService() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
        newer_structure_ = true;  // let a cooperative factory give up early
    }
    wake_.notify_all();
    published_.notify_all();
    worker_.join();
    if (open_)
        open_->cancelled = true;  // its thread ends on its own; it holds what it reads
    if (background_) {
        background_->cancelled = true;  // a factory may give up before it starts
        background_->thread.join();
    }
}

void SolveService::open(StructureKey key) {
    // Only least squares: its matrix LᵀL + w²SᵀS has the pattern of LᵀL whatever the anchors,
    // while the other methods' systems lose the anchors' rows.
    if (key.method != EditingMethod::LeastSquares)
        return;
    if (open_)
        open_->cancelled = true;
    key.anchors = {0};  // a placeholder: the pattern is the same for any anchor
    key.anchor_blocks.clear();
    auto work = std::make_shared<OpenWork>();
    open_ = work;
    auto ended = std::make_shared<std::atomic<bool>>(false);
    std::thread thread([factory = factory_, work, ended, key = std::move(key)] {
        // Below the worker and the UI in the scheduler: a drag never waits for it.
        setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
        const auto start = std::chrono::steady_clock::now();
        try {
            factory->analyse(key, work->cancelled);
        } catch (...) {
            // Nothing kept: the first preparation analyses, as without it.
        }
        {
            std::lock_guard lock(work->mutex);
            work->seconds = ms_since(start) / 1000;
            work->done = true;
        }
        work->ended.notify_all();
        *ended = true;
    });
    release_open_thread(std::move(thread), std::move(ended));
}

double SolveService::wait_opened() {
    if (!open_)
        return 0;
    std::unique_lock lock(open_->mutex);
    open_->ended.wait(lock, [&] { return open_->done; });
    return open_->seconds;
}

uint64_t SolveService::post(StructureKey structure_key, MatrixXd targets, SolveValues values) {
    uint64_t seq;
    {
        std::lock_guard lock(mutex_);
        seq = next_seq_++;
        cancel_stale_preparation(structure_key);
        SolveRequest request;
        request.seq = seq;
        request.structure_key = std::move(structure_key);
        request.targets = std::move(targets);
        request.values = values;
        pending_ = std::move(request);
    }
    wake_.notify_one();
    return seq;
}

uint64_t SolveService::post_commit(StructureKey structure_key, MatrixXd targets, SolveValues values,
                                   std::shared_ptr<const MatrixXd> initial, uint64_t initial_from) {
    SolveRequest request;
    request.structure_key = std::move(structure_key);
    request.targets = std::move(targets);
    request.values = values;
    request.initial = std::move(initial);
    request.initial_from = initial_from;
    return post_commit(std::move(request));
}

uint64_t SolveService::post_commit(SolveRequest request) {
    uint64_t seq;
    {
        std::lock_guard lock(mutex_);
        seq = next_seq_++;
        request.seq = seq;
        request.commit = true;
        cancel_stale_preparation(request.structure_key);
        pending_commits_.push_back(std::move(request));
        pending_.reset();  // a preview queued before a commit is older than it
    }
    wake_.notify_one();
    return seq;
}

void SolveService::cancel_stale_preparation(const StructureKey& structure_key) {
    // A preview's preparation is abandoned for a newer structure; a commit's never is.
    if (status_.phase == SolveStatus::Phase::Preparing && !preparing_commit_ &&
        structure_key != preparing_key_) {
        newer_structure_ = true;
    }
}

std::vector<std::shared_ptr<const SolveResult>> SolveService::take_commits() {
    std::lock_guard lock(mutex_);
    return std::exchange(finished_commits_, {});
}

std::shared_ptr<const SolveResult> SolveService::take_newer(uint64_t after_seq) const {
    std::lock_guard lock(mutex_);
    if (latest_ && latest_->seq > after_seq)
        return latest_;
    return nullptr;
}

std::shared_ptr<const SolveResult> SolveService::wait(uint64_t seq) {
    std::unique_lock lock(mutex_);
    published_.wait(lock, [&] { return stop_ || (latest_ && latest_->seq >= seq); });
    return latest_;
}

SolveStatus SolveService::status() const {
    std::lock_guard lock(mutex_);
    return status_;
}

// Declared in editing_methods.h with the key; defined here, next to their one user, so the
// SolveService's TSan test (tests/tsan, this file alone with a fake factory) links.
// The options' fields compare as one (StructureOptions, deform_options.h): an option added to
// the table and its key is compared here without a line of its own.
bool same_system(const StructureKey& a, const StructureKey& b) {
    return a.method == b.method &&
           static_cast<const StructureOptions&>(a) == static_cast<const StructureOptions&>(b) &&
           a.roi == b.roi && a.rest == b.rest;
}

bool same_factorization(const StructureKey& a, const StructureKey& b) {
    return same_system(a, b) && a.anchors == b.anchors;
}

int SolveService::prepare_count() const {
    std::lock_guard lock(mutex_);
    return prepare_count_;
}

int SolveService::adopt_count() const {
    std::lock_guard lock(mutex_);
    return adopt_count_;
}

SolvePathCounts SolveService::path_counts() const {
    std::lock_guard lock(mutex_);
    return path_counts_;
}

int SolveService::background_count() const {
    std::lock_guard lock(mutex_);
    return background_count_;
}

int SolveService::background_waits() const {
    std::lock_guard lock(mutex_);
    return background_waits_;
}

namespace {

// Anchors in one key and not the other (their lists as sets).
int anchor_changes(const StructureKey& a, const StructureKey& b) {
    std::vector<int> x = a.anchors, y = b.anchors, d;
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    std::set_symmetric_difference(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(d));
    return static_cast<int>(d.size());
}

}  // namespace

bool SolveService::background_serves(const StructureKey& key) const {
    return background_ && same_system(background_->key, key) &&
           anchor_changes(background_->key, key) <= kMaxChangedAnchors;
}

void SolveService::join_background() {
    {
        std::unique_lock lock(mutex_);
        if (!background_->done) {
            ++background_waits_;
            background_done_.wait(lock, [&] { return background_->done; });
        }
    }
    background_->thread.join();
}

void SolveService::start_background(const StructureKey& key) {
    // One at a time. One that cannot serve this structure is replaced, waited for if it runs:
    // whether a factorization is made must not depend on how fast the last one was.
    if (background_serves(key))
        return;
    if (background_) {
        join_background();
        background_.reset();
    }
    auto job = std::make_unique<Background>();
    job->key = key;
    Background* b = job.get();
    job->thread = std::thread([this, b] {
        // Below the drags in the scheduler: on two cores it shares one with the worker.
        setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
        std::unique_ptr<PreparedSolver> solver;
        try {
            solver = factory_->prepare(b->key, b->cancelled);
        } catch (...) {
            solver.reset();  // the correction goes on; at its bound a preparation follows
        }
        {
            std::lock_guard lock(mutex_);
            b->solver = std::move(solver);
            b->done = true;
        }
        background_done_.notify_all();
    });
    background_ = std::move(job);
    std::lock_guard lock(mutex_);
    ++background_count_;
}

std::unique_ptr<PreparedSolver> SolveService::take_background(const StructureKey& key) {
    if (!background_serves(key))
        return nullptr;
    join_background();
    std::unique_ptr<PreparedSolver> solver = std::move(background_->solver);
    background_.reset();
    if (solver && solver->adopt(key))
        return solver;
    return nullptr;
}

void SolveService::evict(std::int64_t room) {
    auto total = [&] {
        std::int64_t sum = room;
        for (const CacheEntry& e : cache_)
            sum += e.solver->bytes();
        return sum;
    };
    // The front (most recent) entry stays even when it alone exceeds the bound: it is the one
    // being dragged. When making room for a new one, every older entry may go.
    const size_t keep = room > 0 ? 0 : 1;
    while (cache_.size() > keep && (cache_.size() > cache_size_ || total() > cache_bytes_))
        cache_.pop_back();
}

void SolveService::run() {
    for (;;) {
        SolveRequest request;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock,
                       [&] { return stop_ || pending_.has_value() || !pending_commits_.empty(); });
            if (stop_) {
                return;
            }
            if (!pending_commits_.empty()) {
                request = std::move(pending_commits_.front());
                pending_commits_.pop_front();
            } else {
                request = std::move(*pending_);
                pending_.reset();
            }
            status_ = {SolveStatus::Phase::Solving, std::chrono::steady_clock::now(), request.seq};
        }
        // Nothing may escape this thread (std::terminate): every failure, std::bad_alloc and
        // non-standard exceptions included, becomes the request's error. The messages of the
        // last resort fit std::string's small buffer, so making them allocates nothing.
        std::shared_ptr<SolveResult> result;
        try {
            result = std::make_shared<SolveResult>();
        } catch (...) {
            result = std::exchange(spare_, nullptr);  // allocated while memory was there
        }
        if (!result)
            continue;  // nothing can be published; the request is lost, the thread goes on
        std::string error;
        bool keep = true;
        try {
            result->seq = request.seq;
            result->commit = request.commit;
            result->structure_key = request.structure_key;
            keep = process(request, *result);
        } catch (...) {
            error = current_error_text();
        }
        if (!keep) {
            std::lock_guard lock(mutex_);
            if (stop_) {
                return;  // shutting down: the preparation is discarded, not solved
            }
            continue;  // a stale preview: a newer request is waiting
        }
        if (!error.empty()) {
            result->seq = request.seq;
            result->commit = request.commit;
            result->positions.resize(0, 0);
            result->normals.resize(0, 0);
            result->error = std::move(error);
        }
        publish(request, std::move(result));
    }
}

bool SolveService::process(SolveRequest& request, SolveResult& result) {
    // The commit's starting point first: it may wait for earlier background work, which must
    // be over before anything of this request (even a failing preparation) is published.
    std::shared_ptr<const MatrixXd> source;
    if (request.initial_source)
        source = request.initial_source();
    Progress* progress = request.progress.get();
    request.values.progress = progress;
    check_cancelled(progress);
    auto it = std::find_if(cache_.begin(), cache_.end(),
                           [&](const auto& e) { return e.key == request.structure_key; });
    result.structure = StructurePath::Cached;
    if (it == cache_.end()) {
        // A structure that shares a cached one's factorization (other anchor kinds or groups
        // over the same anchors) is derived from it: only the handle basis is rebuilt. One
        // whose anchors differ (added, removed) is derived by a low-rank correction of the
        // factorization, if the solver can (PreparedSolver::adopt), else prepared below.
        const auto start = std::chrono::steady_clock::now();
        for (auto e = cache_.begin(); e != cache_.end(); ++e) {
            const bool rebase = same_factorization(e->key, request.structure_key);
            if (same_system(e->key, request.structure_key) &&
                e->solver->adopt(request.structure_key)) {
                result.structure = rebase ? StructurePath::Rebased : StructurePath::Corrected;
                e->key = request.structure_key;
                std::rotate(cache_.begin(), e, e + 1);
                it = cache_.begin();
                result.prepare_ms = ms_since(start);
                std::lock_guard lock(mutex_);
                ++adopt_count_;
                break;
            }
        }
        // Past its bound the correction hands over to the background factorization of the
        // structure it had at half of it (waiting for it only if it is not done yet); it
        // replaces the structures of the same system, whose corrections are as long.
        if (it == cache_.end()) {
            if (auto solver = take_background(request.structure_key)) {
                cache_.erase(std::remove_if(cache_.begin(), cache_.end(),
                                            [&](const CacheEntry& e) {
                                                return same_system(e.key, request.structure_key);
                                            }),
                             cache_.end());
                cache_.insert(cache_.begin(), CacheEntry{request.structure_key, std::move(solver)});
                evict(0);
                it = cache_.begin();
                result.structure = StructurePath::Swapped;
                result.prepare_ms = ms_since(start);
            }
        }
        // A correction at half its bound: its own structure is factored in the background.
        if (it != cache_.end() &&
            (result.structure == StructurePath::Corrected ||
             result.structure == StructurePath::Swapped) &&
            it->solver->changed_anchors() >= background_after)
            start_background(request.structure_key);
    }
    if (it == cache_.end()) {
        {
            std::lock_guard lock(mutex_);
            status_.phase = SolveStatus::Phase::Preparing;
            newer_structure_ = false;
            preparing_key_ = request.structure_key;
            preparing_commit_ = request.commit;
            ++prepare_count_;
        }
        // Room for one more structure like the largest cached one, before it is built.
        std::int64_t largest = 0;
        for (const CacheEntry& e : cache_)
            largest = std::max(largest, e.solver->bytes());
        evict(largest);
        const auto start = std::chrono::steady_clock::now();
        result.structure = StructurePath::Prepared;
        auto solver = factory_->prepare(request.structure_key, newer_structure_);
        result.prepare_ms = ms_since(start);
        {
            std::lock_guard lock(mutex_);
            if (stop_) {
                return false;
            }
        }
        if (!solver && !request.commit) {
            return false;  // the factory gave up: a newer structure is waiting
        }
        if (!solver) {
            throw SolverException("SolveService: preparation cancelled");
        }
        cache_.insert(cache_.begin(), CacheEntry{request.structure_key, std::move(solver)});
        evict(0);
        it = cache_.begin();
        check_cancelled(progress);  // the factorization is kept for the next request
        {
            std::lock_guard lock(mutex_);
            // A stale preview: a request of another structure is queued. Keep the
            // factorization cached (the person may come back) but do not solve.
            const bool newer_elsewhere =
                !pending_commits_.empty() ||
                (pending_ && pending_->structure_key != request.structure_key);
            if (!request.commit && newer_elsewhere) {
                return false;
            }
            status_.phase = SolveStatus::Phase::Solving;
        }
    } else if (it != cache_.begin()) {
        std::rotate(cache_.begin(), it, it + 1);
        it = cache_.begin();
    }
    const auto start = std::chrono::steady_clock::now();
    if (request.commit) {
        const MatrixXd* initial = request.initial.get();
        if (source) {
            initial = source.get();
        } else if (request.initial_from && last_commit_ &&
                   last_commit_->seq == request.initial_from && last_commit_->error.empty()) {
            initial = &last_commit_->positions;
        }
        result.positions = it->solver->solve(request.targets, initial, request.values);
    } else {
        result.positions = it->solver->solve_preview(request.targets, request.values);
    }
    // A result that is not finite never reaches the document (nor a file written from it).
    require_finite_result(result.positions, "SolveService", "a deformed position");
    result.energies = it->solver->last_energies();
    result.residual = it->solver->last_residual();
    result.path = it->solver->last_path();
    result.normals = normals_ ? normals_(result.positions) : MatrixXd();
    result.solve_ms = ms_since(start);
    return true;
}

void SolveService::publish(const SolveRequest& request, std::shared_ptr<SolveResult> result) {
    std::shared_ptr<const SolveResult> published = result;
    {
        std::lock_guard lock(mutex_);
        if (published->commit) {
            try {
                finished_commits_.push_back(published);
            } catch (...) {
                // Out of memory: the Editor misses this commit; the thread goes on.
            }
            last_commit_ = published;
        }
        if (published->error.empty()) {
            SolvePathCounts& c = path_counts_;
            (published->commit ? c.commit : c.preview)[static_cast<int>(published->path)] += 1;
            (published->commit ? c.commit_structure
                               : c.preview_structure)[static_cast<int>(published->structure)] += 1;
        }
        if (!latest_ || published->seq > latest_->seq) {
            latest_ = published;
        }
        status_ = {SolveStatus::Phase::Idle, std::chrono::steady_clock::now(), 0};
    }
    published_.notify_all();
    if (!spare_) {
        try {
            spare_ = std::make_shared<SolveResult>();
        } catch (...) {
        }
    }
    if (request.on_done) {
        try {
            request.on_done(published);
        } catch (...) {
            // The callback's own failure (it only hands the result on) must not end the thread.
        }
    }
}

}  // namespace lapedit
