#pragma once

//! \file Precomputed handle basis functions for the linear deformation methods (Botsch &
//! Kobbelt 2004, "An intuitive framework for real-time freeform modeling").
//!
//! Least squares (soft anchors), hard-constrained Laplacian, bi-Laplacian and ROI editing all
//! solve one fixed linear system per constraint structure, the same matrix for x, y and z, so
//! their result is affine in the anchor targets: with t_j the target of anchor j (a row),
//!     X(T) = X_0 + Σ_j g_j t_j
//! where g_j (#V by 1) is the response to a unit target of anchor j. For the anchors a drag
//! moves, the g_j are computed once per structure (one multi-column solve) and a drag frame is a
//! dense #V by (#columns) product instead of two triangular sweeps over the factor. The
//! anchors that do not move (fixed anchors) fold into X_0, the *offset*: the method's own solve
//! with the moving anchors' targets at 0.
//!
//! Blocks. The moving anchors are grouped into blocks, each with its own columns:
//! - a single handle (one anchor, 1 column): its coefficient row is its target;
//! - an affine region (#g anchors moved together by one 3×4 affine map M, anchor j going to
//!   t_j = M [p_j; 1] for its rest position p_j; 4 columns Σ_j g_j [p_jᵀ 1]): its four
//!   coefficient rows are Mᵀ. The columns do not depend on M, so moving the region by any
//!   affine map costs the same 4-column product.
//!
//! Use (the precompute/solve split of the methods):
//!     LeastSquaresEditingData data;  least_squares_editing_precompute(mesh, anchors, o, data);
//!     HandleBasis basis;
//!     if (handle_basis_precompute(data, {single_handle_block(3), affine_region_block(ids, P)},
//!                                 basis)) {
//!         handle_basis_set_offset(basis, least_squares_editing_solve(
//!                                     data, handle_basis_masked_targets(basis, T)), T);
//!         X = handle_basis_solve(basis, handle_basis_coefficients(basis, T, maps));
//!     }
//! The result equals the method's solve for the same targets up to rounding (relative
//! difference ~1e-14; tests/unit/test_handle_basis.cpp holds it to 1e-10). Anchors the method
//! places exactly on their targets (restored soft anchors, hard anchors, bi-Laplacian handles)
//! come out exactly too: their rows of G are the unit or [pᵀ 1] rows and their offset rows 0.
//!
//! Memory: #V × #columns × 8 bytes; precompute refuses (returns false) above
//! HandleBasisOptions::max_bytes, and the caller keeps solving by the sweep.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/roi_editing.h"

namespace lapedit {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

//! The anchors one block of basis columns moves, and how.
struct BasisBlock {
    std::vector<int> anchors;  //!< indices into the method's anchor (handle) list, as given
    //! Empty: a single handle (exactly one anchor, 1 column). Else #anchors by 3 rest positions
    //! p_j of an affine region (4 columns; need not be the mesh's rest positions, any frame in
    //! which the map M is expressed).
    MatrixXd rest;

    bool affine() const { return rest.rows() > 0; }
    int columns() const { return affine() ? 4 : 1; }
};

//! A block of one anchor (index into the method's anchor list) with its own column.
BasisBlock single_handle_block(int anchor);

//! A block of anchors moved by one 3×4 affine map: `rest` (#anchors by 3) the positions p_j
//! the map acts on, row j for anchors[j].
BasisBlock affine_region_block(std::vector<int> anchors, MatrixXd rest);

struct HandleBasisOptions {
    //! Largest G to build (#V × #columns × 8 bytes); above it precompute returns false.
    std::int64_t max_bytes = std::int64_t(512) << 20;
};

//! The basis of one constraint structure. Built by handle_basis_precompute; read-only during
//! solves (several threads may solve at once).
struct HandleBasis {
    int num_anchors = 0;             //!< #a of the method
    std::vector<BasisBlock> blocks;  //!< as given
    std::vector<int> first_column;   //!< #blocks + 1: block b owns columns [first, next)
    std::vector<char> moving;        //!< #a: anchor is in a block (masked out of the offset)
    MatrixXd G;                      //!< #V by #columns basis functions
    MatrixXd offset;                 //!< #V by 3 X_0 (empty until handle_basis_set_offset)
    MatrixXd offset_targets;         //!< #a by 3 masked targets X_0 was solved for
    //! The block anchors the method places exactly on their targets (restored soft anchors,
    //! hard anchors, bi-Laplacian handles): their vertex rows and anchor indices, so that
    //! handle_basis_frame puts them on the targets bit for bit, as the method's solve does.
    std::vector<int> exact_vertices, exact_anchors;

