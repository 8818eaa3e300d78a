#pragma once

// Symmetric positive (semi-)definite systems built from a mesh's topology alone, for the
// factorization tests and benchmarks: the uniform graph Laplacian and the normal matrix of
// least-squares Laplacian editing, the system the editor factors. Kept out of engine/geometry
// on purpose (the Laplacian operators live there).

#include <vector>

#include "engine/geometry/core/types.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit::test {

// D − W with w = 1 on every edge, plus `shift` on the diagonal. Singular without a shift.
inline SparseMatrix graph_laplacian(const Mesh& mesh, double shift = 0.0) {
    const Topology& t = mesh.topology();
    const int n = mesh.num_vertices();
    std::vector<Triplet> entries;
    entries.reserve(4 * t.num_edges() + n);
    for (int e = 0; e < t.num_edges(); ++e) {
        const int a = t.edges(e, 0), b = t.edges(e, 1);
        entries.emplace_back(a, b, -1.0);
        entries.emplace_back(b, a, -1.0);
        entries.emplace_back(a, a, 1.0);
        entries.emplace_back(b, b, 1.0);
    }
    for (int v = 0; v < n; ++v)
        entries.emplace_back(v, v, shift);
    SparseMatrix L(n, n);
    L.setFromTriplets(entries.begin(), entries.end());
    return L;
}

// Uniform normalized Laplacian I − D⁻¹W (not symmetric).
inline SparseMatrix normalized_graph_laplacian(const Mesh& mesh) {
    const Topology& t = mesh.topology();
    const int n = mesh.num_vertices();
    std::vector<Triplet> entries;
    for (int v = 0; v < n; ++v) {
        entries.emplace_back(v, v, 1.0);
        const double inv = t.valence(v) > 0 ? 1.0 / t.valence(v) : 0.0;
        for (int u : t.neighbors(v))
            entries.emplace_back(v, u, -inv);
    }
    SparseMatrix L(n, n);
    L.setFromTriplets(entries.begin(), entries.end());
    return L;
}

// LᵀL + w² SᵀS for L = I − D⁻¹W and soft anchors S: the least-squares editing system
// (2-ring pattern).
inline SparseMatrix editing_normal_matrix(const Mesh& mesh, const std::vector<int>& anchors,
                                          double weight) {
    const SparseMatrix L = normalized_graph_laplacian(mesh);
    SparseMatrix A = SparseMatrix(L.transpose()) * L;
    for (int a : anchors)
        A.coeffRef(a, a) += weight * weight;
    A.makeCompressed();
    return A;
}

// `count` vertex ids spread over [0, n).
inline std::vector<int> spread_ids(int n, int count) {
    std::vector<int> ids;
    for (int i = 0; i < count; ++i)
        ids.push_back(static_cast<int>((2 * i + 1) * (long long)n / (2 * count)));
    return ids;
}

}  // namespace lapedit::test
