#include "engine/geometry/deform/roi_editing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/checks.h"

namespace lapedit {
namespace {

// A ROI part without an outside neighbour is a whole component: only a handle holds it.
void require_hold_per_component(const Mesh& mesh, const std::vector<char>& in_roi,
                                const std::vector<char>& is_handle, const std::string& who) {
    const Topology& t = mesh.topology();
    std::vector<char> has_outside(t.num_components, 0), has_handle(t.num_components, 0),
        has_face(t.num_components, 0);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const int c = t.component[v];
        has_outside[c] |= !in_roi[v];
        has_handle[c] |= is_handle[v];
        has_face[c] |= t.valence(v) > 0;
    }
    for (int c = 0; c < t.num_components; ++c) {
        if (has_outside[c] || has_handle[c] || !has_face[c])
            continue;
        const int example = static_cast<int>(std::find(t.component.begin(), t.component.end(), c) -
                                             t.component.begin());
        const auto size = std::count(t.component.begin(), t.component.end(), c);
        throw InvalidInputException(
            who + ": the region of interest covers all of connected component " +
            std::to_string(c) + " (" + std::to_string(size) + " vertices, e.g. vertex " +
            std::to_string(example) +
            ") and it has no handle, so nothing holds its translation; add a handle there or "
            "leave a vertex of it outside the region");
    }
}

// The normalized Laplacian rows I − D⁻¹W of the first `num_rows` local vertices, #rows by
// #local. Their weights come from the faces around them, which are all in `local`.
SparseMatrix local_laplacian_rows(const Mesh& local, int num_rows,
                                  const std::vector<int>& global_faces,
                                  const std::vector<int>& local_to_global,
                                  const WeightOptions& weights, const std::string& who) {
    SparseMatrix W;
    try {
        W = weight_matrix(local, weights);
    } catch (const InvalidInputException& e) {
        // Name the face by its id in the user's mesh, not in the local one.
        const VectorXd areas = face_areas(local);
        Eigen::Index worst = 0;
        areas.minCoeff(&worst);
        throw InvalidInputException(who + ": face " + std::to_string(global_faces[worst]) +
                                    " next to the region of interest is degenerate (" + e.what() +
                                    ")");
    }
    std::vector<Triplet> entries;
    entries.reserve(static_cast<size_t>(W.nonZeros()) + num_rows);
    for (int i = 0; i < num_rows; ++i) {
        double sum = 0;
        for (SparseMatrix::InnerIterator it(W, i); it; ++it)
            sum += it.value();
        if (!(sum > 0)) {
            throw InvalidInputException(
                who + ": the " + to_string(weights.weights) + " weights of vertex " +
                std::to_string(local_to_global[i]) + " sum to " + std::to_string(sum) +
                " (obtuse triangles); clamp the weights or use uniform weights");
        }
        entries.emplace_back(i, i, 1.0);
        // W is symmetric: column i holds row i.
        for (SparseMatrix::InnerIterator it(W, i); it; ++it)
            entries.emplace_back(i, static_cast<int>(it.row()), -it.value() / sum);
    }
    SparseMatrix A(num_rows, local.num_vertices());
    A.setFromTriplets(entries.begin(), entries.end());
    return A;
}

}  // namespace

const char* to_string(RoiHandleMode mode) {
    switch (mode) {
        case RoiHandleMode::KeepLaplacianRow:
            return "keep-laplacian-row";
        case RoiHandleMode::BoundaryCondition:
            return "boundary-condition";
    }
    return "unknown";
}

