#pragma once

//! \file Bi-Laplacian ("biharmonic") editing: the displacement d = V′ − V_rest minimizes the
//! thin-plate energy ½ dᵀ (L M⁻¹ L) d with d = 0 on every vertex outside the region of interest
//! and d = t − v_rest on the handles (Botsch & Kobbelt 2004; Jacobson et al. 2010). The second
//! source document's suggested fix for the ROI editing's kink at the region boundary.
//!
//! L = D − W is the symmetric (cotangent) Laplacian and M the mixed-Voronoi mass matrix
//! (laplacian.h); Q = L M⁻¹ L is the standard discretization of the bi-Laplacian Δ².
//!
//! Why the displacement: minimizing over the positions with the rest pose's right-hand side,
//! ½ V′ᵀ Q V′ − V′ᵀ Q V_rest, is the same problem (its minimizer is V_rest + d). Minimizing
//! ½ V′ᵀ Q V′ alone would instead flatten the shape to a thin plate. Solving for d keeps the
//! rest detail exactly (d is smooth, V_rest carries the detail), and handles at their rest
//! positions give d = 0 and the rest mesh bit for bit.
//!
//! Why two fixed rings: Δ² is fourth order and wants two boundary conditions, the position and
//! the cross-boundary derivative. The discrete equation (Q d)_i = 0 at a free vertex next to the
//! boundary reaches two rings out (its own one-ring's Laplacians, each over its one-ring), so
//! the first two rings outside the ROI, held at d = 0, carry both: d and its gradient vanish
//! across the boundary and the deformation fades in with C¹ continuity. A system over the ROI
//! and one ring only would lose the ring's Laplacian rows (their stencils need the second ring),
//! leave the derivative free, and bring back the kink of the Laplacian ROI editing.
//!
//! The system is built over the ROI and its two rings only, so precompute and solve cost
//! scales with the ROI, not the mesh (apart from building L and M once).

#include <vector>

#include "engine/geometry/deform/deformation_patch.h"
#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

struct BilaplacianOptions {
    WeightOptions weights;                   //!< cotangent, unclamped (Q is PSD regardless)
    MassType mass = MassType::MixedVoronoi;  //!< M
    SolverBackend backend = default_solver_backend();
};

//! Everything that depends on the constraint structure (handles, ROI, options), not on the
//! targets. Built by bilaplacian_precompute; read-only afterwards (solves may run concurrently).
struct BilaplacianData {
    std::vector<int> handles;  //!< #h handle vertex ids, as given
    DeformationPatch patch;    //!< ROI (all vertices without one) and the two fixed rings
    MatrixXd rest;             //!< #V by 3 rest positions
    //! Over the patch (local ids): Q = L M⁻¹ L; known = the handles (in order), then the two
    //! rings and any isolated vertex of the ROI (displacement 0).
    MinQuadWithFixedData system;
};

//! Factors the bi-Laplacian system of one constraint structure (see deformation_patch.h).
//! `rest` #V by 3 positions via the mesh; `handles` #h ids; `roi` empty = whole mesh.
//! \throw InvalidInputException for bad ids, a handle outside the ROI, a component without a
//! fixed vertex, or a non-isolated vertex of zero area; SolverException if the factorization
//! fails. `data` is left as it was on failure.
void bilaplacian_precompute(const Mesh& rest, const std::vector<int>& handles,
                            const std::vector<int>& roi, const BilaplacianOptions& options,
                            BilaplacianData& data);

//! Makes `handles` the handles of `data` without a new factorization (the same ROI): solves
//! then go through the prepared factor and a low-rank correction for the added and released
//! handles (min_quad_with_fixed_change_known), equal to a precompute with these handles up to
//! rounding. Returns false, leaving `data` as it was, if more than `max_touched` handles changed
//! since the precompute or nothing would be free (precompute instead).
//! \throw InvalidInputException as bilaplacian_precompute for bad handles; SolverException if
//! the changed system is singular. `data` is unchanged then.
bool bilaplacian_change_handles(const Mesh& rest, BilaplacianData& data,
                                const std::vector<int>& handles,
                                int max_touched = kMaxChangedAnchors);

//! Deformed positions (#V by 3) for `handle_targets` (#h by 3, in the order of `handles`):
//! one back-substitution. Handles land exactly on their targets; vertices outside the ROI keep
//! their rest positions bit for bit.
//! \throw InvalidInputException if the targets have the wrong shape or a non-finite entry.
MatrixXd bilaplacian_solve(const BilaplacianData& data, const MatrixXd& handle_targets);

//! One-shot precompute + solve (tests, batch runs).
MatrixXd bilaplacian_deform(const Mesh& rest, const std::vector<int>& handles,
                            const std::vector<int>& roi, const MatrixXd& handle_targets,
                            const BilaplacianOptions& options = {});

}  // namespace lapedit
