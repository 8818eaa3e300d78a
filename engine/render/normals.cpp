#include "engine/render/normals.h"

namespace lapedit {

void compute_vertex_normals(const MatrixXd& V, const MatrixXi& F, MatrixXd& N) {
    if (N.rows() != V.rows() || N.cols() != 3)
        N.resize(V.rows(), 3);
    N.setZero();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
        const Vector3d p0 = row3(V, a);
        const Vector3d n = (row3(V, b) - p0).cross(row3(V, c) - p0);
        N.row(a) += n.transpose();
        N.row(b) += n.transpose();
        N.row(c) += n.transpose();
    }
    for (Eigen::Index i = 0; i < N.rows(); ++i) {
        const double len = N.row(i).norm();
        if (len > 0.0)
            N.row(i) /= len;
        else
            N.row(i) = Eigen::RowVector3d(0.0, 0.0, 1.0);
    }
}

}  // namespace lapedit
