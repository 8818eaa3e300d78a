#pragma once

//! \file As-rigid-as-possible surface modeling (Sorkine & Alexa 2007): minimize
//!     E(V′, R) = Σ_i Σ_{j∈N(i)} w_ij ‖(v′_i − v′_j) − R_i (v_i − v_j)‖²
//! over the deformed positions V′ and one rotation R_i per vertex, with the handles at their
//! targets and every vertex outside the region of interest at its rest position.
//!
//! Each iteration alternates the two exact block minimizations:
//! - local: R_i = argmin over SO(3) = V Uᵀ from the SVD U Σ Vᵀ of the covariance
//!   S_i = Σ_j w_ij e_ij e′_ijᵀ (e rest edges, e′ deformed ones); if det < 0 the column of U of
//!   the smallest singular value changes sign (the best rotation, not a reflection). Computed
//!   by best_rotations (arap_rotation.h), a 3 by 3 one-sided Jacobi SVD four vertices at a
//!   time;
//! - global: L V′ = b with L = D − W and b_i = Σ_j (w_ij/2)(R_i + R_j)(v_i − v_j), the handles
//!   and the ROI's boundary ring known. L is factored once in precompute
//!   (min_quad_with_fixed); an iteration only rebuilds b (straight into the factor's row
//!   order, the known rows' part Q_uk·Y computed once per solve) and back-substitutes the three
//!   columns in one sweep.
//!
//! Weights: cotangent, clamped at 0 by default. Both steps minimize E exactly only when every
//! w_ij ≥ 0: with a negative weight L can be indefinite, the global step is then a saddle
//! point rather than a minimum, and E may rise between iterations (or go negative).
//!
//! Polygon meshes (WeightOptions::polygons = Polygon): N(i) and w_ij are those of the polygon
//! Laplacian's W, every corner pair of each polygon around i (its sides and its diagonals) with
//! the polygon weights, clamped at 0 like the cotangent ones. Over the operator's pairs rather
//! than the sides alone or the fan's edges: the global step then factors exactly the polygon
//! Laplacian the other methods use, and the rotation fit of a quad sees both its diagonals, not
//! the one its fan happens to have. Fan: the fan triangulation's edges and cotangent weights.
//!
//! ROI: ARAP is second order, so one fixed ring around the ROI bounds the global step; the
//! second ring enters through the ring-1 rotations (their edges to ring 2 are in E). Vertices
//! beyond keep their rest positions and rotation I and add nothing to E, so the work of an
//! iteration scales with the ROI.
//!
//! Warm start: ArapData::guess is the initial guess of the next solve: the rest positions after
//! precompute, the solve's result after each solve (in an interactive drag, the previous
//! frame). Assign to it to start elsewhere (e.g. data.guess = data.rest to start cold, or the
//! current positions after a re-precompute when a handle is added).

#include <vector>

#include "engine/geometry/core/progress.h"
#include "engine/geometry/deform/deformation_patch.h"
#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

//! The most iterations one solve runs (a bound on its time: ~10⁴ back-substitutions).
inline constexpr int kArapMaxIterations = 10000;

struct ArapOptions {
    //! Cotangent, clamped at 0: the monotone-energy guarantee needs w ≥ 0 (see the file comment).
    WeightOptions weights{Weights::Cotangent, true, 0.0};
    //! Iterations of the solve without an explicit count (`lap -iterations k`), at most
    //! kArapMaxIterations.
    int iterations = 10;
    //! Stop early once an iteration lowers the energy by no more than `tolerance` times the
    //! energy before it: E_{k-1} − E_k <= tolerance · E_{k-1}. 0 runs every iteration.
    double tolerance = 0;
    //! Threads of the local step and the right-hand side: 1, or 2. Two threads take fixed
    //! chunks of 256 vertices from one counter and the chunks' energies are added in chunk
    //! order, so the result is bitwise the same with 1 or 2; a second thread that gets no core
    //! on a shared machine costs little more than its start. Below 8192 rotation vertices one
    //! thread runs either way (a step is then well under a millisecond), and on a one-core
    //! machine.
    int threads = 2;
    SolverBackend backend = default_solver_backend();
};

//! The constraint structure of one ARAP problem, its factored global step, the warm-start guess
//! and the solve's workspaces. A solve mutates it: one solve at a time per object.
struct ArapData {
    ArapOptions options;
    std::vector<int> handles;  //!< #h handle vertex ids, as given
    DeformationPatch patch;    //!< ROI (all vertices without one), ring 1 (fixed), ring 2
    MatrixXd rest;             //!< #V by 3 rest positions
    MatrixXd guess;            //!< #V by 3 initial guess of the next solve (see the file comment)

    //! Half-edges out of each rotation vertex (local ids 0 .. #ROI + #ring1), CSR: the
    //! neighbour's local id, w_ij and the rest edge v_i − v_j (3 by #half-edges).
    std::vector<int> offsets;
    std::vector<int> neighbors;
    std::vector<double> weights;
    Eigen::Matrix3Xd rest_edges;
    std::vector<int> twins;  //!< the half-edge b → a of each ROI half-edge a → b (-1 elsewhere)

