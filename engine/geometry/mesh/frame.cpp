#include "engine/geometry/mesh/frame.h"

#include <cmath>
#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

double GeometryFrame::scale() const {
    return std::ldexp(1.0, exponent);
}

MatrixXd GeometryFrame::to_local(const MatrixXd& P) const {
    MatrixXd Q(P.rows(), P.cols());
    for (Eigen::Index j = 0; j < P.cols(); ++j) {
        const double c = j < 3 ? centre[j] : 0.0;
        for (Eigen::Index i = 0; i < P.rows(); ++i)
            Q(i, j) = std::ldexp(P(i, j) - c, -exponent);
    }
    return Q;
}

MatrixXd GeometryFrame::to_world(const MatrixXd& Q) const {
    MatrixXd P(Q.rows(), Q.cols());
    for (Eigen::Index j = 0; j < Q.cols(); ++j) {
        const double c = j < 3 ? centre[j] : 0.0;
        for (Eigen::Index i = 0; i < Q.rows(); ++i)
            P(i, j) = std::ldexp(Q(i, j), exponent) + c;
    }
    return P;
}

Mesh GeometryFrame::local(const Mesh& mesh) const {
    Mesh m = mesh;
    m.set_positions(to_local(mesh.positions()));
    return m;
}

double GeometryFrame::to_world_units(double x, int power) const {
    return std::ldexp(x, power * exponent);
}

GeometryFrame frame_of(const MatrixXd& P) {
    GeometryFrame frame;
    if (P.rows() == 0 || P.cols() != 3)
        return frame;
    const Vector3d lo = P.colwise().minCoeff().transpose();
    const Vector3d hi = P.colwise().maxCoeff().transpose();
    // Halves first: neither the centre nor the extent may overflow for coordinates near the
    // largest double.
    const Vector3d centre = 0.5 * lo + 0.5 * hi;
    const Vector3d half = 0.5 * hi - 0.5 * lo;
    const double m = half.maxCoeff();
    if (!(m > 0.0) || !std::isfinite(m))
        return frame;  // a single point (or nothing to frame)
    const double diagonal = 2.0 * m * (half / m).norm();
    const bool near = centre.norm() <= kFrameOffsetDiagonals * diagonal;
    const double limit = std::ldexp(1.0, kFrameScaleBits);
    if (near && diagonal >= 1.0 / limit && diagonal <= limit)
        return frame;
    frame.exponent = static_cast<int>(std::lround(std::log2(diagonal)));
    // A component of the centre within a diagonal of 0 stays 0: only then is every p_i − c_i
    // exact (p_i within half the extent of c_i, so c_i / 2 <= p_i <= 2 c_i).
    for (int k = 0; k < 3; ++k)
        frame.centre[k] = std::abs(centre[k]) > diagonal ? centre[k] : 0.0;
    return frame;
}

GeometryFrame frame_of(const Mesh& mesh) {
    return frame_of(mesh.positions());
}

}  // namespace lapedit
