#pragma once

//! \file Private to factorization.cpp: triangular sweeps that read CHOLMOD's supernodal factor
//! in place, for all right-hand sides in one pass and on two threads. No copy of the factor:
//! one numeric copy in memory, nothing to build after a factorization but a partition of the
//! supernodal tree, and 8 bytes per entry streamed (row ids are read once per supernode).

#include <cstdint>
#include <vector>

#include "engine/geometry/core/types.h"

namespace lapedit::detail {

//! CHOLMOD's supernodal LLᵀ factor of P A Pᵀ, seen through its arrays (cholmod.h stays in
//! factorization.cpp). Supernode s holds columns super[s] .. super[s+1] as a dense
//! column-major block of pi[s+1] - pi[s] rows (ids at s_rows + pi[s], ascending, the block's
//! own columns first), values at x + px[s].
struct SupernodalView {
    int n = 0;
    int nsuper = 0;
    const int* super = nullptr;  //!< #nsuper+1
    const int* pi = nullptr;     //!< #nsuper+1
    const int* px = nullptr;     //!< #nsuper+1
    const int* s_rows = nullptr;
    const double* x = nullptr;
    const int* perm = nullptr;  //!< row i of P A Pᵀ is row perm[i] of A (null: identity)
};

//! Forward and backward sweeps over a SupernodalView. The factor must outlive the sweep (or
//! the sweep be cleared or rebuilt first).
//!
//! Parallel layout: the supernodes are postordered (parents after their children). build()
//! splits them into part 1 = [0, m) and part 2 = [m, b), ranges of supernodes balanced by
//! entries, such that no supernode of part 1 has its parent in part 2; the supernodes from b
//! on are swept serially. Columns of part 1 then only touch rows in part 1 and from b on, those
//! of part 2 rows in part 2 and from b on, so the parts run on two threads and part 2's
//! updates of rows from b on are applied afterwards in the serial order: bitwise the serial
//! result.
class SupernodalSweep {
public:
    //! Checks the factor's structure and pivots and partitions its tree.
    //! \throw SolverException (message without a function name, the caller adds its own) if a
    //! supernode's rows do not start with its own columns in order, or as check_pivot() for a
    //! pivot (a_diag[r] = A(r, r)).
    void build(const SupernodalView& factor, const double* a_diag);

    void clear();
    bool empty() const { return f_.n == 0; }
    int rows() const { return f_.n; }

    //! Entries of L (lower triangle, diagonal included) the sweeps read.
    std::int64_t nonzeros() const { return nonzeros_; }
    //! Bytes one sweep reads from the factor: values, row ids once per supernode, offsets.
    std::int64_t factor_bytes() const;

    //! Columns of part 1, part 2 and of the serially swept rest.
    int part1() const { return part_columns_[0]; }
    int part2() const { return part_columns_[1]; }
    int top() const { return f_.n - part_columns_[0] - part_columns_[1]; }
    bool independent() const { return part_columns_[0] > 0 && part_columns_[1] > 0; }

    //! X = A⁻¹B; with `parallel`, parts 1 and 2 on two threads (bitwise the serial result).
    MatrixXd solve(const MatrixXd& B, bool parallel) const;

private:
    void solve_block(double* y, bool parallel) const;  // y: #n by 4, row-major

    SupernodalView f_;
    std::vector<int> split_;  // per supernode of [0, b_): first row offset (from pi[s]) >= b's
                              // first column
    std::int64_t nonzeros_ = 0;
    int m_ = 0, b_ = 0;  // supernode ranges of the partition
    int part_columns_[2] = {0, 0};
};

}  // namespace lapedit::detail