    int columns() const { return static_cast<int>(G.cols()); }
};

//! Builds G for `blocks` by one multi-column solve against the method's factor. Returns false
//! (and leaves `basis` empty) if G would exceed options.max_bytes.
//! \throw InvalidInputException for an anchor index out of range or in two blocks, a single
//! block without exactly one anchor, or an affine block whose rest rows do not match its
//! anchors or are not finite. `basis` is unchanged then.
bool handle_basis_precompute(const LeastSquaresEditingData& data,
                             const std::vector<BasisBlock>& blocks, HandleBasis& basis,
                             const HandleBasisOptions& options = {});
bool handle_basis_precompute(const HardEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options = {});
bool handle_basis_precompute(const BilaplacianData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options = {});
//! For ROI editing the anchors are the ROI data's handles.
bool handle_basis_precompute(const RoiEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options = {});

//! After the method's anchors were changed by a correction of its factor
//! (least_squares_editing_change_anchors, hard_editing_change_anchors,
//! bilaplacian_change_handles; `old_anchors` the anchors `basis` was built for), makes `basis`
//! serve `blocks` of the new anchors without a solve: its columns and its offset are corrected
//! (dense products), not recomputed. The columns it keeps already solve the previous changed
//! system, so only the rows whose state changed move them (system_correction_apply_changed,
//! O(#V) per column for one changed anchor); a new column and the offset take the whole
//! correction (system_correction_apply, O(#V · #touched)). A block must be one of the old
//! basis (the same anchor vertices in order, the same rest rows) or a single handle on a changed
//! anchor; the changed anchors that no block moves get a single-handle column of their own, so
//! the offset does not depend on their targets. Returns false if a block is neither (the
//! caller then precomputes the basis; `basis` may have been changed). Equal to a precompute up
//! to rounding.
bool handle_basis_update(const LeastSquaresEditingData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis);
bool handle_basis_update(const HardEditingData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis);
bool handle_basis_update(const BilaplacianData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis);

//! `targets` (#a by 3) with the rows of the block anchors set to 0: the targets for which the
//! method's own solve gives the offset X_0.
//! \throw InvalidInputException if targets is not #a by 3.
MatrixXd handle_basis_masked_targets(const HandleBasis& basis, const MatrixXd& targets);

//! Stores X_0 = `offset` (#V by 3, the method's solve of handle_basis_masked_targets(targets)).
void handle_basis_set_offset(HandleBasis& basis, MatrixXd offset, const MatrixXd& targets);

//! True when the offset was solved for the same targets of the non-moving anchors (the fixed
//! anchors have not moved since), so handle_basis_solve is valid for `targets`.
bool handle_basis_offset_current(const HandleBasis& basis, const MatrixXd& targets);

//! Coefficients (#columns by 3) for a frame: a single handle's row is its target (from
//! `targets`, #a by 3); an affine block's four rows are maps[b]ᵀ (`maps` indexed by block, read
//! for affine blocks only; may be empty if there are none).
//! \throw InvalidInputException for targets of the wrong shape or a missing map.
MatrixXd handle_basis_coefficients(const HandleBasis& basis, const MatrixXd& targets,
                                   const std::vector<Matrix34d>& maps = {});

//! X = X_0 + G · C (#V by 3), C #columns by 3: one dense product, no triangular sweep.
//! \throw InvalidInputException if C has the wrong shape; SolverException without an offset.
MatrixXd handle_basis_solve(const HandleBasis& basis, const MatrixXd& coefficients);

//! The 3×4 map of every affine block that takes its rest positions p_j to its anchors' rows
//! t_j of `targets` (#a by 3), fitted by least squares about the rest centroid (a flat or
//! straight region's map is not unique; the fit takes the smallest, which moves the same).
//! Single-handle blocks get no map (their entry is left zero). Returns false if some block's
//! targets are not an affine image of its rest positions (a misfit above 1e-12 of the
//! coordinates' magnitude): that frame needs the method's solve.
//! \throw InvalidInputException if targets is not #a by 3.
bool handle_basis_fit_maps(const HandleBasis& basis, const MatrixXd& targets,
                           std::vector<Matrix34d>& maps);

//! One drag frame from the targets alone (#a by 3): the maps fitted (handle_basis_fit_maps),
//! X = X_0 + G·C, and the exactly placed anchors (exact_vertices) set to their targets.
//! Returns false, leaving X unchanged, if the offset is not current for `targets`
//! (handle_basis_offset_current) or a block's targets are not affine in its rest positions;
//! the caller then solves by the method.
//! \throw InvalidInputException if targets is not #a by 3.
bool handle_basis_frame(const HandleBasis& basis, const MatrixXd& targets, MatrixXd& X);

//! Bytes of G and the offset.
std::int64_t handle_basis_bytes(const HandleBasis& basis);

}  // namespace lapedit
