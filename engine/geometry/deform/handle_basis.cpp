#include "engine/geometry/deform/handle_basis.h"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "engine/geometry/core/exceptions.h"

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

void check_basis_targets(const HandleBasis& basis, const MatrixXd& targets, const char* who) {
    if (targets.rows() != basis.num_anchors || targets.cols() != 3) {
        throw InvalidInputException(std::string(who) + ": expected " +
                                    std::to_string(basis.num_anchors) + " by 3 targets, got " +
                                    std::to_string(targets.rows()) + " by " +
                                    std::to_string(targets.cols()));
    }
}

// ---- updates after a change of the anchors (handle_basis_update) ----------------------------

// The index of each vertex in `anchors`, -1 elsewhere.
std::vector<int> anchor_index(int n, const std::vector<int>& anchors) {
    std::vector<int> index(n, -1);
    for (size_t i = 0; i < anchors.size(); ++i)
        index[anchors[i]] = static_cast<int>(i);
    return index;
}

// `blocks` plus a single-handle block for every anchor on a touched vertex that no block moves:
// the offset then does not depend on the targets of the changed anchors.
std::vector<BasisBlock> with_touched_singles(std::vector<BasisBlock> blocks,
                                             const std::vector<int>& anchors,
                                             const std::vector<char>& touched_vertex) {
    std::vector<char> in_block(anchors.size(), 0);
    for (const BasisBlock& b : blocks) {
        for (const int a : b.anchors) {
            if (a >= 0 && a < static_cast<int>(anchors.size()))
                in_block[a] = 1;
        }
    }
    for (size_t i = 0; i < anchors.size(); ++i) {
        if (!in_block[i] && touched_vertex[anchors[i]])
            blocks.push_back(single_handle_block(static_cast<int>(i)));
    }
    return blocks;
}

// The columns the new blocks start from (#V by #columns), taken from `old_G` (the columns of
// `old`, built for `old_anchors`): an old block's with the same vertices in order and the same
// rest rows, or 0 for a single handle on a touched vertex (the correction makes its column;
// `fresh` marks those columns). When the old blocks come first, in order, the old matrix grows
// in place. False if a block is neither.
bool carried_columns(const HandleBasis& old, MatrixXd&& old_G, const std::vector<int>& old_anchors,
                     const std::vector<int>& anchors, const std::vector<BasisBlock>& blocks,
                     const Layout& layout, const std::vector<char>& touched_vertex, MatrixXd& G,
                     std::vector<char>& fresh) {
    const Eigen::Index n = old_G.rows();
    const int columns = static_cast<int>(layout.W.cols());
    std::vector<int> source(blocks.size(), -1);  // the old block of each new one, -1 fresh
    fresh.assign(columns, 0);
    for (size_t b = 0; b < blocks.size(); ++b) {
        const BasisBlock& block = blocks[b];
        for (size_t o = 0; o < old.blocks.size() && source[b] < 0; ++o) {
            const BasisBlock& ob = old.blocks[o];
            if (ob.anchors.size() != block.anchors.size() || ob.affine() != block.affine())
                continue;
            bool same = true;
            for (size_t j = 0; j < block.anchors.size() && same; ++j)
                same = old_anchors[ob.anchors[j]] == anchors[block.anchors[j]];
            if (same && (!block.affine() || ob.rest == block.rest))
                source[b] = static_cast<int>(o);
        }
        if (source[b] < 0) {
            if (block.affine() || !touched_vertex[anchors[block.anchors[0]]])
                return false;
            fresh[layout.first_column[b]] = 1;
        }
    }
    bool in_place = old.blocks.size() <= blocks.size() && old_G.cols() <= columns;
    for (size_t b = 0; b < blocks.size() && in_place; ++b)
        in_place = b < old.blocks.size() ? source[b] == static_cast<int>(b) : source[b] < 0;
    if (in_place) {
        const Eigen::Index kept = old_G.cols();
        G = std::move(old_G);
        G.conservativeResize(n, columns);  // column-major: the kept columns stay where they are
        G.rightCols(columns - kept).setZero();
        return true;
    }
    G.resize(n, columns);
    for (size_t b = 0; b < blocks.size(); ++b) {
        const int c = layout.first_column[b];
        if (source[b] < 0)
            G.col(c).setZero();
        else
            G.middleCols(c, blocks[b].columns()) =
                old_G.middleCols(old.first_column[source[b]], blocks[b].columns());
    }
    return true;
}

