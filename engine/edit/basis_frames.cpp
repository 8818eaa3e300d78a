#include "engine/edit/basis_frames.h"

namespace lapedit {

std::vector<BasisBlock> moving_anchor_blocks(const std::vector<bool>& moving) {
    std::vector<BasisBlock> blocks;
    for (size_t i = 0; i < moving.size(); ++i) {
        if (moving[i])
            blocks.push_back(single_handle_block(static_cast<int>(i)));
    }
    return blocks;
}

MatrixXd BasisFrames::frame(const MatrixXd& T) {
    // Bad targets go to the method's solve, which names what is wrong in its own terms.
    if (!have_basis || T.rows() != basis.num_anchors || T.cols() != 3 || !T.allFinite())
        return solve(T);
    if (!handle_basis_offset_current(basis, T))
        handle_basis_set_offset(basis, solve(handle_basis_masked_targets(basis, T)), T);
    return handle_basis_solve(basis, handle_basis_coefficients(basis, T));
}

}  // namespace lapedit
