#include "engine/geometry/operators/curvature.h"

#include <string>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/mesh/normals.h"

namespace lapedit {
namespace {

// Prefixes the message of an error from the operators below with the public function's name,
// keeping the inner one: "mean_curvature: symmetric_laplacian: face 17 has zero area ...".
template <class Fn>
auto rethrow_as(const char* who, Fn&& fn) {
    try {
        return fn();
    } catch (const InvalidInputException& e) {
        throw InvalidInputException(std::string(who) + ": " + e.what());
    }
}

std::vector<char> boundary_vertices(const Mesh& mesh) {
    const Topology& topo = mesh.topology();
    std::vector<char> boundary(mesh.num_vertices(), 0);
    for (int e = 0; e < topo.num_edges(); ++e) {
        if (topo.edge_face_count[e] == 1)
            boundary[topo.edges(e, 0)] = boundary[topo.edges(e, 1)] = 1;
    }
    return boundary;
}

// (L V) with L = D − W cotangent: row i is Σ_j w_ij (v_i − v_j) = ½ Σ_j (cot α + cot β)(v_i − v_j).
// H_i = |2 (L V)_i| / (4 A_i); the sign compares (L V)_i with the vertex normal.
VectorXd cotangent_mean_curvature(const Mesh& mesh, bool with_sign) {
    const MatrixXd LV = symmetric_laplacian(mesh, {Weights::Cotangent}) * mesh.positions();
    const VectorXd A = vertex_areas(mesh, MassType::MixedVoronoi);
    const std::vector<char> boundary = boundary_vertices(mesh);
    const MatrixXd N = with_sign ? vertex_normals(mesh) : MatrixXd();
    VectorXd H = VectorXd::Zero(mesh.num_vertices());
    for (int i = 0; i < mesh.num_vertices(); ++i) {
        if (boundary[i] || !(A[i] > 0.0))
            continue;
        H[i] = LV.row(i).norm() / (2.0 * A[i]);
        // Σ w (v_i − v_j) points outwards where the surface bulges out: the mean-curvature
        // normal Σ w (v_j − v_i) then points against the normal, which is the convex case.
        if (with_sign && LV.row(i).dot(N.row(i)) < 0.0)
            H[i] = -H[i];
    }
    return H;
}

VectorXd delta_norm(const Mesh& mesh, Weights weights, double scale) {
    const MatrixXd delta = normalized_laplacian(mesh, {weights}) * mesh.positions();
    return scale * delta.rowwise().norm();
}

// `field` computed in the mesh's frame (differences of positions near the origin, lengths
// near 1) and mapped back by its units, length^power; refused when a value is not
// representable in doubles (the message names the vertex).
template <class Fn>
VectorXd in_frame(const Mesh& mesh, int power, Fn&& field) {
    const GeometryFrame frame = frame_of(mesh);
    if (frame.identity())
        return field(mesh);
    const VectorXd local = field(frame.local(mesh));
    VectorXd H(local.size());
    for (Eigen::Index i = 0; i < local.size(); ++i) {
        H[i] = frame.to_world_units(local[i], power);
        if (!std::isfinite(H[i]) || (local[i] != 0.0 && H[i] == 0.0)) {
            throw InvalidInputException("the value at vertex " + std::to_string(i) +
                                        " is beyond the range of a double at this mesh's scale");
        }
    }
    return H;
}

}  // namespace

VectorXd mean_curvature(const Mesh& mesh) {
    return rethrow_as(__func__, [&] {
        return in_frame(mesh, -1, [](const Mesh& m) { return cotangent_mean_curvature(m, false); });
    });
}

VectorXd signed_mean_curvature(const Mesh& mesh) {
    return rethrow_as(__func__, [&] {
        return in_frame(mesh, -1, [](const Mesh& m) { return cotangent_mean_curvature(m, true); });
    });
}

VectorXd naive_mean_curvature(const Mesh& mesh) {
    // |δ| with uniform weights: a length.
    return rethrow_as(__func__, [&] {
        return in_frame(mesh, 1,
                        [](const Mesh& m) { return delta_norm(m, Weights::Uniform, 1.0); });
    });
}

VectorXd laplacian_curvature(const Mesh& mesh, Weights weights) {
    return rethrow_as(__func__, [&] {
        return in_frame(mesh, 1, [&](const Mesh& m) { return delta_norm(m, weights, 0.5); });
    });
}

}  // namespace lapedit
