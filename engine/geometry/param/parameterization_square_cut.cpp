// The first seed document's square-cut parameterization ("2D Parameterization").

#include <algorithm>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/param/parameterization.h"
#include "engine/geometry/param/parameterization_detail.h"

namespace lapedit {

SquareCut find_square_cut(const Mesh& mesh, int v1, std::optional<int> v2) {
    constexpr const char* who = "find_square_cut";
    check_vertex_ids(mesh, std::span<const int>(&v1, 1), who);
    const Topology& t = mesh.topology();
    int edge = -1;
    if (v2) {
        check_vertex_ids(mesh, std::span<const int>(&*v2, 1), who);
        if (*v2 == v1) {
            throw InvalidInputException(std::string(who) + ": v1 and v2 are both vertex " +
                                        std::to_string(v1) + "; the cut needs an edge");
        }
        edge = detail::find_edge(t, v1, *v2);
        if (edge < 0) {
            throw InvalidInputException(std::string(who) + ": vertices " + std::to_string(v1) +
                                        " and " + std::to_string(*v2) +
                                        " are not adjacent; (v1, v2) must be an edge");
        }
        const int count = t.edge_face_count[edge];
        if (count == 1) {
            throw TopologyException(std::string(who) + ": edge (" + std::to_string(v1) + ", " +
                                    std::to_string(*v2) +
                                    ") is on the boundary (one face); the cut needs an interior "
                                    "edge with a face on each side");
        }
        if (count > 2) {
            throw TopologyException(std::string(who) + ": edge (" + std::to_string(v1) + ", " +
                                    std::to_string(*v2) + ") is non-manifold (" +
                                    std::to_string(count) + " faces)");
        }
    } else {
        // Deterministic default: the lowest-id neighbour across an interior edge.
        if (t.valence(v1) == 0) {
            throw TopologyException(std::string(who) + ": vertex " + std::to_string(v1) +
                                    " is on no face");
        }
        for (const int u : t.neighbors(v1)) {
            const int e = detail::find_edge(t, v1, u);
            if (t.edge_face_count[e] == 2) {
                v2 = u;
                edge = e;
                break;
            }
        }
        if (!v2) {
            throw TopologyException(std::string(who) + ": every edge at vertex " +
                                    std::to_string(v1) +
                                    " is on the boundary or non-manifold; choose another vertex");
        }
    }

    SquareCut cut;
    cut.v1 = v1;
    cut.v2 = *v2;
    const MatrixXi& F = mesh.faces();
    for (int f = 0; f < mesh.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3), c = F(f, (k + 2) % 3);
            if (a == cut.v1 && b == cut.v2) {
                if (cut.removed_faces[0] >= 0) {
                    throw TopologyException(
                        std::string(who) + ": faces " + std::to_string(cut.removed_faces[0]) +
                        " and " + std::to_string(f) + " both hold " + std::to_string(v1) + "→" +
                        std::to_string(cut.v2) + " (inconsistent orientation)");
                }
                cut.removed_faces[0] = f;
                cut.v3 = c;
            } else if (a == cut.v2 && b == cut.v1) {
                if (cut.removed_faces[1] >= 0) {
                    throw TopologyException(
                        std::string(who) + ": faces " + std::to_string(cut.removed_faces[1]) +
                        " and " + std::to_string(f) + " both hold " + std::to_string(cut.v2) + "→" +
                        std::to_string(v1) + " (inconsistent orientation)");
                }
                cut.removed_faces[1] = f;
                cut.v4 = c;
            }
        }
    }
    if (cut.removed_faces[0] < 0 || cut.removed_faces[1] < 0) {
        // Both faces hold the edge in the same direction (the first check catches the second
        // face only when it holds v1→v2; this is v2→v1 twice or a missing side).
        throw TopologyException(std::string(who) + ": the two faces on edge (" +
                                std::to_string(v1) + ", " + std::to_string(cut.v2) +
                                ") are inconsistently oriented");
    }
    if (cut.v3 == cut.v4) {
        throw TopologyException(std::string(who) + ": the two faces on edge (" +
                                std::to_string(v1) + ", " + std::to_string(cut.v2) +
                                ") share their third vertex " + std::to_string(cut.v3) +
                                "; the quad would be degenerate");
    }
    return cut;
}

ParameterizationResult square_cut_parameterization(const Mesh& mesh, int v1, std::optional<int> v2,
                                                   SolverBackend backend) {
    constexpr const char* who = "square_cut_parameterization";
    const SquareCut cut = find_square_cut(mesh, v1, v2);
    std::vector<int> removed{cut.removed_faces[0], cut.removed_faces[1]};
    std::sort(removed.begin(), removed.end());
    std::vector<int> kept = detail::complement_faces(mesh.num_faces(), removed);
    const Mesh part = detail::submesh(mesh, kept);

    // (v4, v2, v3, v1) → (0,0), (0,1), (1,1), (1,0); see the header for the orientation.
    std::vector<int> known{cut.v4, cut.v2, cut.v3, cut.v1};
    detail::require_pinned_per_component(part, known, who);
    MatrixXd Y = MatrixXd::Zero(4, 2);
    Y << 0, 0, 0, 1, 1, 1, 1, 0;
    // Vertices on no remaining face have empty rows: pin them at 0 (a pinned corner keeps its
    // corner even if the cut left it on no face).
    const Topology& pt = part.topology();
    for (const int v : pt.isolated_vertices) {
        if (v != cut.v1 && v != cut.v2 && v != cut.v3 && v != cut.v4)
            known.push_back(v);
    }
    Y.conservativeResize(static_cast<Eigen::Index>(known.size()), 2);
    Y.bottomRows(Y.rows() - 4).setZero();

    const SparseMatrix L = symmetric_laplacian(part, {Weights::Uniform});
    MatrixXd uv = detail::solve_pinned(L, known, Y, backend);

    ParameterizationResult result;
    result.method = ParameterizationMethod::SquareCut;
    result.uv = std::move(uv);
    result.faces = part.faces();
    result.face_ids = std::move(kept);
    result.removed_faces = std::move(removed);
    result.boundary = {cut.v1, cut.v3, cut.v2, cut.v4};
    result.pinned = {cut.v4, cut.v2, cut.v3, cut.v1};
    result.square_cut = cut;
    return result;
}

}  // namespace lapedit