// The offset's masked targets for the new anchors (#a by 3, 0 on the moving ones): every
// anchor no block moves must have been a fixed anchor of the old offset (the caller checks
// that there was one), whose target it keeps. False if not: the next frame solves the offset.
bool carried_offset_targets(const HandleBasis& old, const std::vector<int>& old_anchors,
                            const std::vector<int>& anchors, const std::vector<char>& moving, int n,
                            MatrixXd& targets) {
    if (old.offset_targets.rows() != old.num_anchors)
        return false;
    const std::vector<int> old_index = anchor_index(n, old_anchors);
    targets = MatrixXd::Zero(static_cast<Eigen::Index>(anchors.size()), 3);
    for (size_t i = 0; i < anchors.size(); ++i) {
        if (moving[i])
            continue;
        const int o = old_index[anchors[i]];
        if (o < 0 || old.moving[o])
            return false;
        targets.row(i) = old.offset_targets.row(o);
    }
    return true;
}

// X (#V by d) solved for the soft anchors `anchors` with their rows then replaced by targets
// (restore_anchors): puts the solve's own rows there again, from the anchors' equations
// A_SS x_S = B_S − A_SN x_N (A with those anchors' w², B_S their right-hand side rows).
void unrestore(const LeastSquaresEditingData& data, const std::vector<int>& anchors, MatrixXd& X,
               MatrixXd B_S) {
    const int n = static_cast<int>(data.rest.rows());
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    const std::vector<int> index = anchor_index(n, anchors);
    std::vector<Triplet> entries;
    for (size_t i = 0; i < anchors.size(); ++i) {
        const int v = anchors[i];
        for (SparseMatrix::InnerIterator it(data.A, v); it; ++it) {
            const int k = static_cast<int>(it.row());
            if (k == v)
                entries.emplace_back(i, i, it.value() + w2 * (1.0 - data.factored_anchor[v]));
            else if (index[k] >= 0)
                entries.emplace_back(index[k], i, it.value());
            else
                B_S.row(i) -= it.value() * X.row(k);
        }
    }
    const int a = static_cast<int>(anchors.size());
    SparseMatrix M(a, a);
    M.setFromTriplets(entries.begin(), entries.end());
    const Eigen::SimplicialLDLT<SparseMatrix> ldlt(M);
    const MatrixXd x_S = ldlt.solve(B_S);
    for (int i = 0; i < a; ++i)
        X.row(anchors[i]) = x_S.row(i);
}

// ---- the skeletons every method's overload fills in -----------------------------------------

// The precompute of `blocks` for a method with `num_anchors` anchors on `n` vertices:
// `response(W, exact)` returns G (#V by #columns), the method's response to the anchor weights
// W, and sets `exact` (as store() takes it).
template <class Response>
bool precompute_basis(const std::vector<BasisBlock>& blocks, int num_anchors, int n,
                      HandleBasis& basis, const HandleBasisOptions& options, Response response) {
    Layout layout = make_layout(blocks, num_anchors);
    if (!fits(n, layout.W.cols(), options))
        return false;
    std::vector<int> exact;
    MatrixXd G = response(layout.W, exact);
    store(basis, blocks, std::move(layout), std::move(G), exact);
    return true;
}

// The vertices a correction touches: `rows` are vertices, or through `to_vertex` (a patch's
// vertices) patch rows.
std::vector<char> touched_vertices(int n, const std::vector<int>& rows,
                                   const std::vector<int>* to_vertex = nullptr) {
    std::vector<char> touched(n, 0);
    for (const int r : rows)
        touched[to_vertex ? (*to_vertex)[r] : r] = 1;
    return touched;
}

