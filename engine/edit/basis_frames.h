#pragma once

//! \file Drag frames of a linear method's PreparedSolver by its handle basis
//! (engine/geometry/handle_basis.h): the SolveService's least-squares, hard, bi-Laplacian and
//! ROI solvers keep one BasisFrames next to the method's data and answer each solve with it.

#include <functional>
#include <vector>

#include "engine/geometry/handle_basis.h"

namespace lapedit {

//! One single-handle block per anchor with `moving[i]` (the document's handle anchors); the
//! others (fixed anchors) fold into the offset.
std::vector<BasisBlock> moving_anchor_blocks(const std::vector<bool>& moving);

//! The basis of one prepared structure and how to fall back to the method's own solve.
struct BasisFrames {
    std::function<MatrixXd(const MatrixXd&)> solve;  //!< the method's solve (#a by 3 → #V by 3)
    HandleBasis basis;
    bool have_basis = false;  //!< false: no handle, or over the byte cap; every frame solves

    //! #V by 3 positions for the targets T (#a by 3): X_0 + G·C, no sweep, when the fixed
    //! anchors are where the offset was solved for; else one solve refreshes the offset first
    //! (a moved fixed anchor), so the result is a function of T alone, whatever ran before.
    MatrixXd frame(const MatrixXd& T);

    std::int64_t bytes() const { return handle_basis_bytes(basis); }
};

}  // namespace lapedit
