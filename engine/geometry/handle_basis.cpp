#include "engine/geometry/handle_basis.h"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "engine/geometry/exceptions.h"

namespace lapedit {
namespace {

constexpr const char* kPrecompute = "handle_basis_precompute";

// The layout of the blocks' columns and the anchor weights W (#a by #columns) whose response
// is G: a single handle's column is its unit vector, an affine block's four are [p_j 1] on its
// anchors' rows. Validates the blocks.
struct Layout {
    std::vector<int> first_column;
    std::vector<char> moving;
    MatrixXd W;
};

Layout make_layout(const std::vector<BasisBlock>& blocks, int num_anchors) {
    Layout layout;
    layout.moving.assign(num_anchors, 0);
    layout.first_column.push_back(0);
    for (size_t b = 0; b < blocks.size(); ++b) {
        const BasisBlock& block = blocks[b];
        const std::string name = "block " + std::to_string(b);
        if (!block.affine() && block.anchors.size() != 1) {
            throw InvalidInputException(std::string(kPrecompute) + ": " + name + " is a single " +
                                        "handle but has " + std::to_string(block.anchors.size()) +
                                        " anchors (give rest positions for an affine region)");
        }
        if (block.affine() &&
            (block.rest.rows() != static_cast<Eigen::Index>(block.anchors.size()) ||
             block.rest.cols() != 3)) {
            throw InvalidInputException(
                std::string(kPrecompute) + ": " + name + " has " +
                std::to_string(block.anchors.size()) + " anchors but rest positions " +
                std::to_string(block.rest.rows()) + " by " + std::to_string(block.rest.cols()));
        }
        if (block.affine() && !block.rest.allFinite()) {
            throw InvalidInputException(std::string(kPrecompute) + ": " + name +
                                        " has a rest position that is not finite");
        }
        for (const int a : block.anchors) {
            if (a < 0 || a >= num_anchors) {
                throw InvalidInputException(
                    std::string(kPrecompute) + ": " + name + " names anchor " + std::to_string(a) +
                    ", out of range [0, " + std::to_string(num_anchors) + ")");
            }
            if (layout.moving[a]) {
                throw InvalidInputException(std::string(kPrecompute) + ": anchor " +
                                            std::to_string(a) + " is in two blocks (again in " +
                                            name + ")");
            }
            layout.moving[a] = 1;
        }
        layout.first_column.push_back(layout.first_column.back() + block.columns());
    }
    layout.W = MatrixXd::Zero(num_anchors, layout.first_column.back());
    for (size_t b = 0; b < blocks.size(); ++b) {
        const BasisBlock& block = blocks[b];
        const int c = layout.first_column[b];
        if (!block.affine()) {
            layout.W(block.anchors[0], c) = 1.0;
            continue;
        }
        for (size_t j = 0; j < block.anchors.size(); ++j) {
            layout.W.block(block.anchors[j], c, 1, 3) =
                block.rest.row(static_cast<Eigen::Index>(j));
            layout.W(block.anchors[j], c + 3) = 1.0;
        }
    }
    return layout;
}

bool fits(std::int64_t rows, std::int64_t columns, const HandleBasisOptions& options) {
    return rows * columns * static_cast<std::int64_t>(sizeof(double)) <= options.max_bytes;
}

// `exact_vertex[i]` is the vertex of anchor i if the method places it exactly on its target,
// else -1.
void store(HandleBasis& basis, const std::vector<BasisBlock>& blocks, Layout layout, MatrixXd G,
           const std::vector<int>& exact_vertex) {
    HandleBasis next;
    next.num_anchors = static_cast<int>(layout.moving.size());
    next.blocks = blocks;
    next.first_column = std::move(layout.first_column);
    for (int i = 0; i < next.num_anchors; ++i) {
        if (layout.moving[i] && i < static_cast<int>(exact_vertex.size()) && exact_vertex[i] >= 0) {
            next.exact_vertices.push_back(exact_vertex[i]);
            next.exact_anchors.push_back(i);
        }
    }
    next.moving = std::move(layout.moving);
    next.G = std::move(G);
    basis = std::move(next);
}

void check_targets(const HandleBasis& basis, const MatrixXd& targets, const char* who) {
    if (targets.rows() != basis.num_anchors || targets.cols() != 3) {
        throw InvalidInputException(std::string(who) + ": expected " +
                                    std::to_string(basis.num_anchors) + " by 3 targets, got " +
                                    std::to_string(targets.rows()) + " by " +
                                    std::to_string(targets.cols()));
    }
}

}  // namespace

BasisBlock single_handle_block(int anchor) {
    return BasisBlock{{anchor}, MatrixXd()};
}

BasisBlock affine_region_block(std::vector<int> anchors, MatrixXd rest) {
    return BasisBlock{std::move(anchors), std::move(rest)};
}

bool handle_basis_precompute(const LeastSquaresEditingData& data,
                             const std::vector<BasisBlock>& blocks, HandleBasis& basis,
                             const HandleBasisOptions& options) {
    const int a = static_cast<int>(data.anchors.size());
    Layout layout = make_layout(blocks, a);
    const int n = static_cast<int>(data.rest.rows());
    const int c = static_cast<int>(layout.W.cols());
    if (!fits(n, c, options))
        return false;
    // B = w² Sᵀ W: the anchor terms of the right-hand side; Lᵀδ and the isolated pins are the
    // offset's. Restored anchors take their targets exactly, so their rows of G are W's.
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    MatrixXd B = MatrixXd::Zero(n, c);
    for (int i = 0; i < a; ++i)
        B.row(data.anchors[i]) += w2 * layout.W.row(i);
    MatrixXd G = c > 0 ? least_squares_editing_system_solve(data, B) : MatrixXd::Zero(n, 0);
    if (data.options.restore_anchors) {
        for (int i = 0; i < a; ++i)
            G.row(data.anchors[i]) = layout.W.row(i);
    }
    store(basis, blocks, std::move(layout), std::move(G),
          data.options.restore_anchors ? data.anchors : std::vector<int>());
    return true;
}

bool handle_basis_precompute(const HardEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    const int a = static_cast<int>(data.anchors.size());
    Layout layout = make_layout(blocks, a);
    const int n = static_cast<int>(data.rest.rows());
    const int c = static_cast<int>(layout.W.cols());
    if (!fits(n, c, options))
        return false;
    // Known rows: the anchors (in order), then the isolated vertices (not moved by any target).
    MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(data.system.known.size()), c);
    Y.topRows(a) = layout.W;
    MatrixXd G = min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
    store(basis, blocks, std::move(layout), std::move(G), data.anchors);
    return true;
}