// The update of `basis` (built for `old_anchors`, its columns moved out as `old_G`, its
// offset as `old_offset`) to `blocks_in` of the new `anchors`: the blocks carried over
// (with_touched_singles, carried_columns), then the method's corrections. `columns(W, index,
// fresh, G)` corrects the carried columns G in place (`fresh` as carried_columns gives it),
// `offset(index, T0, X0)` the offset X0 in place for the carried masked targets T0 (`index`:
// anchor_index of the new anchors); `exact` as store() takes it.
template <class Columns, class Offset>
bool update_basis(const std::vector<int>& old_anchors, const std::vector<int>& anchors,
                  const std::vector<BasisBlock>& blocks_in, const std::vector<char>& touched,
                  MatrixXd old_G, MatrixXd old_offset, const std::vector<int>& exact,
                  HandleBasis& basis, Columns columns, Offset offset) {
    const int n = static_cast<int>(touched.size());
    const std::vector<BasisBlock> blocks = with_touched_singles(blocks_in, anchors, touched);
    Layout layout = make_layout(blocks, static_cast<int>(anchors.size()));
    MatrixXd G;
    std::vector<char> fresh;
    if (!carried_columns(basis, std::move(old_G), old_anchors, anchors, blocks, layout, touched, G,
                         fresh))
        return false;
    const std::vector<int> index = anchor_index(n, anchors);
    columns(layout.W, index, fresh, G);
    MatrixXd T0;
    const bool carried = old_offset.rows() == n &&
                         carried_offset_targets(basis, old_anchors, anchors, layout.moving, n, T0);
    if (carried)
        offset(index, T0, old_offset);
    store(basis, blocks, std::move(layout), std::move(G), exact);
    if (carried) {
        basis.offset = std::move(old_offset);
        basis.offset_targets = std::move(T0);
    }
    return true;
}

// The correction of basis columns G (#V by #columns, or a patch's rows by #columns) after a
// change of the anchors: the carried columns solve the previous changed system, so only the
// changed rows' conditions move them (system_correction_apply_changed, O(#V) per column); the
// fresh ones (0) get the whole correction. `values` (#t by #columns) the touched rows' values.
void correct_columns(const CorrectionBase& base, const SystemCorrection& c,
                     const std::vector<char>& fresh, const MatrixXd& values, MatrixXd& G) {
    MatrixXd changed_values(c.changed.size(), values.cols());
    for (size_t j = 0; j < c.changed.size(); ++j)
        changed_values.row(j) = values.row(c.changed[j]);
    system_correction_apply_changed(base, c, system_correction_changed_response(c), changed_values,
                                    G);
    std::vector<int> ids;
    for (int j = 0; j < static_cast<int>(fresh.size()); ++j) {
        if (fresh[j])
            ids.push_back(j);
    }
    if (ids.empty())
        return;
    MatrixXd X(G.rows(), static_cast<Eigen::Index>(ids.size()));
    MatrixXd v(values.rows(), static_cast<Eigen::Index>(ids.size()));
    for (size_t k = 0; k < ids.size(); ++k) {
        X.col(k) = G.col(ids[k]);
        v.col(k) = values.col(ids[k]);
    }
    system_correction_apply(base, c, v, X);
    for (size_t k = 0; k < ids.size(); ++k)
        G.col(ids[k]) = X.col(k);
}

// The values a correction gives its touched rows (#t by W's columns): on a known row
// (`known_only`) or any row that is an anchor, `scale` times that anchor's row of W, else 0.
// `to_vertex` as for touched_vertices.
MatrixXd touched_values(const SystemCorrection& c, const std::vector<int>& index, const MatrixXd& W,
                        double scale, bool known_only,
                        const std::vector<int>* to_vertex = nullptr) {
    MatrixXd values = MatrixXd::Zero(c.size(), W.cols());
    for (int i = 0; i < c.size(); ++i) {
        const int v = to_vertex ? (*to_vertex)[c.rows[i]] : c.rows[i];
        if ((c.known[i] || !known_only) && index[v] >= 0)
            values.row(i) = scale * W.row(index[v]);
    }
    return values;
}

// ---- each method's response to the anchor weights W (#anchors by #columns) -----------------
// G (#V by #columns) and `exact`, the rows that take W's targets exactly (as store() takes it).

