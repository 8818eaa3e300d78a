#pragma once

//! \file A factor-once sparse Cholesky behind a pimpl (after geometry-central's solvers), so
//! CHOLMOD and Eigen's sparse Cholesky headers stay out of every other header.

#include <array>
#include <cstdint>
#include <memory>

#include "engine/geometry/core/types.h"

namespace lapedit {

//! Which sparse Cholesky does the work. See docs/solvers.md for the measurements behind the
//! default.
enum class SolverBackend {
    Cholmod,        //!< SuiteSparse CHOLMOD through its C API (supernodal or simplicial, as
                    //!< CHOLMOD chooses), with lapedit's own sweeps and rank-1 updates.
    SimplicialLLT,  //!< Eigen's SimplicialLLT, with lapedit's own multi-column sweeps.
};

const char* to_string(SolverBackend backend);

//! The backend used when none is named (chosen by measurement, docs/solvers.md).
SolverBackend default_solver_backend();

//! The layout of CHOLMOD's factor. Supernodal stores columns with the same pattern as dense
//! blocks (row ids once per block) and factors them with BLAS (Debian's OpenBLAS, see
//! docs/solvers.md); simplicial factors column by column. Auto lets CHOLMOD choose (supernodal
//! when the flops per factor entry pay for BLAS, which on the editing systems from about 10K
//! vertices on they do). The sweeps read either layout in place.
enum class CholmodLayout { Auto, Supernodal, Simplicial };

const char* to_string(CholmodLayout layout);

//! Where the sweeps read a CHOLMOD supernodal factor. A copy in lapedit's column layout
//! (12 bytes an entry, reordered for two threads) sweeps faster here than the supernodal
//! blocks in place (docs/solvers.md), so Auto makes it while it is small; past its limit the
//! factor is swept in place, one numeric copy in memory.
enum class SweepLayout {
    Auto,        //!< copy while 12 B × entries ≤ sweep_copy_max_bytes
    AutoFrames,  //!< a factor swept on every frame (ARAP's global step): copy while
                 //!< ≤ sweep_copy_max_bytes_frames
    InPlace,
    Copy,
};

const char* to_string(SweepLayout layout);

//! Auto's limit for the copy (12 bytes an entry): a linear method's drags run on basis
//! functions, not sweeps, so a larger factor is not held twice.
constexpr long long sweep_copy_max_bytes = 128LL << 20;
//! AutoFrames' limit: a factor swept on every frame (ARAP's global step) is worth a larger copy.
//! docs/solvers.md, "Supernodal factors: a copy, or in place", says which of the bench's factors
//! fall on which side.
constexpr long long sweep_copy_max_bytes_frames = 512LL << 20;

//! Whether `layout` copies a supernodal factor of `entries` stored values (CHOLMOD's xsize).
bool sweep_layout_copies(SweepLayout layout, long long entries);

//! How solve() runs its triangular sweeps. The default is right for every use; the others are
//! there for tests and benchmarks (docs/solvers.md has the figures).
enum class SolveKernel {
    Auto,      //!< Parallel when the factor is large enough to pay for a thread, else Serial.
    Parallel,  //!< lapedit's one-pass sweeps, two subtrees of the elimination tree on two
               //!< threads; bitwise the same result as Serial.
    Serial,    //!< lapedit's one-pass sweeps (all right-hand sides per factor entry) on one
               //!< thread.
    Backend,   //!< the backend's own solve: Eigen's SimplicialLLT::solve (one pass per column)
               //!< or cholmod_solve2 (BLAS on the supernodes).
};

const char* to_string(SolveKernel kernel);

//! Cholesky factorization A = P'LL'P of a symmetric positive definite matrix, computed once and
//! reused for any number of solves. Moving a handle only calls solve(). A moved-from
//! Factorization reports ready() false and may only be assigned to or destroyed.
class Factorization {
public:
    explicit Factorization(SolverBackend backend = default_solver_backend(),
                           CholmodLayout layout = CholmodLayout::Auto,
                           SweepLayout sweep_layout = SweepLayout::Auto);
    ~Factorization();
    Factorization(Factorization&&) noexcept;
    Factorization& operator=(Factorization&&) noexcept;
    Factorization(const Factorization&) = delete;
    Factorization& operator=(const Factorization&) = delete;

    //! Symbolic analysis (fill-reducing ordering) and numeric factorization of A (#n by #n,
    //! both triangles stored).
    //! \throw SolverException if A is not square or not positive definite (also when it is
    //! only numerically so: a pivot below 1e-12 of its diagonal entry); the previous
    //! factorization is then dropped (ready() is false), never left half-updated, while the new
    //! symbolic analysis is kept for refactor(). InvalidInputException if an entry is not
    //! finite.
    void compute(const SparseMatrix& A);

    //! Numeric factorization only, reusing the symbolic analysis of the last compute(); A must
    //! have the same sparsity pattern.
    //! \throw SolverException as compute(), or if no analysis exists or the size differs.
    void refactor(const SparseMatrix& A);

