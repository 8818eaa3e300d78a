#include "engine/geometry/normals.h"

#include <string>
#include <vector>

#include "engine/geometry/exceptions.h"

namespace lapedit {
namespace {

Vector3d twice_area_normal(const Mesh& mesh, int f) {
    const MatrixXi& F = mesh.faces();
    const MatrixXd& V = mesh.positions();
    const Vector3d a = row3(V, F(f, 0)), b = row3(V, F(f, 1)), c = row3(V, F(f, 2));
    return (b - a).cross(c - a);
}

void normalize_rows(MatrixXd& N) {
    for (int i = 0; i < N.rows(); ++i) {
        const double length = N.row(i).norm();
        if (length > 0.0)
            N.row(i) /= length;
    }
}

}  // namespace

MatrixXd face_normals(const Mesh& mesh) {
    MatrixXd N(mesh.num_faces(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f)
        N.row(f) = twice_area_normal(mesh, f).transpose();
    normalize_rows(N);
    return N;
}

MatrixXd vertex_normals(const Mesh& mesh) {
    const MatrixXi& F = mesh.faces();
    MatrixXd N = MatrixXd::Zero(mesh.num_vertices(), 3);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        // Unnormalized: the cross product already weights by area.
        const Vector3d n = twice_area_normal(mesh, f);
        for (int k = 0; k < 3; ++k)
            N.row(F(f, k)) += n.transpose();
    }
    normalize_rows(N);
    return N;
}

MatrixXd vertex_normals(const Mesh& mesh, const MatrixXd& positions) {
    const int n = mesh.num_vertices();
    if (positions.rows() != n || positions.cols() != 3) {
        throw InvalidInputException("vertex_normals: expected " + std::to_string(n) +
                                    " by 3 positions, got " + std::to_string(positions.rows()) +
                                    " by " + std::to_string(positions.cols()));
    }
    // Accumulated interleaved (one cache line per vertex, not three column strides), in the
    // same face order as above, so every sum is the same.
    const MatrixXi& F = mesh.faces();
    std::vector<double> sum(static_cast<size_t>(n) * 3, 0.0);
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vector3d a = row3(positions, F(f, 0)), b = row3(positions, F(f, 1)),
                       c = row3(positions, F(f, 2));
        const Vector3d normal = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k) {
            double* s = &sum[static_cast<size_t>(F(f, k)) * 3];
            s[0] += normal[0];
            s[1] += normal[1];
            s[2] += normal[2];
        }
    }
    MatrixXd N(n, 3);
    for (int i = 0; i < n; ++i) {
        const Eigen::RowVector3d v(sum[3 * i], sum[3 * i + 1], sum[3 * i + 2]);
        const double length = v.norm();
        N.row(i) = length > 0.0 ? Eigen::RowVector3d(v / length) : v;
    }
    return N;
}

}  // namespace lapedit
