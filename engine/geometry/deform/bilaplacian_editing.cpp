#include "engine/geometry/deform/bilaplacian_editing.h"

#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

// The known rows over the patch: the handles (in order), then the two rings, then the ROI's
// isolated vertices (displacement 0).
std::vector<int> bilaplacian_known_rows(const Topology& topology, const DeformationPatch& patch,
                                        const std::vector<int>& handles) {
    std::vector<char> is_known(patch.size(), 0);
    std::vector<int> known;
    for (const int h : handles) {
        known.push_back(patch.local[h]);
        is_known[known.back()] = 1;
    }
    for (int k = patch.roi_size(); k < patch.size(); ++k) {
        known.push_back(k);
        is_known[k] = 1;
    }
    for (int k = 0; k < patch.roi_size(); ++k) {
        if (!is_known[k] && topology.valence(patch.vertices[k]) == 0) {
            known.push_back(k);
            is_known[k] = 1;
        }
    }
    return known;
}

}  // namespace

void bilaplacian_precompute(const Mesh& rest, const std::vector<int>& handles,
                            const std::vector<int>& roi, const BilaplacianOptions& options,
                            BilaplacianData& data) {
    constexpr const char* who = "bilaplacian_precompute";
    BilaplacianData next;
    next.patch = make_deformation_patch(rest, handles, roi, 2, who);
    next.handles = handles;
    next.rest = rest.positions();
    const DeformationPatch& patch = next.patch;
    const Topology& topology = rest.topology();

    const SparseMatrix L = symmetric_laplacian(rest, options.weights);
    const VectorXd area = vertex_areas(rest, options.mass, options.weights.polygons);
    // With d = 0 outside the ROI, (L d)_i can be non-zero only on the ROI and ring 1: those are
    // the rows of the energy. Their stencils reach ring 2, the last column the patch needs.
    const int num_rows = patch.whole_mesh ? patch.size() : patch.layer_end[1];
    std::vector<Triplet> entries;
    VectorXd inv_mass = VectorXd::Zero(num_rows);
    for (int r = 0; r < num_rows; ++r) {
        const int v = patch.vertices[r];
        if (topology.valence(v) == 0)
            continue;  // isolated: an all-zero Laplacian row, and no area to divide by
        if (!(area[v] > 0)) {
            throw InvalidInputException(std::string(who) + ": vertex " + std::to_string(v) +
                                        " has zero area (its faces are degenerate)");
        }
        inv_mass[r] = 1.0 / area[v];
        for (SparseMatrix::InnerIterator it(L, v); it; ++it)  // column v = row v: L symmetric
            entries.emplace_back(r, patch.local[it.row()], it.value());
    }
    SparseMatrix L_patch(num_rows, patch.size());
    L_patch.setFromTriplets(entries.begin(), entries.end());
    const SparseMatrix scaled = inv_mass.asDiagonal() * L_patch;
    SparseMatrix Q = SparseMatrix(L_patch.transpose()) * scaled;
    // Exactly symmetric, whatever order the product summed in.
    Q = 0.5 * (Q + SparseMatrix(Q.transpose()));

    std::vector<int> known = bilaplacian_known_rows(topology, patch, handles);
    if (static_cast<int>(known.size()) < patch.size()) {
        min_quad_with_fixed_precompute(Q, known, next.system, options.backend);
    } else {
        // Nothing is free (every ROI vertex is a handle): no system to factor.
        next.system.n = patch.size();
        next.system.known = std::move(known);
    }
    data = std::move(next);
}

bool bilaplacian_change_handles(const Mesh& rest, BilaplacianData& data,
                                const std::vector<int>& handles, int max_touched) {
    constexpr const char* who = "bilaplacian_change_handles";
    if (rest.num_vertices() != data.rest.rows() || data.system.slot.empty())
        return false;
    const DeformationPatch& patch = data.patch;
    // The same checks as precompute; the patch depends on the ROI only, which must not change.
    if (!deformation_patch_unchanged(rest, patch, handles, 2, who))
        return false;
    const std::vector<int> known = bilaplacian_known_rows(rest.topology(), patch, handles);
    if (static_cast<int>(known.size()) >= patch.size())
        return false;  // nothing free: precompute handles it
    if (!min_quad_with_fixed_change_known(data.system, known, max_touched))
        return false;
    data.handles = handles;
    return true;
}

MatrixXd bilaplacian_solve(const BilaplacianData& data, const MatrixXd& handle_targets) {
    constexpr const char* who = "bilaplacian_solve";
    check_deformation_targets(handle_targets, data.handles.size(), who);
    const int h = static_cast<int>(data.handles.size());
    MatrixXd X = data.rest;
    if (!data.system.unknown.empty()) {
        MatrixXd Y = MatrixXd::Zero(static_cast<Eigen::Index>(data.system.known.size()), 3);
        for (int i = 0; i < h; ++i)
            Y.row(i) = handle_targets.row(i) - data.rest.row(data.handles[i]);
        const MatrixXd D = min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
        // Only the free vertices change, so everything else stays bit for bit.
        for (const int k : data.system.unknown)
            X.row(data.patch.vertices[k]) += D.row(k);
    }
    for (int i = 0; i < h; ++i)
        X.row(data.handles[i]) = handle_targets.row(i);
    return X;
}

MatrixXd bilaplacian_deform(const Mesh& rest, const std::vector<int>& handles,
                            const std::vector<int>& roi, const MatrixXd& handle_targets,
                            const BilaplacianOptions& options) {
    BilaplacianData data;
    bilaplacian_precompute(rest, handles, roi, options, data);
    return bilaplacian_solve(data, handle_targets);
}

}  // namespace lapedit