bool handle_basis_precompute(const BilaplacianData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    const int h = static_cast<int>(data.handles.size());
    Layout layout = make_layout(blocks, h);
    const int n = static_cast<int>(data.rest.rows());
    const int c = static_cast<int>(layout.W.cols());
    if (!fits(n, c, options))
        return false;
    // The displacement d = t − v_rest is linear in t with the same response; X = rest + d on
    // the free vertices and t on the handles (the offset carries rest and −v_rest).
    MatrixXd G = MatrixXd::Zero(n, c);
    if (!data.system.unknown.empty() && c > 0) {
        MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(data.system.known.size()), c);
        Y.topRows(h) = layout.W;
        const MatrixXd D = min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
        for (const int k : data.system.unknown)
            G.row(data.patch.vertices[k]) = D.row(k);
    }
    for (int i = 0; i < h; ++i)
        G.row(data.handles[i]) = layout.W.row(i);
    store(basis, blocks, std::move(layout), std::move(G), data.handles);
    return true;
}

bool handle_basis_precompute(const RoiEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    const int h = static_cast<int>(data.handles.size());
    Layout layout = make_layout(blocks, h);
    const int n = static_cast<int>(data.rest.rows());
    const int c = static_cast<int>(layout.W.cols());
    if (!fits(n, c, options))
        return false;
    MatrixXd G = MatrixXd::Zero(n, c);
    if (data.num_solved > 0 && c > 0) {
        // As roi_editing_solve with the handles' shifts replaced by W's rows.
        const int num_local = static_cast<int>(data.local_to_global.size());
        MatrixXd B;
        if (!data.soft_rows.empty()) {
            const double w2 = data.options.handle_weight * data.options.handle_weight;
            B = MatrixXd::Zero(num_local, c);
            for (const RoiHandleRow& r : data.soft_rows)
                B.row(r.row) = w2 * layout.W.row(r.handle);
        }
        MatrixXd Y = MatrixXd::Zero(num_local - data.num_solved, c);
        for (const RoiHandleRow& r : data.held_rows)
            Y.row(r.row) = layout.W.row(r.handle);
        const MatrixXd D = min_quad_with_fixed_solve(data.system, B, Y);
        for (int i = 0; i < data.num_solved; ++i)
            G.row(data.local_to_global[i]) = D.row(i);
    }
    std::vector<int> exact(h, -1);
    for (const int k : data.hard_handles) {
        G.row(data.handles[k]) = layout.W.row(k);
        exact[k] = data.handles[k];
    }
    store(basis, blocks, std::move(layout), std::move(G), exact);
    return true;
}

