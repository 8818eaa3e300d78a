#include "engine/geometry/linalg/factorization_supernodal.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <queue>
#include <string>
#include <thread>
#include <type_traits>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/factorization_sweep.h"

namespace lapedit::detail {

namespace {

struct Partition {
    int m = 0, b = 0;  // part 1 = [0, m), part 2 = [m, b); b = 0: no split
};

// Part 1 = [0, m), part 2 = [m, b). The parts are independent when no supernode of part 1
// has its parent in part 2 (a parent has a larger id than its children, so part 2 never
// reaches into part 1): b is at most the smallest parent at or after m of a supernode before
// m. The sweep's time is about all entries minus the lighter part (which runs beside the
// heavier one): the m that minimizes it, with the largest b it allows.
Partition best_partition(int ns, const std::vector<int>& parent,
                         const std::vector<std::int64_t>& work) {
    std::vector<std::int64_t> prefix(ns + 1, 0);
    for (int s = 0; s < ns; ++s)
        prefix[s + 1] = prefix[s] + work[s];
    Partition best;
    std::int64_t best_cost = prefix[ns];
    std::priority_queue<int, std::vector<int>, std::greater<>> escapes;
    for (int m = 1; m < ns; ++m) {
        escapes.push(parent[m - 1] < 0 ? ns : parent[m - 1]);
        while (escapes.top() < m)
            escapes.pop();
        const int b = escapes.top();
        const std::int64_t w1 = prefix[m], w2 = prefix[b] - prefix[m];
        const std::int64_t cost = prefix[ns] - std::min(w1, w2);
        if (cost < best_cost) {
            best_cost = cost;
            best = {m, b};
        }
    }
    return best;
}

}  // namespace

void SupernodalSweep::clear() {
    *this = SupernodalSweep();
}

std::int64_t SupernodalSweep::factor_bytes() const {
    if (f_.n == 0)
        return 0;
    return nonzeros_ * static_cast<std::int64_t>(sizeof(double)) +
           static_cast<std::int64_t>(f_.pi[f_.nsuper]) * static_cast<std::int64_t>(sizeof(int)) +
           static_cast<std::int64_t>(f_.nsuper) * 4 * static_cast<std::int64_t>(sizeof(int));
}

void SupernodalSweep::build(const SupernodalView& f, const double* a_diag) {
    clear();
    const int n = f.n, ns = f.nsuper;
    if (f.super[0] != 0 || f.super[ns] != n)
        throw SolverException("the supernodes do not cover the factor's columns");
    std::vector<int> parent(ns, -1);
    std::vector<std::int64_t> work(ns);
    std::int64_t entries = 0;
    for (int s = 0; s < ns; ++s) {
        const int k0 = f.super[s], ncol = f.super[s + 1] - k0;
        const int nrow = f.pi[s + 1] - f.pi[s];
        const int* rows = f.s_rows + f.pi[s];
        const double* x = f.x + f.px[s];
        if (ncol <= 0 || nrow < ncol) {
            throw SolverException("supernode " + std::to_string(s) + " of the factor has " +
                                  std::to_string(nrow) + " rows for " + std::to_string(ncol) +
                                  " columns");
        }
        for (int r = 0; r < nrow; ++r) {
            if ((r < ncol && rows[r] != k0 + r) || (r > 0 && rows[r] <= rows[r - 1]) ||
                rows[r] >= n) {
                throw SolverException("supernode " + std::to_string(s) +
                                      " of the factor has its rows out of order");
            }
        }
        for (int c = 0; c < ncol; ++c) {
            const int j = k0 + c;
            const double d = x[static_cast<std::ptrdiff_t>(c) * nrow + c];
            check_pivot(j, n, d * d, a_diag[f.perm ? f.perm[j] : j]);
        }
        if (nrow > ncol) {
            // The supernode holding the first row below the block is the parent.
            parent[s] = static_cast<int>(std::upper_bound(f.super, f.super + ns + 1, rows[ncol]) -
                                         f.super) -
                        1;
        }
        const std::int64_t own = static_cast<std::int64_t>(ncol) * nrow -
                                 static_cast<std::int64_t>(ncol) * (ncol - 1) / 2;
        work[s] = own;
        entries += own;
    }
    f_ = f;
    nonzeros_ = entries;

    // Parents after their children (CHOLMOD's postordered analysis; any topological order
    // would do): otherwise the sweeps stay serial.
    for (int s = 0; s < ns; ++s) {
        if (parent[s] >= 0 && parent[s] <= s)
            return;
    }
    if (ns < 3)
        return;

    const Partition part = best_partition(ns, parent, work);
    if (part.b == 0)
        return;
    m_ = part.m;
    b_ = part.b;
    const int late_row = f.super[b_];
    split_.resize(static_cast<std::size_t>(b_));
    for (int s = 0; s < b_; ++s) {
        const int* rows = f.s_rows + f.pi[s];
        const int nrow = f.pi[s + 1] - f.pi[s];
        split_[s] = static_cast<int>(std::lower_bound(rows, rows + nrow, late_row) - rows);
    }
    part_columns_[0] = f.super[m_];
    part_columns_[1] = f.super[b_] - f.super[m_];
}

namespace {

// The sweeps work on 4 right-hand sides at once, rows of y 4 doubles apart (unused lanes are
// zero), so a column's result does not depend on the block it was solved in.
constexpr int lanes = 4;

// Columns are taken in groups of up to 4: every row below a supernode's block is then read
// and written once per group instead of once per column, and the group's 4 columns are 4
// contiguous streams of values.
constexpr int group_size = 4;

struct Group {
    const double* col[group_size];
    double t[group_size][lanes];
};

// Local copies of the group's first G columns and their t, which the kernels below keep in
// registers (y might alias grp, not these).
template <int G>
inline void load_group(const Group& grp, const double* (&col)[G], double (&t)[G][lanes]) {
    for (int g = 0; g < G; ++g) {
        col[g] = grp.col[g];
        for (int k = 0; k < lanes; ++k)
            t[g][k] = grp.t[g][k];
    }
}

// y[rows[r]] -= Σ_g col_g[r] · t_g for r in [r0, r1), the group's columns in ascending order
// (the order every caller keeps, so split passes give the serial bits).
template <int G>
inline void subtract_rows(double* y, const int* rows, const Group& grp, int r0, int r1) {
    const double* col[G];
    double t[G][lanes];
    load_group<G>(grp, col, t);
    for (int r = r0; r < r1; ++r) {
        double* yr = y + static_cast<std::ptrdiff_t>(rows[r]) * lanes;
        double acc[lanes];
        for (int k = 0; k < lanes; ++k)
            acc[k] = yr[k];
        for (int g = 0; g < G; ++g) {
            const double v = col[g][r];
            for (int k = 0; k < lanes; ++k)
                acc[k] -= v * t[g][k];
        }
        for (int k = 0; k < lanes; ++k)
            yr[k] = acc[k];
    }
}

// t_g -= Σ_r col_g[r] · y[rows[r]] for r from r1 - 1 down to r0.
template <int G>
inline void gather_rows(const double* y, const int* rows, Group& grp, int r0, int r1) {
    const double* col[G];
    double t[G][lanes];
    load_group<G>(grp, col, t);
    for (int r = r1 - 1; r >= r0; --r) {
        const double* yr = y + static_cast<std::ptrdiff_t>(rows[r]) * lanes;
        for (int g = 0; g < G; ++g) {
            const double v = col[g][r];
            for (int k = 0; k < lanes; ++k)
                t[g][k] -= v * yr[k];
        }
    }
    for (int g = 0; g < G; ++g) {
        for (int k = 0; k < lanes; ++k)
            grp.t[g][k] = t[g][k];
    }
}

// f(std::integral_constant<int, g>) for a group of g = 1 .. 4 columns, so the kernels above
// are unrolled for it.
template <class F>
inline void with_group_size(int g, F&& f) {
    switch (g) {
        case 1:
            f(std::integral_constant<int, 1>());
            break;
        case 2:
            f(std::integral_constant<int, 2>());
            break;
        case 3:
            f(std::integral_constant<int, 3>());
            break;
        default:
            f(std::integral_constant<int, 4>());
            break;
    }
}

// The g columns of a supernode's block from column c0 on, and their (solved) values in y.
inline Group solved_group(const double* block, int nrow, const double* y, int k0, int c0, int g) {
    Group grp;
    for (int i = 0; i < g; ++i) {
        grp.col[i] = block + static_cast<std::ptrdiff_t>(c0 + i) * nrow;
        const double* yc = y + static_cast<std::ptrdiff_t>(k0 + c0 + i) * lanes;
        for (int k = 0; k < lanes; ++k)
            grp.t[i][k] = yc[k];
    }
    return grp;
}

// Forward sweep over supernodes [s0, s1); with `split`, only the rows before split[s] of each
// supernode (its own part), else all.
void forward_sweep(const SupernodalView& f, const int* split, double* y, int s0, int s1) {
    for (int s = s0; s < s1; ++s) {
        const int k0 = f.super[s], ncol = f.super[s + 1] - k0;
        const int nrow = f.pi[s + 1] - f.pi[s];
        const int end = split ? split[s] : nrow;
        const int* rows = f.s_rows + f.pi[s];
        const double* block = f.x + f.px[s];
        for (int c0 = 0; c0 < ncol; c0 += group_size) {
            const int g = std::min(group_size, ncol - c0);
            Group grp;
            // The group's columns of the diagonal block, one by one; its own rows are its
            // columns, contiguous in y.
            for (int i = 0; i < g; ++i) {
                const int c = c0 + i;
                grp.col[i] = block + static_cast<std::ptrdiff_t>(c) * nrow;
                double* yc = y + static_cast<std::ptrdiff_t>(k0 + c) * lanes;
                const double d = grp.col[i][c];
                for (int k = 0; k < lanes; ++k)
                    yc[k] = grp.t[i][k] = yc[k] / d;
                for (int r = c + 1; r < c0 + g; ++r) {
                    double* yr = y + static_cast<std::ptrdiff_t>(k0 + r) * lanes;
                    const double v = grp.col[i][r];
                    for (int k = 0; k < lanes; ++k)
                        yr[k] -= v * grp.t[i][k];
                }
            }
            with_group_size(
                g, [&](auto G) { subtract_rows<decltype(G)::value>(y, rows, grp, c0 + g, end); });
        }
    }
}

// The rows from split[s] on of supernodes [s0, s1), whose columns are already solved.
void forward_late_rows(const SupernodalView& f, const int* split, double* y, int s0, int s1) {
    for (int s = s0; s < s1; ++s) {
        const int k0 = f.super[s], ncol = f.super[s + 1] - k0;
        const int nrow = f.pi[s + 1] - f.pi[s];
        const int* rows = f.s_rows + f.pi[s];
        const double* block = f.x + f.px[s];
        for (int c0 = 0; c0 < ncol; c0 += group_size) {
            const int g = std::min(group_size, ncol - c0);
            const Group grp = solved_group(block, nrow, y, k0, c0, g);
            with_group_size(g, [&](auto G) {
                subtract_rows<decltype(G)::value>(y, rows, grp, split[s], nrow);
            });
        }
    }
}

// Supernodes, groups and rows in descending address order, so the prefetcher streams the
// factor backwards as well as forwards.
void backward_sweep(const SupernodalView& f, double* y, int s0, int s1) {
    for (int s = s1 - 1; s >= s0; --s) {
        const int k0 = f.super[s], ncol = f.super[s + 1] - k0;
        const int nrow = f.pi[s + 1] - f.pi[s];
        const int* rows = f.s_rows + f.pi[s];
        const double* block = f.x + f.px[s];
        const int last_group = (ncol - 1) / group_size * group_size;
        for (int c0 = last_group; c0 >= 0; c0 -= group_size) {
            const int g = std::min(group_size, ncol - c0);
            Group grp = solved_group(block, nrow, y, k0, c0, g);
            // Every row after the group is final: those below the block, then the block's.
            with_group_size(
                g, [&](auto G) { gather_rows<decltype(G)::value>(y, rows, grp, c0 + g, nrow); });
            for (int i = g - 1; i >= 0; --i) {
                const int c = c0 + i;
                for (int r = c0 + g - 1; r > c; --r) {
                    const double* yr = y + static_cast<std::ptrdiff_t>(k0 + r) * lanes;
                    const double v = grp.col[i][r];
                    for (int k = 0; k < lanes; ++k)
                        grp.t[i][k] -= v * yr[k];
                }
                double* yc = y + static_cast<std::ptrdiff_t>(k0 + c) * lanes;
                const double d = grp.col[i][c];
                for (int k = 0; k < lanes; ++k)
                    yc[k] = grp.t[i][k] / d;
            }
        }
    }
}

}  // namespace

void SupernodalSweep::solve_block(double* y, bool parallel) const {
    const int ns = f_.nsuper;
    if (!parallel || !independent()) {
        forward_sweep(f_, nullptr, y, 0, ns);
        backward_sweep(f_, y, 0, ns);
        return;
    }
    // Part 2 on the worker, part 1 (all its rows) here, part 2's late rows, the rest. Every
    // row receives its updates in the serial order, hence bitwise equality.
    const int* split = split_.data();
    std::atomic<int> forward_done{0}, late_done{0};
    std::thread worker([&] {
        forward_sweep(f_, split, y, m_, b_);
        forward_done.store(1, std::memory_order_release);
        forward_done.notify_one();
        late_done.wait(0, std::memory_order_acquire);
        backward_sweep(f_, y, m_, b_);
    });
    forward_sweep(f_, nullptr, y, 0, m_);
    forward_done.wait(0, std::memory_order_acquire);
    forward_late_rows(f_, split, y, m_, b_);
    forward_sweep(f_, nullptr, y, b_, ns);
    backward_sweep(f_, y, b_, ns);
    late_done.store(1, std::memory_order_release);
    late_done.notify_one();
    backward_sweep(f_, y, 0, m_);
    worker.join();
}

MatrixXd SupernodalSweep::solve(const MatrixXd& B, bool parallel) const {
    const int n = f_.n;
    const int k = static_cast<int>(B.cols());
    MatrixXd X(n, k);
    std::vector<double> y(static_cast<std::size_t>(n) * lanes);
    auto row_of = [&](int i) { return f_.perm ? f_.perm[i] : i; };
    // One pass over the factor per block of 4 columns.
    for (int c0 = 0; c0 < k; c0 += lanes) {
        const int K = std::min(lanes, k - c0);
        std::fill(y.begin(), y.end(), 0.0);
        for (int i = 0; i < n; ++i) {
            for (int c = 0; c < K; ++c)
                y[static_cast<std::size_t>(i) * lanes + c] = B(row_of(i), c0 + c);
        }
        solve_block(y.data(), parallel);
        for (int i = 0; i < n; ++i) {
            for (int c = 0; c < K; ++c)
                X(row_of(i), c0 + c) = y[static_cast<std::size_t>(i) * lanes + c];
        }
    }
    return X;
}

}  // namespace lapedit::detail
