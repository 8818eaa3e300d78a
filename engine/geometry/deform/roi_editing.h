#pragma once

//! \file Region-of-interest editing (the second source document): only the vertices of a region
//! of interest (ROI) move. Vertices outside it are held at their rest positions, the handles
//! inside it are pulled to targets, and the rest of the ROI keeps its Laplacian coordinates
//! δ = L·V_rest (normalized L = I − D⁻¹W of the rest pose).
//!
//! Two handle modes, which the second document compares:
//! - KeepLaplacianRow (default, the document's choice): minimize
//!   Σ_{i∈ROI} ‖L_i V′ − δ_i‖² + w² Σ_h ‖v′_h − t_h‖² over the ROI's positions, outside vertices
//!   hard-fixed. The handle's own Laplacian row is kept, so the surface stays smooth across it;
//!   the handle reaches its target only up to the soft weight w (1000, as in the document).
//! - BoundaryCondition (Poisson style): the handle is hard-fixed at its target and its row is
//!   dropped; the other ROI rows are met exactly. The result is smooth between the constraints
//!   but, as the document observes, not across the handle: it forms a spike.
//!
//! Solved for the displacement D = V′ − V_rest: since δ = L·V_rest, each ROI row is
//! ‖L_i D‖², D = 0 outside, and the handle terms are ‖d_h − (t_h − v_h)‖². Targets at the rest
//! positions therefore give D = 0, i.e. the rest mesh bitwise.
//!
//! Only the ROI is factored: the rows of L for ROI vertices involve the ROI and its one-ring, so
//! the system lives on those vertices (min_quad_with_fixed with the ring known), and its weights
//! come from the faces touching the ROI (their rows equal those of the whole mesh). Precompute
//! cost is O(#F) for one scan of the faces plus the factorization of a |ROI|-sized matrix.
//!
//! Solvability: every connected component of the ROI that has a neighbour outside the ROI is
//! held by it (L restricted to such a part is non-singular). A part with no outside neighbour is
//! a whole connected component of the mesh; L's kernel there is the constant translation, so it
//! is solvable exactly when it contains a handle (in either mode: a kept handle row plus the
//! handle term, or a hard-fixed handle, pins the translation). Precompute checks this.

#include <vector>

#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

enum class RoiHandleMode {
    KeepLaplacianRow,   //!< (a) the handle keeps its L row, soft target of weight w (default)
    BoundaryCondition,  //!< (b) the handle is hard-fixed, its L row dropped
                        //!< (`-roi_handle_boundary`)
};

const char* to_string(RoiHandleMode mode);

struct RoiEditingOptions {
    WeightOptions weights;  //!< cotangent by default
    RoiHandleMode handle_mode = RoiHandleMode::KeepLaplacianRow;
    double handle_weight = 1000.0;  //!< w of the soft handle terms (KeepLaplacianRow only)
    SolverBackend backend = default_solver_backend();
};

//! A handle's place in the local system: a row of the linear term (soft) or of the known
//! values (hard), and the handle's index in `handles`.
struct RoiHandleRow {
    int row = 0;
    int handle = 0;
};

//! Everything that depends on the ROI, the handle set and the options, not on the targets.
struct RoiEditingData {
    RoiEditingOptions options;
    std::vector<int> handles;  //!< #h handle ids, as given
    MatrixXd rest;             //!< #V by 3 rest positions (the returned outside rows)
    //! Global ids of the local system's vertices: first the `num_solved` ROI vertices solved for
    //! (ascending), then the held ones, ascending: the ROI's one-ring outside it, and in
    //! BoundaryCondition mode the handles.
    std::vector<int> local_to_global;
    int num_solved = 0;
    std::vector<RoiHandleRow> soft_rows;  //!< kept-row handles: local rows with the w² term
    std::vector<RoiHandleRow> held_rows;  //!< hard handles in the system: rows of the known values
    std::vector<int> hard_handles;  //!< indices into `handles` placed exactly at their targets
    MinQuadWithFixedData system;    //!< Q = AᵀA (+ w² on kept handles), the held vertices known
};

//! \param rest     the rest mesh (its positions define δ and are returned outside the ROI)
//! \param roi      #r vertex ids of the region of interest (any order, duplicates ignored)
//! \param handles  #h ids of the handles, each inside the ROI, none repeated (may be empty)
//! \throw InvalidInputException for an empty ROI, an out-of-range id, a handle outside the ROI
//! or repeated (named), a non-positive or non-finite handle weight, a ROI part that covers a
//! whole connected component without a handle (named), or a ROI vertex whose weights sum to
//! zero or less (named). SolverException if the system is not positive definite.
void roi_editing_precompute(const Mesh& rest, const std::vector<int>& roi,
                            const std::vector<int>& handles, const RoiEditingOptions& options,
                            RoiEditingData& data);

//! All #V positions for the handle targets (#h by 3, in the order of `handles`). Rows outside the
//! ROI are the rest positions bitwise; in BoundaryCondition mode the handles are exactly at
//! their targets.
//! \throw InvalidInputException if the targets are not #h by 3 or not finite.
MatrixXd roi_editing_solve(const RoiEditingData& data, const MatrixXd& handle_targets);

//! One-shot precompute + solve (tests, batch runs).
MatrixXd roi_editing(const Mesh& rest, const std::vector<int>& roi, const std::vector<int>& handles,
                     const MatrixXd& handle_targets, const RoiEditingOptions& options = {});

}  // namespace lapedit