MatrixXd handle_basis_masked_targets(const HandleBasis& basis, const MatrixXd& targets) {
    if (targets.rows() != basis.num_anchors || targets.cols() != 3) {
        throw InvalidInputException("handle_basis_masked_targets: expected " +
                                    std::to_string(basis.num_anchors) + " by 3 targets, got " +
                                    std::to_string(targets.rows()) + " by " +
                                    std::to_string(targets.cols()));
    }
    MatrixXd masked = targets;
    for (int a = 0; a < basis.num_anchors; ++a) {
        if (basis.moving[a])
            masked.row(a).setZero();
    }
    return masked;
}

void handle_basis_set_offset(HandleBasis& basis, MatrixXd offset, const MatrixXd& targets) {
    if (offset.rows() != basis.G.rows() || offset.cols() != 3) {
        throw InvalidInputException("handle_basis_set_offset: expected a " +
                                    std::to_string(basis.G.rows()) + " by 3 offset, got " +
                                    std::to_string(offset.rows()) + " by " +
                                    std::to_string(offset.cols()));
    }
    basis.offset_targets = handle_basis_masked_targets(basis, targets);
    basis.offset = std::move(offset);
}

bool handle_basis_offset_current(const HandleBasis& basis, const MatrixXd& targets) {
    if (basis.offset.rows() == 0 || targets.rows() != basis.num_anchors || targets.cols() != 3)
        return false;
    for (int a = 0; a < basis.num_anchors; ++a) {
        if (!basis.moving[a] && targets.row(a) != basis.offset_targets.row(a))
            return false;
    }
    return true;
}

MatrixXd handle_basis_coefficients(const HandleBasis& basis, const MatrixXd& targets,
                                   const std::vector<Matrix34d>& maps) {
    const std::string who = "handle_basis_coefficients";
    if (targets.rows() != basis.num_anchors || targets.cols() != 3) {
        throw InvalidInputException(who + ": expected " + std::to_string(basis.num_anchors) +
                                    " by 3 targets, got " + std::to_string(targets.rows()) +
                                    " by " + std::to_string(targets.cols()));
    }
    MatrixXd C(basis.columns(), 3);
    for (size_t b = 0; b < basis.blocks.size(); ++b) {
        const BasisBlock& block = basis.blocks[b];
        const int c = basis.first_column[b];
        if (!block.affine()) {
            C.row(c) = targets.row(block.anchors[0]);
            continue;
        }
        if (b >= maps.size()) {
            throw InvalidInputException(who + ": block " + std::to_string(b) +
                                        " is an affine region but no map was given for it");
        }
        C.middleRows(c, 4) = maps[b].transpose();
    }
    return C;
}

