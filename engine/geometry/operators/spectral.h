#pragma once

//! \file Spectral analysis of the symmetric Laplacian: the seed's `-spectral name` (eigenvalues
//! and eigenvectors of L = D − W, smallest first) and its "if I had more time": projecting the
//! coordinates onto the first K eigenvectors, a low-pass filter / compression of the shape.
//!
//! Two problems:
//! - standard:    L φ = λ φ,   eigenvectors orthonormal (ΦᵀΦ = I);
//! - generalized: L φ = λ M φ, M the diagonal mass matrix (mixed Voronoi by default),
//!   eigenvectors M-orthonormal (ΦᵀMΦ = I). On a unit sphere λ ≈ l(l+1) with multiplicity
//!   2l+1, the eigenvalues of the smooth Laplace–Beltrami operator.
//!
//! L is positive semi-definite for every weight option (the cotangent Laplacian is the P1
//! stiffness matrix, so even negative cotangent weights keep it PSD), with one zero eigenvalue
//! per connected component (the component's indicator vector). Isolated vertices are components
//! of their own: each adds one zero eigenvalue. Because M has zero mass at an isolated vertex,
//! which would make the pencil (L, M) singular there, the generalized problem gives each
//! isolated vertex the mean mass of the other vertices (its eigenvector is then the scaled
//! indicator, and the reconstruction reproduces its position exactly).
//!
//! Solvers (`SpectralMethod::Auto` picks):
//! - Lanczos (Spectra's implicitly restarted shift-invert Lanczos) around a small negative
//!   shift σ = −1e-6·s (s the mean of diag(L), divided by the mean mass for the generalized
//!   problem), so L − σM is positive definite; it is factored once by lapedit's Factorization and
//!   every Lanczos step is one back-substitution. A single Krylov space sees one direction per
//!   distinct eigenvalue, so on symmetric meshes copies of a repeated eigenvalue can be missed;
//!   each run is therefore followed by a short run (8 pairs) in the orthogonal complement of
//!   the pairs found, merging anything smaller than the largest found, until nothing is (one
//!   extra run when nothing was missed). Used when 2·count ≤ #V and #V > 256.
//! - dense (Eigen's SelfAdjointEigenSolver on M^{-1/2} L M^{-1/2}, O(#V³) time, 8·#V² bytes):
//!   used for count = -1 (all pairs: Lanczos cannot return all of them), 2·count > #V, or
//!   #V ≤ 256. Refused above `max_dense_vertices`.
//!
//! Budget: before anything is built, the request's memory and time are estimated
//! (estimate_spectral_cost) and a request beyond `SpectralOptions::budget` is refused with the
//! estimate in the message; an out-of-memory inside is a SolverException naming the step.

#include <cstdint>
#include <string>

#include "engine/geometry/core/progress.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/mesh/mesh.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

enum class SpectralMethod {
    Auto,     //!< Lanczos or dense by the rule in the file comment.
    Lanczos,  //!< Always shift-invert Lanczos (needs 1 ≤ count ≤ #V − 1).
    Dense,    //!< Always the dense solver.
};

//! Human-readable name: "auto" / "lanczos" / "dense".
const char* to_string(SpectralMethod method);

//! The machine's physical memory in bytes (sysconf), 16 GiB if it cannot be read.
std::int64_t physical_memory_bytes();

//! What one spectral request may cost; a request estimated above either is refused.
struct SpectralBudget {
    std::int64_t max_bytes = physical_memory_bytes() / 2;
    double max_seconds = 600;
};

//! The default budget: half the physical memory and 10 minutes.
inline SpectralBudget default_spectral_budget() {
    return {};
}

//! Estimated peak memory and time of one spectral request, before it starts.
struct SpectralCost {
    SpectralMethod method = SpectralMethod::Dense;  //!< the solver the request runs (never Auto)
    int count = 0;                                  //!< pairs asked for (all = #V)
    std::int64_t bytes = 0;                         //!< peak memory of the solve
    double seconds = 0;                             //!< wall time at a conservative flop rate
};

//! The cost of `count` pairs (-1: all) of a #V = `vertices` mesh by `method` (Auto resolved by
//! the rule in the file comment). Dense: three #V² matrices at once (the Laplacian made dense,
//! the scaled copy, the eigenvectors) and ≈ 9 #V³ flops. Lanczos: the Krylov basis of ncv
//! vectors and the Rayleigh–Ritz step's six #V × count blocks, the Cholesky factor, and
//! ≈ 12 #V (ncv² + count²) flops plus the factorization's. Rates: 3 GFLOP/s dense, 2 GFLOP/s
//! Lanczos, those of one core of a slow machine, so that the estimate errs towards refusing
//! (docs/robustness.md, "Budgets and progress").
SpectralCost estimate_spectral_cost(int vertices, int count, SpectralMethod method);

//! "12.3 GB and 85 min": how a cost or a limit is said in messages.
std::string describe_bytes(std::int64_t bytes);
std::string describe_seconds(double seconds);