    //! Global step over the ROI and ring 1 (local ids): Q = L; known = the handles (in order),
    //! then ring 1 and any isolated vertex of the ROI, at their rest positions.
    MinQuadWithFixedData system;
    MatrixXd known_values;  //!< #known by 3; the handles' rows are the targets of each solve

    // Workspaces of the solve, sized once in precompute.
    std::vector<Eigen::Matrix3d> rotations;    //!< #ROI + #ring1
    std::vector<Eigen::Matrix3d> covariances;  //!< #ROI + #ring1: S_i of the last local step
    Eigen::Matrix3Xd rotated_edges;     //!< 3 by #half-edges: R_i e_ij of the last local step
    std::vector<double> vertex_energy;  //!< #ROI + #ring1: each one's E of the last local step
    std::vector<char> moved;            //!< #patch: moved since the last solve's local step
    //! The rotations, energies and `positions` are those of the last solve's final local step
    //! (false after precompute). The next solve's first local step then recomputes only the
    //! vertices next to one that moved (in an interactive drag, those around the handles),
    //! with the same bits as a full local step.
    bool local_valid = false;
    Eigen::Matrix3Xd positions;  //!< 3 by #patch, local
    MatrixXd rhs;                //!< #unknown by 3, in system.unknown's order
    MatrixXd known_term;         //!< #unknown by 3: Q_uk · known_values
    MatrixXd factored_rhs;       //!< #factored by 3: rhs in the factor's rows (after a correction)
    std::vector<double> chunk_sums;  //!< energy of each chunk of the local step
};

struct ArapResult {
    MatrixXd positions;  //!< #V by 3
    //! E of the initial guess (handles moved onto their targets) with its best rotations.
    double initial_energy = 0;
    //! One per iteration run: E(V′_k, R(V′_k)) after iteration k, the rotations the best for V′_k,
    //! so this is the ARAP energy of the positions returned so far. Non-increasing for w ≥ 0.
    std::vector<double> energy;
    std::vector<double> iteration_seconds;  //!< wall time of each iteration run
    std::vector<double> global_seconds;     //!< each iteration run: right-hand side and solve
    std::vector<double> local_seconds;      //!< each iteration run: rotations (and the energy)
};

//! Builds and factors the ARAP problem of one constraint structure (see deformation_patch.h):
//! `handles` #h ids, `roi` empty = whole mesh. Sets data.guess to the rest positions.
//! \throw InvalidInputException for bad ids, a handle outside the ROI, a component without a
//! fixed vertex, or bad options (threads not 1 or 2, iterations outside
//! [1, kArapMaxIterations], a negative tolerance); SolverException if the
//! factorization fails (e.g. a free vertex whose clamped weights are all zero). `data` is left
//! as it was on failure.
void arap_precompute(const Mesh& rest, const std::vector<int>& handles, const std::vector<int>& roi,
                     const ArapOptions& options, ArapData& data);

//! Makes `handles` the handles of `data` without a new factorization: the global step then
//! solves through the factor of the prepared handles and a low-rank correction for the handles
//! added and released (min_quad_with_fixed_change_known; one solve with a column per newly
//! changed handle). Equal to a precompute with these handles up to rounding; the warm start
//! (data.guess, the rotations) is kept. Returns false, leaving `data` as it was, if the change
//! needs a precompute: more than `max_touched` handles changed since it, or no vertex would be
//! free.
//! \throw InvalidInputException as arap_precompute for bad handles; SolverException if the
//! changed system is singular. `data` is unchanged then.
bool arap_change_handles(const Mesh& rest, ArapData& data, const std::vector<int>& handles,
                         int max_touched = kMaxChangedAnchors);

//! Up to `iterations` local/global iterations (stopping early by `tolerance`, see ArapOptions)
//! from data.guess with the handles at `targets` (#h by
//! 3, in the order of `handles`); data.guess becomes the result. Per iteration: the rotations,
//! the right-hand side and one back-substitution; no factorization, no matrix assembly.
//! Handles land exactly on their targets; vertices outside the ROI keep their rest positions
//! bit for bit.
//! \throw InvalidInputException if the targets have the wrong shape or a non-finite entry,
//! iterations outside [1, kArapMaxIterations], a negative or non-finite tolerance, or
//! data.guess is not #V by 3 and finite. `data.guess` is unchanged then.
//! `progress` (null: none) hears "arap" before each iteration ("iteration k of n", fraction
//! k / n) and 1 at the end.
//! \throw CancelledException at the next iteration once `progress` is cancelled; data.guess is
//! unchanged then (the warm-start workspaces stay consistent).
ArapResult arap_solve(ArapData& data, const MatrixXd& targets, int iterations, double tolerance = 0,
                      Progress* progress = nullptr);

//! As above with data.options.iterations and data.options.tolerance.
ArapResult arap_solve(ArapData& data, const MatrixXd& targets);

//! One-shot precompute + solve from the rest pose (tests, batch runs).
ArapResult arap_deform(const Mesh& rest, const std::vector<int>& handles,
                       const std::vector<int>& roi, const MatrixXd& targets,
                       const ArapOptions& options = {});

}  // namespace lapedit