void roi_editing_precompute(const Mesh& rest, const std::vector<int>& roi,
                            const std::vector<int>& handles, const RoiEditingOptions& options,
                            RoiEditingData& data) {
    const std::string who = "roi_editing_precompute";
    if (roi.empty()) {
        throw InvalidInputException(who + ": the region of interest is empty");
    }
    check_vertex_ids(rest, roi, who.c_str());
    check_vertex_ids(rest, handles, who.c_str());
    const bool keep_rows = options.handle_mode == RoiHandleMode::KeepLaplacianRow;
    if (keep_rows && (!(options.handle_weight > 0) || !std::isfinite(options.handle_weight))) {
        throw InvalidInputException(who + ": handle weight must be positive and finite, got " +
                                    std::to_string(options.handle_weight));
    }
    const int n = rest.num_vertices();
    std::vector<char> in_roi(n, 0), is_handle(n, 0);
    for (const int v : roi)
        in_roi[v] = 1;
    check_distinct_ids(handles, who.c_str(), "given as a handle");
    for (const int h : handles) {
        if (!in_roi[h]) {
            throw InvalidInputException(who + ": handle vertex " + std::to_string(h) +
                                        " is not inside the region of interest");
        }
        is_handle[h] = 1;
    }
    require_hold_per_component(rest, in_roi, is_handle, who);

    const Topology& t = rest.topology();
    RoiEditingData next;
    next.options = options;
    next.handles = handles;
    next.rest = rest.positions();
    // Solved: ROI vertices with faces, except hard-fixed handles. Isolated ones have no row.
    std::vector<int> global_to_local(n, -1);
    for (int v = 0; v < n; ++v) {
        if (in_roi[v] && t.valence(v) > 0 && (keep_rows || !is_handle[v])) {
            global_to_local[v] = static_cast<int>(next.local_to_global.size());
            next.local_to_global.push_back(v);
        }
    }
    next.num_solved = static_cast<int>(next.local_to_global.size());
    for (size_t k = 0; k < handles.size(); ++k) {
        if (global_to_local[handles[k]] < 0)
            next.hard_handles.push_back(static_cast<int>(k));
    }

    if (next.num_solved > 0) {
        // The faces touching a solved vertex carry all of its weights; their other vertices are
        // the held one-ring.
        std::vector<int> touching;
        std::vector<int> held;
        // A polygon mesh's polygon operators: the polygons touching a solved vertex, whose
        // corners are all coupled with it.
        const bool polygonal =
            rest.has_polygons() && options.weights.polygons == PolygonOperator::Polygon;
        std::vector<int> touching_polygons;
        if (polygonal) {
            const PolygonFaces& polygons = rest.polygons();
            for (int p = 0; p < polygons.num_polygons(); ++p) {
                for (const int v : polygons.polygon(p)) {
                    if (global_to_local[v] >= 0) {
                        touching_polygons.push_back(p);
                        break;
                    }
                }
            }
            for (const int p : touching_polygons) {
                for (int t = polygons.triangle_offsets[p]; t < polygons.triangle_offsets[p + 1];
                     ++t)
                    touching.push_back(t);
                for (const int v : polygons.polygon(p)) {
                    if (global_to_local[v] == -1) {
                        global_to_local[v] = -2;
                        held.push_back(v);
                    }
                }
            }
        }
        for (int f = 0; f < rest.num_faces() && !polygonal; ++f) {
            for (int k = 0; k < 3; ++k) {
                if (global_to_local[rest.faces()(f, k)] >= 0) {
                    touching.push_back(f);
                    break;
                }
            }
        }
        for (const int f : polygonal ? std::vector<int>{} : touching) {
            for (int k = 0; k < 3; ++k) {
                const int v = rest.faces()(f, k);
                if (global_to_local[v] == -1) {
                    global_to_local[v] = -2;  // seen, numbered below in ascending order
                    held.push_back(v);
                }
            }
        }
        std::sort(held.begin(), held.end());
        for (const int v : held) {
            global_to_local[v] = static_cast<int>(next.local_to_global.size());
            next.local_to_global.push_back(v);
        }
        const int num_local = static_cast<int>(next.local_to_global.size());
        MatrixXd local_V(num_local, 3);
        for (int i = 0; i < num_local; ++i)
            local_V.row(i) = rest.positions().row(next.local_to_global[i]);
        const auto local_mesh = [&] {
            if (polygonal) {
                std::vector<int> offsets{0}, corners;
                for (const int p : touching_polygons) {
                    for (const int v : rest.polygons().polygon(p))
                        corners.push_back(global_to_local[v]);
                    offsets.push_back(static_cast<int>(corners.size()));
                }
                return polygon_mesh(std::move(local_V), std::move(offsets), std::move(corners));
            }
            MatrixXi local_F(touching.size(), 3);
            for (size_t i = 0; i < touching.size(); ++i) {
                for (int k = 0; k < 3; ++k)
                    local_F(i, k) = global_to_local[rest.faces()(touching[i], k)];
            }
            return Mesh(std::move(local_V), std::move(local_F));
        };
        const Mesh local = local_mesh();
        const SparseMatrix A = local_laplacian_rows(local, next.num_solved, touching,
                                                    next.local_to_global, options.weights, who);

        SparseMatrix Q = SparseMatrix(A.transpose()) * A;
        const double w2 = options.handle_weight * options.handle_weight;
        std::vector<Triplet> handle_terms;
        for (size_t k = 0; k < handles.size(); ++k) {
            const int l = global_to_local[handles[k]];
            if (l >= 0 && l < next.num_solved) {
                next.soft_rows.push_back({l, static_cast<int>(k)});
                handle_terms.emplace_back(l, l, w2);
            } else if (l >= next.num_solved) {
                next.held_rows.push_back({l - next.num_solved, static_cast<int>(k)});
            }
        }
        SparseMatrix H(num_local, num_local);
        H.setFromTriplets(handle_terms.begin(), handle_terms.end());
        Q += H;
        std::vector<int> known(num_local - next.num_solved);
        for (size_t i = 0; i < known.size(); ++i)
            known[i] = next.num_solved + static_cast<int>(i);
        min_quad_with_fixed_precompute(Q, known, next.system, options.backend);
    }
    data = std::move(next);
}

