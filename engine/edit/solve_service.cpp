#include "engine/edit/solve_service.h"

#include <algorithm>
#include <utility>

#include "engine/geometry/exceptions.h"

namespace lapedit {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

}  // namespace

SolveService::SolveService(std::unique_ptr<SolverFactory> factory,
                           std::function<MatrixXd(const MatrixXd&)> normals, size_t cache_size,
                           std::int64_t cache_bytes)
    : factory_(std::move(factory)),
      normals_(std::move(normals)),
      cache_size_(std::max<size_t>(cache_size, 1)),
      cache_bytes_(cache_bytes),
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
}

uint64_t SolveService::post(std::string structure_key, MatrixXd targets) {
    uint64_t seq;
    {
        std::lock_guard lock(mutex_);
        seq = next_seq_++;
        cancel_stale_preparation(structure_key);
        pending_ =
            SolveRequest{seq, false, std::move(structure_key), std::move(targets), nullptr, 0};
    }
    wake_.notify_one();
    return seq;
}

uint64_t SolveService::post_commit(std::string structure_key, MatrixXd targets,
                                   std::shared_ptr<const MatrixXd> initial, uint64_t initial_from) {
    uint64_t seq;
    {
        std::lock_guard lock(mutex_);
        seq = next_seq_++;
        cancel_stale_preparation(structure_key);
        pending_commits_.push_back(SolveRequest{seq, true, std::move(structure_key),
                                                std::move(targets), std::move(initial),
                                                initial_from});
        pending_.reset();  // a preview queued before a commit is older than it
    }
    wake_.notify_one();
    return seq;
}

void SolveService::cancel_stale_preparation(const std::string& structure_key) {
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

int SolveService::prepare_count() const {
    std::lock_guard lock(mutex_);
    return prepare_count_;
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
        auto result = std::make_shared<SolveResult>();
        result->seq = request.seq;
        result->commit = request.commit;
        result->structure_key = request.structure_key;
        try {
            auto it = std::find_if(cache_.begin(), cache_.end(),
                                   [&](const auto& e) { return e.key == request.structure_key; });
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
                auto solver = factory_->prepare(request.structure_key, newer_structure_);
                result->prepare_ms = ms_since(start);
                {
                    std::lock_guard lock(mutex_);
                    if (stop_) {
                        return;  // shutting down: the preparation is discarded, not solved
                    }
                }
                if (!solver && !request.commit) {
                    continue;  // the factory gave up: a newer structure is waiting
                }
                if (!solver) {
                    throw SolverException("SolveService: preparation cancelled");
                }
                cache_.insert(cache_.begin(), CacheEntry{request.structure_key, std::move(solver)});
                evict(0);
                it = cache_.begin();
                {
                    std::lock_guard lock(mutex_);
                    // A stale preview: a request of another structure is queued. Keep the
                    // factorization cached (the person may come back) but do not solve.
                    const bool newer_elsewhere =
                        !pending_commits_.empty() ||
                        (pending_ && pending_->structure_key != request.structure_key);
                    if (!request.commit && newer_elsewhere) {
                        continue;
                    }
                    status_.phase = SolveStatus::Phase::Solving;
                }
            } else if (it != cache_.begin()) {
                std::rotate(cache_.begin(), it, it + 1);
                it = cache_.begin();
            }
            const auto start = std::chrono::steady_clock::now();
            const MatrixXd* initial = request.initial.get();
            if (request.initial_from && last_commit_ && last_commit_->seq == request.initial_from &&
                last_commit_->error.empty()) {
                initial = &last_commit_->positions;
            }
            result->positions = it->solver->solve(request.targets, initial);
            result->energies = it->solver->last_energies();
            result->residual = it->solver->last_residual();
            result->normals = normals_ ? normals_(result->positions) : MatrixXd();
            result->solve_ms = ms_since(start);
        } catch (const std::exception& e) {
            result->positions.resize(0, 0);
            result->error = e.what();
        }
        {
            std::lock_guard lock(mutex_);
            if (result->commit) {
                finished_commits_.push_back(result);
                last_commit_ = result;
            }
            if (!latest_ || result->seq > latest_->seq) {
                latest_ = std::move(result);
            }
            status_ = {SolveStatus::Phase::Idle, std::chrono::steady_clock::now(), 0};
        }
        published_.notify_all();
    }
}

}  // namespace lapedit
