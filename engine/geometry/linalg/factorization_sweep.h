#pragma once

//! \file Private to factorization.cpp: lapedit's own triangular sweeps over a simplicial
//! Cholesky factor, for all right-hand sides in one pass and on two threads.

#include <cstdint>
#include <vector>

#include "engine/geometry/core/types.h"

namespace lapedit::detail {

//! \throw SolverException if pivot L(j,j)² of an n-column factor is not finite or not above
//! SweepFactor::pivot_tolerance · a, a = A(j,j) of the permuted matrix: numerically singular.
//! The message names the pivot and has no function name (the caller adds its own). Every
//! sweep layout checks its factor with it.
void check_pivot(int j, int n, double pivot, double a);

//! A lower-triangular Cholesky factor L of P A Pᵀ in lapedit's own layout, ready for
//! multi-column forward and backward sweeps.
//!
//! The columns are renumbered (a topological order of the elimination tree, so L stays
//! lower triangular with the same entries) such that two disjoint unions of subtrees come
//! first, [0, n1) and [n1, n1 + n2), and the remaining top part T last. Columns of the first
//! part only touch rows of the first part and of T, those of the second part only rows of the
//! second part and of T, so the two parts are swept on two threads without locks. Within
//! every column the rows are ascending, and the rows in T come last (split_ marks where).
class SweepFactor {
public:
    //! Where the columns of an input factor are: column j has count[j] entries, the diagonal
    //! first, its row ids at rows[j][0 .. count[j]) and values at values[j][0 .. count[j]).
    //! Both a compressed-column (simplicial) and a supernodal factor fit this.
    struct Columns {
        std::vector<const int*> rows;
        std::vector<const double*> values;
        std::vector<int> count;
    };

    //! The columns of a compressed-column factor: column j at p[j] .. p[j] + (nz ? nz[j] :
    //! p[j+1] - p[j]).
    static Columns csc_columns(int n, const int* p, const int* nz, const int* rows,
                               const double* values);

    //! Copies a factor L of P A Pᵀ into the sweep layout. With `ldl`, the diagonal entries hold
    //! D(j,j) of an LDLᵀ factor with unit L, converted here to LLᵀ. perm[i] is the row of A
    //! that is row i of P A Pᵀ (null: identity); a_diag[r] is A(r, r), for the singularity
    //! test.
    //! \throw SolverException if a pivot L(j,j)² is not finite or not above
    //! pivot_tolerance · A(j,j) of the permuted matrix: the matrix is (numerically) singular.
    //! The message names the pivot and has no function name (the caller adds its own).
    void build(const Columns& columns, const int* perm, bool ldl, const double* a_diag);

    //! Relative pivot below which a factorization counts as singular. A singular positive
    //! semi-definite matrix (a Laplacian without a pinned vertex) ends in a pivot of
    //! rounding size, 1e-16 relative, which LLᵀ codes accept as positive.
    static constexpr double pivot_tolerance = 1e-12;

    //! Rewrites the values of the given input columns after a change that kept the pattern
    //! (a rank-1 update touches the columns on one path of the elimination tree), with the
    //! same meaning of `ldl` and `a_diag` as build(). Returns false when the pattern is not
    //! the built one; the values are then partly rewritten and build() must run again.
    //! \throw SolverException as build() for a bad pivot (the factor is then unusable).
    bool update_columns(const Columns& columns, const std::vector<int>& changed, bool ldl,
                        const double* a_diag);

    void clear();
    bool empty() const { return n_ == 0 && diag_.empty(); }
    int rows() const { return n_; }

    //! Off-diagonal plus diagonal entries of L.
    std::int64_t nonzeros() const { return static_cast<std::int64_t>(values_.size()) + n_; }

    //! Bytes one sweep reads from the factor (values, row indices, column pointers, diagonal).
    std::int64_t factor_bytes() const;

    //! Sizes of the two independent parts and of the top part (for tests and benchmarks).
    int part1() const { return n1_; }
    int part2() const { return n2_; }
    int top() const { return n_ - n1_ - n2_; }
    //! True when the two parts were verified to touch disjoint rows (else solve is serial).
    bool independent() const { return independent_; }

    //! X = A⁻¹B. With `parallel`, the two parts go to two threads; the result is bitwise the
    //! same as the serial sweep because every row sees its updates in the same order.
    MatrixXd solve(const MatrixXd& B, bool parallel) const;

private:
    template <int K>
    void solve_block(double* y, bool parallel) const;
    template <int K>
    void forward(double* y, int c0, int c1, bool interior_only) const;
    template <int K>
    void forward_top_rows(double* y, int c0, int c1) const;
    template <int K>
    void backward(double* y, int c0, int c1) const;

    int n_ = 0;
    int n1_ = 0;
    int n2_ = 0;
    std::vector<int> perm_;     // row i of the permuted system is row perm_[i] of A
    std::vector<double> diag_;  // L(j,j)
    std::vector<int> colptr_;   // #n+1 off-diagonal entries of column j at colptr_[j] ..
    std::vector<int> split_;    // .. colptr_[j+1]; rows in T from split_[j] on
    std::vector<int> rows_;
    std::vector<double> values_;
    std::vector<int> new_id_;   // input column j is column new_id_[j] here
    bool sorted_ = false;       // input rows were ascending: the two-pass layout of build()
    bool independent_ = false;  // the two parts touch disjoint rows (checked in build())
};

}  // namespace lapedit::detail