    //! X = A⁻¹B for B #n by k, all k columns in one sweep over the factor.
    //! \throw SolverException if not ready() or B has the wrong number of rows.
    //! Safe to call from several threads at once (except with SolveKernel::Backend on
    //! CHOLMOD, which serialises on an internal lock).
    MatrixXd solve(const MatrixXd& B) const;

    //! solve() with a chosen kernel (tests and benchmarks).
    MatrixXd solve(const MatrixXd& B, SolveKernel kernel) const;

    //! Adds `delta` to A(row, row) by a rank-1 update (delta > 0) or downdate (delta < 0) of
    //! the factor instead of refactoring: adding or removing a soft anchor of weight w is
    //! delta = ±w². Cost is proportional to the path from the row to the root of the
    //! elimination tree (plus one copy of the factor for the sweeps), not to a factorization.
    //! \throw SolverException if the backend is not Cholmod, not ready(), row is out of
    //! range, or a downdate leaves the matrix not positive definite (then ready() is false
    //! and refactor() is needed).
    void update_diagonal(int row, double delta);

    //! True when the last compute() started from a kept analysis (keep_analysis) instead of
    //! analysing.
    bool reused_analysis() const;

    //! Wall time of the last compute()'s symbolic analysis and of the last numeric
    //! factorization (compute() or refactor(), including the copy into the sweep layout), in
    //! seconds; 0 before the first. For the Info panel and `lapedit bench`.
    double analyze_seconds() const;
    double factor_seconds() const;

    //! Entries of the factor L that the sweeps stream (0 if not ready()).
    long long factor_nonzeros() const;
    //! Bytes one triangular sweep reads from the factor (values, row ids, column pointers).
    long long factor_bytes() const;
    //! Bytes the factorization holds: the sweep layout, the backend's own factor (CHOLMOD's
    //! supernodal values and row ids, or Eigen's L), and the LDLᵀ copy update_diagonal() makes.
    //! What a cache of prepared structures is bounded by.
    long long memory_bytes() const;
    //! Columns of the two independent subtrees the parallel sweep runs side by side, and of
    //! the serial top part; {0, 0, n} when the parallel sweep would run serially. For tests
    //! and benchmarks.
    std::array<int, 3> sweep_partition() const;

    //! True when the current factor is CHOLMOD's supernodal one (false for simplicial, for
    //! SimplicialLLT and after update_diagonal(), which works on a simplicial copy).
    bool supernodal() const;
    //! True when the sweeps read that supernodal factor in place (no copy).
    bool swept_in_place() const;

    bool ready() const;
    int rows() const;
    SolverBackend backend() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

//! Symbolic analyses kept for later factorizations (CHOLMOD). A compute() of a matrix whose
//! sparsity pattern is exactly that of a kept analysis (same size, column pointers and row ids,
//! same CholmodLayout) starts from a copy of it instead of analysing. AMD and the supernodal
//! analysis read the pattern alone, so the numeric factorization then is the same computation
//! on the same analysis: the factor and every solve are bitwise what compute() alone gives.
//! Analyses are kept by keep_analysis() and by the compute() calls on a thread inside a
//! KeepAnalysesScope or an AnalysisOnlyScope (the SolveService's threads); elsewhere compute()
//! only looks. Process-wide and thread-safe; at most kept_analyses_max analyses and
//! kept_analyses_max_bytes bytes together (the least recently used leave first).
constexpr int kept_analyses_max = 4;
constexpr std::int64_t kept_analyses_max_bytes = std::int64_t(512) << 20;

//! Analyses A's pattern (#n by #n, both triangles stored) and keeps it, unless one is kept.
//! \return false for a backend without a kept analysis (SimplicialLLT) or an empty A.
//! \throw SolverException if A is not square or the analysis fails.
bool keep_analysis(const SparseMatrix& A, SolverBackend backend = default_solver_backend(),
                   CholmodLayout layout = CholmodLayout::Auto);
//! How many analyses are kept and their bytes (tests and the bench).
int kept_analysis_count();
std::int64_t kept_analysis_bytes();
//! Drops every kept analysis (tests; a factorization holding a copy keeps it).
void drop_kept_analyses();

//! While one lives on a thread, every compute() on that thread keeps the analysis it makes.
class KeepAnalysesScope {
public:
    KeepAnalysesScope();
    ~KeepAnalysesScope();
    KeepAnalysesScope(const KeepAnalysesScope&) = delete;
    KeepAnalysesScope& operator=(const KeepAnalysesScope&) = delete;

private:
    int previous_;
};

//! Thrown by compute() under an AnalysisOnlyScope once the analysis is kept. Not a
//! std::exception, so the handlers of a preparation do not take it for a failure.
struct AnalysisKept {};

//! While one lives on a thread, every compute() on that thread keeps the analysis of its
//! matrix and throws AnalysisKept instead of factoring: a method's preparation run under it
//! stops right after its system's analysis (what the SolveService does when a mesh opens).
class AnalysisOnlyScope {
public:
    AnalysisOnlyScope();
    ~AnalysisOnlyScope();
    AnalysisOnlyScope(const AnalysisOnlyScope&) = delete;
    AnalysisOnlyScope& operator=(const AnalysisOnlyScope&) = delete;

private:
    int previous_;
};

}  // namespace lapedit