MatrixXd handle_basis_solve(const HandleBasis& basis, const MatrixXd& coefficients) {
    const std::string who = "handle_basis_solve";
    if (coefficients.rows() != basis.columns() || coefficients.cols() != 3) {
        throw InvalidInputException(
            who + ": expected " + std::to_string(basis.columns()) + " by 3 coefficients, got " +
            std::to_string(coefficients.rows()) + " by " + std::to_string(coefficients.cols()));
    }
    if (basis.offset.rows() != basis.G.rows()) {
        throw SolverException(who + ": no offset (call handle_basis_set_offset)");
    }
    MatrixXd X = basis.offset;
    if (basis.columns() > 0)
        X.noalias() += basis.G * coefficients;
    return X;
}

bool handle_basis_fit_maps(const HandleBasis& basis, const MatrixXd& targets,
                           std::vector<Matrix34d>& maps) {
    check_targets(basis, targets, "handle_basis_fit_maps");
    maps.assign(basis.blocks.size(), Matrix34d::Zero());
    for (size_t b = 0; b < basis.blocks.size(); ++b) {
        const BasisBlock& block = basis.blocks[b];
        if (!block.affine())
            continue;
        const Eigen::Index g = block.rest.rows();
        MatrixXd T(g, 3);
        for (Eigen::Index j = 0; j < g; ++j)
            T.row(j) = targets.row(block.anchors[j]);
        // About the centroids the fit is t_j - t̄ = A (p_j - p̄): A = Tcᵀ Q (QᵀQ)⁺, the
        // pseudo-inverse dropping directions the region does not span.
        const Eigen::RowVector3d p_mean = block.rest.colwise().mean();
        const Eigen::RowVector3d t_mean = T.colwise().mean();
        const MatrixXd Q = block.rest.rowwise() - p_mean;
        const MatrixXd Tc = T.rowwise() - t_mean;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Q.transpose() * Q);
        const Eigen::Vector3d lambda = eig.eigenvalues();
        const double cutoff = 1e-20 * std::max(lambda.maxCoeff(), 0.0);
        Eigen::Vector3d inverse = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) {
            if (lambda[k] > cutoff && lambda[k] > 0)
                inverse[k] = 1.0 / lambda[k];
        }
        const Eigen::Matrix3d pinv =
            eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
        const Eigen::Matrix3d A = Tc.transpose() * Q * pinv;
        // The misfit of the fitted map, against the coordinates' magnitude.
        const double misfit = (Q * A.transpose() - Tc).cwiseAbs().maxCoeff();
        const double scale = std::max({T.cwiseAbs().maxCoeff(), block.rest.cwiseAbs().maxCoeff(),
                                       std::numeric_limits<double>::min()});
        if (!(misfit <= 1e-12 * scale))
            return false;
        maps[b].leftCols<3>() = A;
        maps[b].col(3) = (t_mean - p_mean * A.transpose()).transpose();
    }
    return true;
}

bool handle_basis_frame(const HandleBasis& basis, const MatrixXd& targets, MatrixXd& X) {
    check_targets(basis, targets, "handle_basis_frame");
    if (!handle_basis_offset_current(basis, targets))
        return false;
    std::vector<Matrix34d> maps;
    if (!handle_basis_fit_maps(basis, targets, maps))
        return false;
    X = handle_basis_solve(basis, handle_basis_coefficients(basis, targets, maps));
    for (size_t k = 0; k < basis.exact_vertices.size(); ++k)
        X.row(basis.exact_vertices[k]) = targets.row(basis.exact_anchors[k]);
    return true;
}

std::int64_t handle_basis_bytes(const HandleBasis& basis) {
    return static_cast<std::int64_t>(basis.G.size() + basis.offset.size() +
                                     basis.offset_targets.size()) *
           static_cast<std::int64_t>(sizeof(double));
}

}  // namespace lapedit