//! Options of laplacian_eigenpairs.
struct SpectralOptions {
    //! Number of eigenpairs, smallest first: 1 ≤ count ≤ #V, or -1 for all #V of them. A count
    //! above #V is an error, not clamped, so a caller never gets fewer pairs than it asked for.
    int count = 100;
    //! Weights of L = D − W (cotangent by default; Weights::Uniform for the seed's umbrella).
    WeightOptions weights;
    //! Solve L φ = λ M φ (M-orthonormal eigenvectors) instead of L φ = λ φ.
    bool generalized = false;
    //! Mass matrix of the generalized problem.
    MassType mass = MassType::MixedVoronoi;
    SpectralMethod method = SpectralMethod::Auto;
    //! Lanczos: relative tolerance on the shift-inverted Ritz values (Spectra's `tol`).
    double tolerance = 1e-10;
    //! Lanczos: maximum number of implicit restarts.
    int max_iterations = 1000;
    //! Dense solver: refuse meshes with more vertices than this (memory 8·#V² bytes).
    int max_dense_vertices = 20000;
    //! Lanczos: the Cholesky that factors L − σM.
    SolverBackend backend = default_solver_backend();
    //! The most this request may cost (estimate_spectral_cost); refused before it starts above.
    SpectralBudget budget = default_spectral_budget();
    //! Hears "eigenpairs: ..." stages (the Lanczos operator applications as they run) and
    //! cancels between them; null: none. The dense solver cannot be cancelled inside.
    Progress* progress = nullptr;
};

//! Eigenpairs of the symmetric Laplacian, ascending.
struct SpectralResult {
    //! #K eigenvalues, ascending (the first ones ≈ 0, one per connected component).
    VectorXd values;
    //! #V by #K eigenvectors, column k for values(k); orthonormal in the inner product given by
    //! `mass`. Sign fixed so that each column's entry of largest magnitude is positive.
    MatrixXd vectors;
    //! #V diagonal of the inner product: the masses used (isolated vertices filled in as
    //! described in the file comment) for the generalized problem, all ones for the standard one.
    VectorXd mass;
    //! The solver that produced the pairs (Lanczos or Dense, never Auto).
    SpectralMethod method = SpectralMethod::Dense;
    //! Lanczos restarts and operator applications (one back-substitution each); 0 for dense.
    int iterations = 0;
    int operations = 0;
    //! Lanczos runs: the first, then one per check in the complement of the pairs found (which
    //! catches copies of repeated eigenvalues one Krylov space cannot see); 0 for dense.
    int passes = 0;
};

//! The first `options.count` eigenpairs of L (or of the pencil (L, M)), smallest first.
//! \throw InvalidInputException for an empty mesh, a mesh without faces, a count of 0, below -1
//! or above #V, a count of #V with SpectralMethod::Lanczos, a non-positive mass at a vertex
//! that has faces (generalized problem), a dense solve above max_dense_vertices, or a request
//! whose estimated cost exceeds options.budget (the message gives the estimate and the limit).
//! \throw SolverException if L − σM cannot be factored, Lanczos does not converge (the
//! message says how many of the pairs converged after how many restarts), or memory runs out
//! (the message names the step).
//! \throw CancelledException once options.progress is cancelled.
SpectralResult laplacian_eigenpairs(const Mesh& mesh, const SpectralOptions& options = {});

//! Spectral coefficients C = ΦᵀMV (#K by 3) of positions V (#V by 3), M = diag(result.mass).
//! \throw InvalidInputException if V does not have #V = result.vectors.rows() rows.
MatrixXd spectral_coefficients(const MatrixXd& V, const SpectralResult& result);

//! Positions rebuilt from the first K eigenvectors: Φ_K Φ_Kᵀ M V (#V by 3). K = #V (all pairs)
//! reproduces V exactly; small K is a smooth version of the shape (a low-pass filter).
//! \throw InvalidInputException if K is not in [1, #K] or V has the wrong number of rows.
MatrixXd spectral_reconstruction(const MatrixXd& V, const SpectralResult& result, int K);

//! One-shot: eigenpairs with count = K (options.count is ignored; K = -1 means all) and the
//! reconstruction of the mesh's positions from them.
//! \throw as laplacian_eigenpairs.
MatrixXd spectral_reconstruction(const Mesh& mesh, int K, const SpectralOptions& options = {});

//! Reconstruction error for every K = 1..#K: errors(K−1) = ‖V − Φ_K Φ_Kᵀ M V‖_M / sqrt(Σ m),
//! the area-weighted (generalized) or plain (standard) RMS distance of the rebuilt vertices
//! from V. Non-increasing in K (orthogonal projection onto nested subspaces); 0 at K = #V.
//! \throw InvalidInputException if V has the wrong number of rows.
VectorXd spectral_reconstruction_errors(const MatrixXd& V, const SpectralResult& result);

//! The seed's `-spectral name` output: `<name>values.txt` (one eigenvalue per line, ascending)
//! and `<name>vectors.txt` (#V rows, one column per eigenvector), each written atomically.
//! \throw IOException if a file cannot be written.
void write_spectrum(const std::string& name, const SpectralResult& result);

}  // namespace lapedit
