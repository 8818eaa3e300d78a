// The kept symbolic analyses (factorization.h: keep_analysis, KeepAnalysesScope,
// AnalysisOnlyScope) and the per-thread mode that tells compute() what to do with its own.
#include "engine/geometry/linalg/factorization_analyses.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <list>
#include <mutex>
#include <string>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/linalg/kept_analysis_uses.h"

namespace lapedit {

namespace {

// Set by the scopes alive on this thread.
thread_local detail::KeepMode thread_keep_mode = detail::KeepMode::None;

// kept_analysis_uses().
std::atomic<int> analysis_uses{0};

// The bytes of a symbolic factor: Perm, ColCount and (supernodal) the supernodes' columns,
// row pointers, value pointers and row ids.
std::int64_t symbolic_bytes(const cholmod_factor* F) {
    std::int64_t ints = 2 * static_cast<std::int64_t>(F->n);
    if (F->is_super)
        ints += 3 * static_cast<std::int64_t>(F->nsuper + 1) + static_cast<std::int64_t>(F->ssize);
    return ints * static_cast<std::int64_t>(sizeof(int));
}

// The kept analyses (keep_analysis), most recently used first. Never destroyed: a thread
// still analysing at exit (the SolveService's analysis at open is not joined) may reach it.
class AnalysisRegistry {
public:
    AnalysisRegistry() {
        cholmod_start(&common_);
        common_.print = 0;
    }

    // A copy of the analysis kept for A's pattern under `layout`, allocated through `common`;
    // null if none is kept.
    cholmod_factor* copy(const SparseMatrix& A, CholmodLayout layout, cholmod_common* common) {
        std::lock_guard lock(mutex_);
        for (auto it = entries_.begin(); it != entries_.end(); ++it) {
            if (!it->matches(A, layout))
                continue;
            entries_.splice(entries_.begin(), entries_, it);
            return cholmod_copy_factor(it->L, common);
        }
        return nullptr;
    }

    bool has(const SparseMatrix& A, CholmodLayout layout) {
        std::lock_guard lock(mutex_);
        return std::any_of(entries_.begin(), entries_.end(),
                           [&](const Entry& e) { return e.matches(A, layout); });
    }

    // Keeps a copy of the symbolic factor L of A's pattern (made by cholmod_analyze).
    void keep(const SparseMatrix& A, CholmodLayout layout, cholmod_factor* L) {
        const std::int64_t bytes = symbolic_bytes(L) + static_cast<std::int64_t>(sizeof(int)) *
                                                           (A.outerSize() + 1 + A.nonZeros());
        if (bytes > kept_analyses_max_bytes)
            return;
        std::lock_guard lock(mutex_);
        if (std::any_of(entries_.begin(), entries_.end(),
                        [&](const Entry& e) { return e.matches(A, layout); }))
            return;
        Entry e;
        e.layout = layout;
        e.outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
        e.inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
        e.L = cholmod_copy_factor(L, &common_);
        e.bytes = bytes;
        if (!e.L)
            return;
        entries_.push_front(std::move(e));
        while (static_cast<int>(entries_.size()) > kept_analyses_max ||
               total() > kept_analyses_max_bytes) {
            cholmod_free_factor(&entries_.back().L, &common_);
            entries_.pop_back();
        }
    }

    int count() {
        std::lock_guard lock(mutex_);
        return static_cast<int>(entries_.size());
    }
    std::int64_t bytes() {
        std::lock_guard lock(mutex_);
        return total();
    }
    void clear() {
        std::lock_guard lock(mutex_);
        for (Entry& e : entries_)
            cholmod_free_factor(&e.L, &common_);
        entries_.clear();
    }

private:
    struct Entry {
        CholmodLayout layout = CholmodLayout::Auto;
        std::vector<int> outer, inner;
        cholmod_factor* L = nullptr;
        std::int64_t bytes = 0;
        bool matches(const SparseMatrix& A, CholmodLayout l) const {
            return l == layout && A.outerSize() + 1 == static_cast<Eigen::Index>(outer.size()) &&
                   A.nonZeros() == static_cast<Eigen::Index>(inner.size()) &&
                   std::equal(outer.begin(), outer.end(), A.outerIndexPtr()) &&
                   std::equal(inner.begin(), inner.end(), A.innerIndexPtr());
        }
    };
    std::int64_t total() const {
        std::int64_t sum = 0;
        for (const Entry& e : entries_)
            sum += e.bytes;
        return sum;
    }

    std::mutex mutex_;
    cholmod_common common_{};  // copies in and frees the kept factors
    std::list<Entry> entries_;
};

AnalysisRegistry& kept_analyses() {
    static AnalysisRegistry* registry = new AnalysisRegistry;  // never destroyed (see above)
    return *registry;
}
}  // namespace

namespace detail {

KeepMode keep_mode() {
    return thread_keep_mode;
}

cholmod_factor* copy_kept_analysis(const SparseMatrix& A, CholmodLayout layout,
                                   cholmod_common* common) {
    cholmod_factor* L = kept_analyses().copy(A, layout, common);
    if (L && thread_keep_mode != KeepMode::AnalysisOnly)
        ++analysis_uses;
    return L;
}

void keep_analysis_of(const SparseMatrix& A, CholmodLayout layout, cholmod_factor* L) {
    kept_analyses().keep(A, layout, L);
}

}  // namespace detail

bool keep_analysis(const SparseMatrix& A, SolverBackend backend, CholmodLayout layout) {
    if (backend != SolverBackend::Cholmod || A.rows() == 0)
        return false;
    if (A.rows() != A.cols()) {
        throw SolverException("keep_analysis: matrix is " + std::to_string(A.rows()) + " by " +
                              std::to_string(A.cols()) + ", not square");
    }
    if (!A.isCompressed()) {
        SparseMatrix compressed = A;
        compressed.makeCompressed();
        return keep_analysis(compressed, backend, layout);
    }
    if (kept_analyses().has(A, layout))
        return true;
    // compute() keeps every analysis it makes; this one stops there.
    Factorization f(backend, layout);
    AnalysisOnlyScope scope;
    try {
        f.compute(A);
    } catch (const AnalysisKept&) {
    }
    return true;
}

int kept_analysis_uses() {
    return analysis_uses;
}

int kept_analysis_count() {
    return kept_analyses().count();
}

std::int64_t kept_analysis_bytes() {
    return kept_analyses().bytes();
}

void drop_kept_analyses() {
    kept_analyses().clear();
}

KeepAnalysesScope::KeepAnalysesScope() : previous_(static_cast<int>(thread_keep_mode)) {
    if (thread_keep_mode == detail::KeepMode::None)
        thread_keep_mode = detail::KeepMode::Keep;
}

KeepAnalysesScope::~KeepAnalysesScope() {
    thread_keep_mode = static_cast<detail::KeepMode>(previous_);
}

AnalysisOnlyScope::AnalysisOnlyScope() : previous_(static_cast<int>(thread_keep_mode)) {
    thread_keep_mode = detail::KeepMode::AnalysisOnly;
}

AnalysisOnlyScope::~AnalysisOnlyScope() {
    thread_keep_mode = static_cast<detail::KeepMode>(previous_);
}

}  // namespace lapedit
