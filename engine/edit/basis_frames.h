#pragma once

//! \file Drag frames of a linear method's PreparedSolver by its handle basis
//! (engine/geometry/deform/handle_basis.h): the SolveService's least-squares, hard, bi-Laplacian
//! and ROI solvers keep one BasisFrames next to the method's data and answer each solve with it.

#include <functional>
#include <vector>

#include "engine/edit/solve_path.h"
#include "engine/geometry/deform/handle_basis.h"

namespace lapedit {

//! The basis blocks of a structure key's `anchor_blocks` (StructureKey, editing_methods.h):
//! one entry per anchor, -1 fixed (no block: it folds into the offset), an id used by one
//! anchor a single handle (1 column), an id shared by several anchors an affine region (4
//! columns) over their rest positions (rows of `anchor_rest`, #a by 3, taken about the region's
//! centroid so the columns stay well conditioned). Empty `anchor_blocks`: every anchor a single
//! handle (`lap`, which has no kinds).
//! \throw InvalidInputException if anchor_blocks is neither empty nor #a long, or anchor_rest
//! is not #a by 3.
std::vector<BasisBlock> basis_blocks(const std::vector<int>& anchor_blocks,
                                     const MatrixXd& anchor_rest);

//! The basis of one prepared structure and how to fall back to the method's own solve.
struct BasisFrames {
    std::function<MatrixXd(const MatrixXd&)> solve;  //!< the method's solve (#a by 3 → #V by 3)
    HandleBasis basis;
    bool have_basis = false;  //!< false: no handle, or over the byte cap; every frame solves
    SolvePath last_path = SolvePath::None;  //!< what answered the last frame or preview

    //! #V by 3 positions for the targets T (#a by 3): X_0 + G·C, no sweep, when the fixed
    //! anchors are where the offset was solved for; else one solve refreshes the offset first
    //! (a moved fixed anchor), so the result is a function of T alone, whatever ran before.
    //! A region whose targets are not an affine image of its rest positions (not a group's
    //! map) is solved by the method.
    MatrixXd frame(const MatrixXd& T);

    //! A drag preview for T: the last frame plus G's columns of the blocks whose coefficients
    //! changed since, times the change (X + Σ_moved g_j Δc_jᵀ), O(#V) per moved block whatever
    //! the number of anchors. Equal to frame(T) up to rounding; frame(T) when there is no last
    //! frame of this basis or the offset is not current.
    MatrixXd preview(const MatrixXd& T);

    //! Forgets the last frame (the basis or its offset changed outside frame()).
    void forget() { have_last_ = false; }

    std::int64_t bytes() const {
        return handle_basis_bytes(basis) +
               static_cast<std::int64_t>(last_X_.size() + last_C_.size()) * 8;
    }

private:
    //! Keeps X (a frame of coefficients C) as the base of the next preview.
    void keep(const MatrixXd& X, MatrixXd C);

    MatrixXd last_X_, last_C_;  //!< the last frame and its coefficients
    bool have_last_ = false;
    int increments_ = 0;  //!< previews since the last full product (bounds the rounding drift)
};

}  // namespace lapedit
