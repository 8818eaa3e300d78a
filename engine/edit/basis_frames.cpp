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

namespace {

// Incremental previews between two full products: the drift of the additions stays at a few
// ulps of the columns' products.
constexpr int kMaxIncrements = 1024;

}  // namespace

void BasisFrames::keep(const MatrixXd& X, MatrixXd C) {
    last_X_ = X;
    last_C_ = std::move(C);
    have_last_ = true;
}

MatrixXd BasisFrames::frame(const MatrixXd& T) {
    // Bad targets go to the method's solve, which names what is wrong in its own terms.
    have_last_ = false;
    if (!have_basis || T.rows() != basis.num_anchors || T.cols() != 3 || !T.allFinite()) {
        last_path = SolvePath::Sweep;
        return solve(T);
    }
    last_path = SolvePath::Basis;
    if (!handle_basis_offset_current(basis, T)) {
        handle_basis_set_offset(basis, solve(handle_basis_masked_targets(basis, T)), T);
        last_path = SolvePath::OffsetSolve;
    }
    std::vector<Matrix34d> maps;
    if (!handle_basis_fit_maps(basis, T, maps)) {
        last_path = SolvePath::Sweep;
        return solve(T);
    }
    MatrixXd C = handle_basis_coefficients(basis, T, maps);
    MatrixXd X = handle_basis_solve(basis, C);
    for (size_t k = 0; k < basis.exact_vertices.size(); ++k)
        X.row(basis.exact_vertices[k]) = T.row(basis.exact_anchors[k]);
    keep(X, std::move(C));
    increments_ = 0;
    return X;
}

MatrixXd BasisFrames::preview(const MatrixXd& T) {
    if (!have_last_ || !have_basis || increments_ >= kMaxIncrements ||
        T.rows() != basis.num_anchors || T.cols() != 3 || !T.allFinite() ||
        !handle_basis_offset_current(basis, T))
        return frame(T);
    std::vector<Matrix34d> maps;
    if (!handle_basis_fit_maps(basis, T, maps))
        return frame(T);
    MatrixXd C = handle_basis_coefficients(basis, T, maps);
    const MatrixXd dC = C - last_C_;
    // Start from the last frame; each block whose coefficients moved adds its columns' share.
    MatrixXd X = last_X_;
    for (size_t b = 0; b < basis.blocks.size(); ++b) {
        const int c = basis.first_column[b];
        const int k = basis.first_column[b + 1] - c;
        if (dC.middleRows(c, k).isZero(0))
            continue;
        X.noalias() += basis.G.middleCols(c, k) * dC.middleRows(c, k);
    }
    for (size_t k = 0; k < basis.exact_vertices.size(); ++k)
        X.row(basis.exact_vertices[k]) = T.row(basis.exact_anchors[k]);
    keep(X, std::move(C));
    ++increments_;
    last_path = SolvePath::Incremental;
    return X;
}

}  // namespace lapedit
