#include "engine/geometry/normals.h"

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

}  // namespace lapedit