// Whether a basis over `n` vertices made with `old_anchors` can be corrected through `sys`
// (a system of `system_size` unknowns with the slots of a correction).
bool correctable(const MinQuadWithFixedData& sys, int system_size, int n, const HandleBasis& basis,
                 const std::vector<int>& old_anchors) {
    return !sys.slot.empty() && sys.n == system_size && basis.G.rows() == n &&
           basis.num_anchors == static_cast<int>(old_anchors.size());
}

// The rows of G at `anchors` take their targets (W's rows, in order) exactly.
void take_targets_exactly(const std::vector<int>& anchors, const MatrixXd& W, MatrixXd& G,
                          std::vector<int>& exact) {
    for (size_t i = 0; i < anchors.size(); ++i)
        G.row(anchors[i]) = W.row(static_cast<Eigen::Index>(i));
    exact = anchors;
}

MatrixXd basis_response(const LeastSquaresEditingData& data, const MatrixXd& W,
                        std::vector<int>& exact) {
    const int a = static_cast<int>(data.anchors.size());
    const int n = static_cast<int>(data.rest.rows());
    const int c = static_cast<int>(W.cols());
    // B = w² Sᵀ W: the anchor terms of the right-hand side; Lᵀδ and the isolated pins are the
    // offset's. Restored anchors take their targets exactly, so their rows of G are W's.
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    MatrixXd B = MatrixXd::Zero(n, c);
    for (int i = 0; i < a; ++i)
        B.row(data.anchors[i]) += w2 * W.row(i);
    MatrixXd G = c > 0 ? least_squares_editing_system_solve(data, B) : MatrixXd::Zero(n, 0);
    if (data.options.restore_anchors)
        take_targets_exactly(data.anchors, W, G, exact);
    return G;
}

MatrixXd basis_response(const HardEditingData& data, const MatrixXd& W, std::vector<int>& exact) {
    const int a = static_cast<int>(data.anchors.size());
    // Known rows: the anchors (in order), then the isolated vertices (not moved by any target).
    MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(data.system.known.size()), W.cols());
    Y.topRows(a) = W;
    exact = data.anchors;
    return min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
}

MatrixXd basis_response(const BilaplacianData& data, const MatrixXd& W, std::vector<int>& exact) {
    const int h = static_cast<int>(data.handles.size());
    const int n = static_cast<int>(data.rest.rows());
    // The displacement d = t − v_rest is linear in t with the same response; X = rest + d on
    // the free vertices and t on the handles (the offset carries rest and −v_rest).
    MatrixXd G = MatrixXd::Zero(n, W.cols());
    if (!data.system.unknown.empty() && W.cols() > 0) {
        MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(data.system.known.size()), W.cols());
        Y.topRows(h) = W;
        const MatrixXd D = min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
        for (const int k : data.system.unknown)
            G.row(data.patch.vertices[k]) = D.row(k);
    }
    take_targets_exactly(data.handles, W, G, exact);
    return G;
}

MatrixXd basis_response(const RoiEditingData& data, const MatrixXd& W, std::vector<int>& exact) {
    const int h = static_cast<int>(data.handles.size());
    const int n = static_cast<int>(data.rest.rows());
    const Eigen::Index c = W.cols();
    MatrixXd G = MatrixXd::Zero(n, c);
    if (data.num_solved > 0 && c > 0) {
        // As roi_editing_solve with the handles' shifts replaced by W's rows.
        const int num_local = static_cast<int>(data.local_to_global.size());
        MatrixXd B;
        if (!data.soft_rows.empty()) {
            const double w2 = data.options.handle_weight * data.options.handle_weight;
            B = MatrixXd::Zero(num_local, c);
            for (const RoiHandleRow& r : data.soft_rows)
                B.row(r.row) = w2 * W.row(r.handle);
        }
        MatrixXd Y = MatrixXd::Zero(num_local - data.num_solved, c);
        for (const RoiHandleRow& r : data.held_rows)
            Y.row(r.row) = W.row(r.handle);
        const MatrixXd D = min_quad_with_fixed_solve(data.system, B, Y);
        for (int i = 0; i < data.num_solved; ++i)
            G.row(data.local_to_global[i]) = D.row(i);
    }
    exact.assign(h, -1);
    for (const int k : data.hard_handles) {
        G.row(data.handles[k]) = W.row(k);
        exact[k] = data.handles[k];
    }
    return G;
}