MatrixXd roi_editing_solve(const RoiEditingData& data, const MatrixXd& handle_targets) {
    const std::string who = "roi_editing_solve";
    const MatrixXd& T = handle_targets;
    check_targets(T, data.handles.size(), who.c_str(), "handle");
    MatrixXd X = data.rest;
    auto shift = [&](int k) { return T.row(k) - data.rest.row(data.handles[k]); };
    if (data.num_solved > 0) {
        // Displacements from the rest pose: zero on the ring, the handles' shifts elsewhere.
        const int num_local = static_cast<int>(data.local_to_global.size());
        MatrixXd B;
        if (!data.soft_rows.empty()) {
            const double w2 = data.options.handle_weight * data.options.handle_weight;
            B = MatrixXd::Zero(num_local, 3);
            for (const RoiHandleRow& r : data.soft_rows)
                B.row(r.row) = w2 * shift(r.handle);
        }
        MatrixXd Y = MatrixXd::Zero(num_local - data.num_solved, 3);
        for (const RoiHandleRow& r : data.held_rows)
            Y.row(r.row) = shift(r.handle);
        const MatrixXd D = min_quad_with_fixed_solve(data.system, B, Y);
        for (int i = 0; i < data.num_solved; ++i) {
            const int v = data.local_to_global[i];
            X.row(v) += D.row(i);
        }
    }
    for (const int k : data.hard_handles)
        X.row(data.handles[k]) = T.row(k);
    return X;
}

MatrixXd roi_editing(const Mesh& rest, const std::vector<int>& roi, const std::vector<int>& handles,
                     const MatrixXd& handle_targets, const RoiEditingOptions& options) {
    RoiEditingData data;
    roi_editing_precompute(rest, roi, handles, options, data);
    return roi_editing_solve(data, handle_targets);
}

}  // namespace lapedit
