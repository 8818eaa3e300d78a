#pragma once

//! \file A factor-once sparse Cholesky behind a pimpl (after geometry-central's solvers), so
//! CHOLMOD and Eigen's sparse Cholesky headers stay out of every other header.

#include <memory>

#include "engine/geometry/types.h"

namespace lapedit {

//! Which sparse Cholesky does the work. See docs/solvers.md for the measurements behind the
//! default.
enum class SolverBackend {
    Cholmod,        //!< SuiteSparse CHOLMOD (supernodal, through Eigen's CholmodSupport).
    SimplicialLLT,  //!< Eigen's SimplicialLLT, with lapedit's own multi-column sweeps.
};

const char* to_string(SolverBackend backend);

//! The backend used when none is named (chosen by measurement, docs/solvers.md).
SolverBackend default_solver_backend();

//! Cholesky factorization A = P'LL'P of a symmetric positive definite matrix, computed once and
//! reused for any number of solves. Moving a handle only calls solve().
class Factorization {
public:
    explicit Factorization(SolverBackend backend = default_solver_backend());
    ~Factorization();
    Factorization(Factorization&&) noexcept;
    Factorization& operator=(Factorization&&) noexcept;
    Factorization(const Factorization&) = delete;
    Factorization& operator=(const Factorization&) = delete;

    //! Symbolic analysis (fill-reducing ordering) and numeric factorization of A (#n by #n,
    //! both triangles stored).
    //! \throw SolverException if A is not square or not positive definite; the previous
    //! factorization is then dropped (ready() is false), never left half-updated.
    void compute(const SparseMatrix& A);

    //! Numeric factorization only, reusing the symbolic analysis of the last compute(); A must
    //! have the same sparsity pattern.
    //! \throw SolverException as compute(), or if no analysis exists or the size differs.
    void refactor(const SparseMatrix& A);

    //! X = A⁻¹B for B #n by k, all k columns in one sweep over the factor.
    //! \throw SolverException if not ready() or B has the wrong number of rows.
    MatrixXd solve(const MatrixXd& B) const;

    bool ready() const;
    int rows() const;
    SolverBackend backend() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace lapedit
