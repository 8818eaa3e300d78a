#include "engine/edit/basis_frames.h"

#include <map>
#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

std::vector<BasisBlock> basis_blocks(const std::vector<int>& anchor_blocks,
                                     const MatrixXd& anchor_rest) {
    const int a = static_cast<int>(anchor_rest.rows());
    if (anchor_rest.cols() != 3) {
        throw InvalidInputException("basis_blocks: anchor rest positions are " +
                                    std::to_string(anchor_rest.rows()) + " by " +
                                    std::to_string(anchor_rest.cols()) + ", not #a by 3");
    }
    std::vector<BasisBlock> blocks;
    if (anchor_blocks.empty()) {
        for (int i = 0; i < a; ++i)
            blocks.push_back(single_handle_block(i));
        return blocks;
    }
    if (static_cast<int>(anchor_blocks.size()) != a) {
        throw InvalidInputException("basis_blocks: " + std::to_string(anchor_blocks.size()) +
                                    " block ids for " + std::to_string(a) + " anchors");
    }
    // The anchors of each id, in the order the ids first appear.
    std::map<int, size_t> index;
    std::vector<std::vector<int>> members;
    for (int i = 0; i < a; ++i) {
        if (anchor_blocks[i] < 0)
            continue;
        const auto [it, added] = index.emplace(anchor_blocks[i], members.size());
        if (added)
            members.emplace_back();
        members[it->second].push_back(i);
    }
    for (std::vector<int>& ids : members) {
        if (ids.size() == 1) {
            blocks.push_back(single_handle_block(ids[0]));
            continue;
        }
        MatrixXd rest(ids.size(), 3);
        for (size_t j = 0; j < ids.size(); ++j)
            rest.row(j) = anchor_rest.row(ids[j]);
        rest.rowwise() -= rest.colwise().mean().eval();
        blocks.push_back(affine_region_block(std::move(ids), std::move(rest)));
    }
    return blocks;
}

MatrixXd BasisFrames::frame(const MatrixXd& T) {
    // Bad targets go to the method's solve, which names what is wrong in its own terms.
    if (!have_basis || T.rows() != basis.num_anchors || T.cols() != 3 || !T.allFinite())
        return solve(T);
    if (!handle_basis_offset_current(basis, T))
        handle_basis_set_offset(basis, solve(handle_basis_masked_targets(basis, T)), T);
    MatrixXd X;
    if (handle_basis_frame(basis, T, X))
        return X;
    return solve(T);
}

}  // namespace lapedit
