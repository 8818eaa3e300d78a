#include "engine/geometry/linalg/factorization_sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <thread>
#include <utility>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/core/huge_pages.h"

namespace lapedit::detail {

namespace {

// Which columns go to which thread. Splits the elimination tree greedily from the root: the
// heaviest subtree of the frontier is cut (its root joins the serial top part) until the
// frontier, packed into two bins largest-first, minimises top work + the heavier bin.
// Returns group[j] in {0, 1, 2} (2 = top).
std::vector<char> partition_tree(int n, const std::vector<int>& parent,
                                 const std::vector<std::int64_t>& work) {
    std::vector<std::int64_t> subtree(work);
    for (int j = 0; j < n; ++j) {
        if (parent[j] >= 0)
            subtree[parent[j]] += subtree[j];
    }
    std::vector<int> child_offsets(n + 1, 0), children(n);
    for (int j = 0; j < n; ++j) {
        if (parent[j] >= 0)
            ++child_offsets[parent[j] + 1];
    }
    for (int j = 0; j < n; ++j)
        child_offsets[j + 1] += child_offsets[j];
    {
        std::vector<int> fill(child_offsets.begin(), child_offsets.end() - 1);
        for (int j = 0; j < n; ++j) {
            if (parent[j] >= 0)
                children[fill[parent[j]]++] = j;
        }
    }

    using Entry = std::pair<std::int64_t, int>;  // (subtree work, root); ties by id
    std::vector<Entry> frontier;
    for (int j = 0; j < n; ++j) {
        if (parent[j] < 0)
            frontier.push_back({subtree[j], j});
    }
    std::make_heap(frontier.begin(), frontier.end());

    // Largest-first packing of the frontier into two bins; returns the heavier bin.
    std::vector<Entry> sorted;
    auto heavier_bin = [&](std::vector<int>* bin_of_root) {
        sorted = frontier;
        std::sort(sorted.begin(), sorted.end(), std::greater<>());
        std::int64_t bins[2] = {0, 0};
        for (const auto& [w, root] : sorted) {
            const int b = bins[0] <= bins[1] ? 0 : 1;
            bins[b] += w;
            if (bin_of_root)
                (*bin_of_root)[root] = b;
        }
        return std::max(bins[0], bins[1]);
    };

    std::vector<int> cut;  // roots moved to the top part, in order
    std::int64_t top_work = 0;
    std::int64_t best_cost = heavier_bin(nullptr);
    std::size_t best_cuts = 0;
    constexpr int max_cuts = 1 << 14;
    while (!frontier.empty() && static_cast<int>(cut.size()) < max_cuts) {
        std::pop_heap(frontier.begin(), frontier.end());
        const int root = frontier.back().second;
        frontier.pop_back();
        cut.push_back(root);
        top_work += work[root];
        if (top_work >= best_cost)
            break;  // the top alone already costs more
        for (int c = child_offsets[root]; c < child_offsets[root + 1]; ++c) {
            frontier.push_back({subtree[children[c]], children[c]});
            std::push_heap(frontier.begin(), frontier.end());
        }
        // Cutting a root with one child moves its work from a bin to the top: the cost cannot
        // fall, so the packing (a sort of the frontier) is only redone after a branching.
        if (child_offsets[root + 1] - child_offsets[root] == 1)
            continue;
        const std::int64_t cost = top_work + heavier_bin(nullptr);
        if (cost < best_cost) {
            best_cost = cost;
            best_cuts = cut.size();
        }
    }

    // Replay the best number of cuts and assign every column.
    std::vector<char> group(n, 0);
    std::vector<char> in_top(n, 0);
    for (std::size_t c = 0; c < best_cuts; ++c)
        in_top[cut[c]] = 1;
    frontier.clear();
    for (int j = 0; j < n; ++j) {
        if (!in_top[j] && (parent[j] < 0 || in_top[parent[j]])) {
            frontier.push_back({subtree[j], j});
        }
    }
    std::vector<int> bin_of_root(n, 0);
    heavier_bin(&bin_of_root);
    // Parents have larger ids than their children, so descending order sees parents first.
    for (int j = n - 1; j >= 0; --j) {
        if (in_top[j]) {
            group[j] = 2;
        } else if (parent[j] < 0 || in_top[parent[j]]) {
            group[j] = static_cast<char>(bin_of_root[j]);
        } else {
            group[j] = group[parent[j]];
        }
    }
    return group;
}

}  // namespace

void SweepFactor::clear() {
    *this = SweepFactor();
}

std::int64_t SweepFactor::factor_bytes() const {
    return static_cast<std::int64_t>(values_.size()) * (sizeof(double) + sizeof(int)) +
           static_cast<std::int64_t>(n_) * (sizeof(double) + sizeof(int));
}

SweepFactor::Columns SweepFactor::csc_columns(int n, const int* p, const int* nz, const int* rows,
                                              const double* values) {
    Columns c;
    c.rows.resize(n);
    c.values.resize(n);
    c.count.resize(n);
    for (int j = 0; j < n; ++j) {
        c.rows[j] = rows + p[j];
        c.values[j] = values + p[j];
        c.count[j] = nz ? nz[j] : p[j + 1] - p[j];
    }
    return c;
}

void check_pivot(int j, int n, double pivot, double a) {
    if (!(pivot > SweepFactor::pivot_tolerance * a) || !std::isfinite(pivot)) {
        throw SolverException("matrix is not positive definite (pivot " + std::to_string(j) +
                              " of " + std::to_string(n) + " is " + std::to_string(pivot) +
                              " for a diagonal entry " + std::to_string(a) +
                              ": numerically singular)");
    }
}

void SweepFactor::build(const Columns& in, const int* perm, bool ldl, const double* a_diag) {
    // The arrays keep their capacity: a refactor of the same pattern allocates nothing.
    const int n = static_cast<int>(in.count.size());
    n_ = n;
    n1_ = n2_ = 0;

    // Check the diagonal, then read the elimination tree off the factor: the parent of j is
    // the smallest off-diagonal row of column j.
    std::vector<int> parent(n, -1);
    std::vector<std::int64_t> work(n);
    bool sorted = true;
    for (int j = 0; j < n; ++j) {
        const int* rows = in.rows[j];
        const double* values = in.values[j];
        const int b = 0, e = in.count[j];
        if (e <= b || rows[b] != j) {
            throw SolverException("column " + std::to_string(j) +
                                  " of the factor does not start with its diagonal");
        }
        check_pivot(j, n, ldl ? values[b] : values[b] * values[b], a_diag[perm ? perm[j] : j]);
        int smallest = n;
        for (int q = b + 1; q < e; ++q) {
            smallest = std::min(smallest, rows[q]);
            if (rows[q] <= rows[q - 1])
                sorted = false;
        }
        if (smallest <= j) {
            throw SolverException("column " + std::to_string(j) +
                                  " of the factor has a row above its diagonal");
        }
        if (smallest < n)
            parent[j] = smallest;
        work[j] = e - b;
    }

    const std::vector<char> group = partition_tree(n, parent, work);
    int count[3] = {0, 0, 0};
    for (int j = 0; j < n; ++j)
        ++count[static_cast<int>(group[j])];
    n1_ = count[0];
    n2_ = count[1];

    // New ids: part 1, part 2, top, each in the original (topological) order.
    std::vector<int>& new_id = new_id_;
    new_id.resize(n);
    std::vector<int> old_id(n);
    {
        int next[3] = {0, n1_, n1_ + n2_};
        for (int j = 0; j < n; ++j) {
            const int id = next[static_cast<int>(group[j])]++;
            new_id[j] = id;
            old_id[id] = j;
        }
    }

    std::int64_t total = 0;
    for (int j = 0; j < n; ++j)
        total += in.count[j] - 1;
    if (total > std::numeric_limits<int>::max()) {
        throw SolverException("the factor has more than 2^31 entries");
    }
    perm_.resize(n);
    diag_.resize(n);
    colptr_.resize(n + 1);
    split_.resize(n);
    resize_advised(rows_, static_cast<std::size_t>(total));
    resize_advised(values_, static_cast<std::size_t>(total));
    const int top_begin = n1_ + n2_;
    std::vector<std::pair<int, double>> column;
    sorted_ = sorted;
    int q = 0;
    for (int c = 0; c < n; ++c) {
        const int j = old_id[c];
        perm_[c] = perm ? perm[j] : j;
        const int* rows = in.rows[j];
        const double* values = in.values[j];
        const int b = 0, e = in.count[j];
        const double d = values[b];
        const double scale = ldl ? std::sqrt(d) : 1.0;
        diag_[c] = ldl ? std::sqrt(d) : d;
        colptr_[c] = q;
        if (sorted) {
            // Renumbering keeps the order within each part, so two passes (this column's own
            // part, then the top part) give ascending rows without sorting.
            for (int r = b + 1; r < e; ++r) {
                if (new_id[rows[r]] < top_begin) {
                    rows_[q] = new_id[rows[r]];
                    values_[q++] = values[r] * scale;
                }
            }
            split_[c] = q;
            for (int r = b + 1; r < e; ++r) {
                if (new_id[rows[r]] >= top_begin) {
                    rows_[q] = new_id[rows[r]];
                    values_[q++] = values[r] * scale;
                }
            }
            continue;
        }
        column.clear();
        for (int r = b + 1; r < e; ++r)
            column.push_back({new_id[rows[r]], values[r] * scale});
        std::sort(column.begin(), column.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        bool in_top_rows = false;
        for (const auto& [row, value] : column) {
            if (!in_top_rows && row >= top_begin) {
                split_[c] = q;
                in_top_rows = true;
            }
            rows_[q] = row;
            values_[q] = value;
            ++q;
        }
        if (!in_top_rows)
            split_[c] = q;
    }
    colptr_[n] = q;

    // The parts are independent when every column's rows outside the top part lie in its own
    // part; true for any factor pattern, but a wrong guess would be a data race, so verify.
    independent_ = true;
    for (int c = 0; c < top_begin && independent_; ++c) {
        const int lo = c < n1_ ? 0 : n1_, hi = c < n1_ ? n1_ : top_begin;
        for (int p = colptr_[c]; p < split_[c]; ++p) {
            if (rows_[p] < lo || rows_[p] >= hi) {
                independent_ = false;
                break;
            }
        }
    }
}

bool SweepFactor::update_columns(const Columns& in, const std::vector<int>& columns, bool ldl,
                                 const double* a_diag) {
    if (!sorted_ || static_cast<int>(in.count.size()) != n_)
        return false;
    const int top_begin = n1_ + n2_;
    for (int j : columns) {
        const int c = new_id_[j];
        const int* rows = in.rows[j];
        const double* values = in.values[j];
        const int e = in.count[j];
        if (e - 1 != colptr_[c + 1] - colptr_[c] || rows[0] != j)
            return false;
        check_pivot(j, n_, ldl ? values[0] : values[0] * values[0], a_diag[perm_[c]]);
        const double scale = ldl ? std::sqrt(values[0]) : 1.0;
        diag_[c] = ldl ? scale : values[0];
        // Same two passes as build(), so the entries land where build() put them.
        int q = colptr_[c];
        for (int pass = 0; pass < 2; ++pass) {
            for (int r = 1; r < e; ++r) {
                const int row = new_id_[rows[r]];
                if ((row >= top_begin) != (pass == 1))
                    continue;
                if (rows_[q] != row)
                    return false;
                values_[q++] = values[r] * scale;
            }
        }
    }
    return true;
}

template <int K>
void SweepFactor::forward(double* y, int c0, int c1, bool interior_only) const {
    for (int c = c0; c < c1; ++c) {
        double* yc = y + static_cast<std::ptrdiff_t>(c) * K;
        const double d = diag_[c];
        double t[K];
        for (int k = 0; k < K; ++k)
            yc[k] = t[k] = yc[k] / d;
        const int end = interior_only ? split_[c] : colptr_[c + 1];
        for (int p = colptr_[c]; p < end; ++p) {
            double* yr = y + static_cast<std::ptrdiff_t>(rows_[p]) * K;
            const double v = values_[p];
            for (int k = 0; k < K; ++k)
                yr[k] -= v * t[k];
        }
    }
}

template <int K>
void SweepFactor::forward_top_rows(double* y, int c0, int c1) const {
    for (int c = c0; c < c1; ++c) {
        const double* yc = y + static_cast<std::ptrdiff_t>(c) * K;
        for (int p = split_[c]; p < colptr_[c + 1]; ++p) {
            double* yr = y + static_cast<std::ptrdiff_t>(rows_[p]) * K;
            const double v = values_[p];
            for (int k = 0; k < K; ++k)
                yr[k] -= v * yc[k];
        }
    }
}

// Reads the factor in strictly descending address order (columns and entries backwards), so
// the hardware prefetcher streams it as well as the forward sweep.
template <int K>
void SweepFactor::backward(double* y, int c0, int c1) const {
    for (int c = c1 - 1; c >= c0; --c) {
        double* yc = y + static_cast<std::ptrdiff_t>(c) * K;
        double s[K];
        for (int k = 0; k < K; ++k)
            s[k] = yc[k];
        for (int p = colptr_[c + 1] - 1; p >= colptr_[c]; --p) {
            const double* yr = y + static_cast<std::ptrdiff_t>(rows_[p]) * K;
            const double v = values_[p];
            for (int k = 0; k < K; ++k)
                s[k] -= v * yr[k];
        }
        const double d = diag_[c];
        for (int k = 0; k < K; ++k)
            yc[k] = s[k] / d;
    }
}

template <int K>
void SweepFactor::solve_block(double* y, bool parallel) const {
    const int top_begin = n1_ + n2_;
    if (!parallel || !independent_ || n1_ == 0 || n2_ == 0) {
        forward<K>(y, 0, n_, false);
        backward<K>(y, 0, n_);
        return;
    }
    // Part 2 on the worker, part 1 and the top part here. Every row receives its updates in
    // the serial order (part 1 columns, part 2 columns, top columns), hence bitwise equality.
    std::atomic<int> forward_done{0}, top_done{0};
    std::thread worker([&] {
        forward<K>(y, n1_, top_begin, true);
        forward_done.store(1, std::memory_order_release);
        forward_done.notify_one();
        top_done.wait(0, std::memory_order_acquire);
        backward<K>(y, n1_, top_begin);
    });
    forward<K>(y, 0, n1_, false);
    forward_done.wait(0, std::memory_order_acquire);
    forward_top_rows<K>(y, n1_, top_begin);
    forward<K>(y, top_begin, n_, false);
    backward<K>(y, top_begin, n_);
    top_done.store(1, std::memory_order_release);
    top_done.notify_one();
    backward<K>(y, 0, n1_);
    worker.join();
}

MatrixXd SweepFactor::solve(const MatrixXd& B, bool parallel) const {
    const int k = static_cast<int>(B.cols());
    MatrixXd X(n_, k);
    std::vector<double> y;
    // Blocks of up to 4 columns: one pass over the factor per block, each factor entry used
    // on 4 contiguous values.
    for (int c0 = 0; c0 < k; c0 += 4) {
        const int K = std::min(4, k - c0);
        y.resize(static_cast<std::size_t>(n_) * K);
        for (int i = 0; i < n_; ++i) {
            for (int c = 0; c < K; ++c)
                y[static_cast<std::size_t>(i) * K + c] = B(perm_[i], c0 + c);
        }
        switch (K) {
            case 1:
                solve_block<1>(y.data(), parallel);
                break;
            case 2:
                solve_block<2>(y.data(), parallel);
                break;
            case 3:
                solve_block<3>(y.data(), parallel);
                break;
            default:
                solve_block<4>(y.data(), parallel);
                break;
        }
        for (int i = 0; i < n_; ++i) {
            for (int c = 0; c < K; ++c)
                X(perm_[i], c0 + c) = y[static_cast<std::size_t>(i) * K + c];
        }
    }
    return X;
}

}  // namespace lapedit::detail