// The precompute of `blocks` for a method whose anchors (or handles) are `anchors`.
template <class Data>
bool precompute_method_basis(const Data& data, const std::vector<int>& anchors,
                             const std::vector<BasisBlock>& blocks, HandleBasis& basis,
                             const HandleBasisOptions& options) {
    return precompute_basis(
        blocks, static_cast<int>(anchors.size()), static_cast<int>(data.rest.rows()), basis,
        options,
        [&](const MatrixXd& W, std::vector<int>& exact) { return basis_response(data, W, exact); });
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
    return precompute_method_basis(data, data.anchors, blocks, basis, options);
}

bool handle_basis_precompute(const HardEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    return precompute_method_basis(data, data.anchors, blocks, basis, options);
}

bool handle_basis_precompute(const BilaplacianData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    return precompute_method_basis(data, data.handles, blocks, basis, options);
}

bool handle_basis_precompute(const RoiEditingData& data, const std::vector<BasisBlock>& blocks,
                             HandleBasis& basis, const HandleBasisOptions& options) {
    return precompute_method_basis(data, data.handles, blocks, basis, options);
}

bool handle_basis_update(const LeastSquaresEditingData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis) {
    const int n = static_cast<int>(data.rest.rows());
    const int a = static_cast<int>(data.anchors.size());
    if (static_cast<int>(data.factored_anchor.size()) != n || basis.G.rows() != n ||
        basis.num_anchors != static_cast<int>(old_anchors.size()))
        return false;
    const SystemCorrection& c = data.correction;
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    const bool restore = data.options.restore_anchors;
    MatrixXd old_G = std::move(basis.G), old_offset = std::move(basis.offset);
    // The correction reads the solve's rows at the old anchors, which restore replaced.
    if (restore) {
        unrestore(data, old_anchors, old_G, w2 * make_layout(basis.blocks, basis.num_anchors).W);
        if (old_offset.rows() == n && basis.offset_targets.rows() == basis.num_anchors) {
            MatrixXd B_S(old_anchors.size(), 3);
            for (size_t i = 0; i < old_anchors.size(); ++i)
                B_S.row(i) = data.Lt_delta.row(old_anchors[i]) + w2 * basis.offset_targets.row(i);
            unrestore(data, old_anchors, old_offset, B_S);
        }
    }
    const CorrectionBase base{data.A, nullptr, data.solver};
    const auto columns = [&](const MatrixXd& W, const std::vector<int>& index,
                             const std::vector<char>& fresh, MatrixXd& G) {
        // Every touched row is free: its value is the right-hand side, w² W on the anchors.
        correct_columns(base, c, fresh, touched_values(c, index, W, w2, false), G);
        if (restore) {
            for (int i = 0; i < a; ++i)
                G.row(data.anchors[i]) = W.row(i);
        }
    };
    const auto offset = [&](const std::vector<int>&, const MatrixXd& T0, MatrixXd& X0) {
        // The touched anchors all move (with_touched_singles): their masked targets are 0.
        MatrixXd v0(c.size(), 3);
        for (int i = 0; i < c.size(); ++i)
            v0.row(i) = data.Lt_delta.row(c.rows[i]);
        system_correction_apply(base, c, v0, X0);
        if (restore) {
            for (int i = 0; i < a; ++i)
                X0.row(data.anchors[i]) = T0.row(i);
        }
    };
    return update_basis(old_anchors, data.anchors, blocks, touched_vertices(n, c.rows),
                        std::move(old_G), std::move(old_offset),
                        restore ? data.anchors : std::vector<int>(), basis, columns, offset);
}

bool handle_basis_update(const HardEditingData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis) {
    const MinQuadWithFixedData& sys = data.system;
    const int n = static_cast<int>(data.rest.rows());
    const int a = static_cast<int>(data.anchors.size());
    if (!correctable(sys, n, n, basis, old_anchors))
        return false;
    const SystemCorrection& c = sys.correction;
    const CorrectionBase base{sys.Q, &sys.slot, sys.solver};
    const auto columns = [&](const MatrixXd& W, const std::vector<int>& index,
                             const std::vector<char>& fresh, MatrixXd& G) {
        // Known touched rows (anchors) take W's rows; free ones (released anchors) B = 0.
        correct_columns(base, c, fresh, touched_values(c, index, W, 1.0, true), G);
        for (int i = 0; i < a; ++i)
            G.row(data.anchors[i]) = W.row(i);
        for (const int v : data.isolated)
            G.row(v).setZero();
    };
    const auto offset = [&](const std::vector<int>&, const MatrixXd& T0, MatrixXd& X0) {
        // Touched anchors move (masked 0); released ones are free with B = Lᵀδ.
        MatrixXd v0 = MatrixXd::Zero(c.size(), 3);
        for (int i = 0; i < c.size(); ++i) {
            if (!c.known[i])
                v0.row(i) = data.Lt_delta.row(c.rows[i]);
        }
        system_correction_apply(base, c, v0, X0);
        for (int i = 0; i < a; ++i)
            X0.row(data.anchors[i]) = T0.row(i);
        for (const int v : data.isolated)
            X0.row(v) = data.rest.row(v);
    };
    return update_basis(old_anchors, data.anchors, blocks, touched_vertices(n, c.rows),
                        std::move(basis.G), std::move(basis.offset), data.anchors, basis, columns,
                        offset);
}

bool handle_basis_update(const BilaplacianData& data, const std::vector<int>& old_anchors,
                         const std::vector<BasisBlock>& blocks, HandleBasis& basis) {
    const MinQuadWithFixedData& sys = data.system;
    const DeformationPatch& patch = data.patch;
    const int n = static_cast<int>(data.rest.rows());
    const int h = static_cast<int>(data.handles.size());
    const int m = patch.size();
    if (!correctable(sys, m, n, basis, old_anchors))
        return false;
    const SystemCorrection& c = sys.correction;
    const CorrectionBase base{sys.Q, &sys.slot, sys.solver};
    const auto columns = [&](const MatrixXd& W, const std::vector<int>& index,
                             const std::vector<char>& fresh, MatrixXd& G) {
        // Over the patch: the displacement's response; handles take W's rows, rings 0.
        MatrixXd X(m, G.cols());
        for (int k = 0; k < m; ++k)
            X.row(k) = G.row(patch.vertices[k]);
        correct_columns(base, c, fresh, touched_values(c, index, W, 1.0, true, &patch.vertices), X);
        G.setZero();
        for (const int k : sys.unknown)
            G.row(patch.vertices[k]) = X.row(k);
        for (int i = 0; i < h; ++i)
            G.row(data.handles[i]) = W.row(i);
    };
    const auto offset = [&](const std::vector<int>& index, const MatrixXd& T0, MatrixXd& X0) {
        // The offset's displacement D = X_0 − rest; touched handles move (target 0: D = −rest).
        MatrixXd D(m, 3);
        for (int k = 0; k < m; ++k)
            D.row(k) = X0.row(patch.vertices[k]) - data.rest.row(patch.vertices[k]);
        MatrixXd v0 = MatrixXd::Zero(c.size(), 3);
        for (int i = 0; i < c.size(); ++i) {
            const int v = patch.vertices[c.rows[i]];
            if (c.known[i] && index[v] >= 0)
                v0.row(i) = T0.row(index[v]) - data.rest.row(v);
        }
        system_correction_apply(base, c, v0, D);
        X0 = data.rest;
        for (const int k : sys.unknown)
            X0.row(patch.vertices[k]) += D.row(k);
        for (int i = 0; i < h; ++i)
            X0.row(data.handles[i]) = T0.row(i);
    };
    return update_basis(old_anchors, data.handles, blocks,
                        touched_vertices(n, c.rows, &patch.vertices), std::move(basis.G),
                        std::move(basis.offset), data.handles, basis, columns, offset);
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
    check_basis_targets(basis, targets, "handle_basis_fit_maps");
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
    check_basis_targets(basis, targets, "handle_basis_frame");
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
