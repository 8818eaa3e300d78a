#include "engine/edit/groups.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

Vector3d group_rest_centroid(const Group& group, const MatrixXd& rest) {
    Vector3d sum = Vector3d::Zero();
    for (const int v : group.vertices)
        sum += row3(rest, v);
    return group.vertices.empty() ? sum : Vector3d(sum / double(group.vertices.size()));
}

Affine34d compose_affine(const Vector3d& translate, const Vector3d& axis, double degrees,
                         const Vector3d& scale, const Vector3d& pivot) {
    if (!translate.allFinite() || !axis.allFinite() || !std::isfinite(degrees) ||
        !scale.allFinite() || !pivot.allFinite()) {
        throw InvalidInputException("compose_affine: every number must be finite");
    }
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (degrees != 0) {
        // A zero axis has no direction to rotate about; a tiny one is as meaningless.
        if (!(axis.norm() > 1e-12))
            throw InvalidInputException("compose_affine: the rotation axis is zero");
        R = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis.normalized()).toRotationMatrix();
    }
    const Eigen::Matrix3d A = R * scale.asDiagonal();
    Affine34d m;
    m.leftCols<3>() = A;
    m.col(3) = pivot - A * pivot + translate;
    return m;
}

Affine34d fit_affine(const MatrixXd& rest, const MatrixXd& positions,
                     const std::vector<int>& vertices) {
    if (vertices.empty())
        throw InvalidInputException("fit_affine: no vertices to fit");
    for (const int v : vertices) {
        if (v < 0 || v >= rest.rows() || v >= positions.rows())
            throw InvalidInputException("fit_affine: vertex " + std::to_string(v) +
                                        " is out of range");
    }
    const int k = static_cast<int>(vertices.size());
    MatrixXd P(k, 3), X(k, 3);
    for (int j = 0; j < k; ++j) {
        P.row(j) = rest.row(vertices[j]);
        X.row(j) = positions.row(vertices[j]);
    }
    // About the centroids (better conditioned; c follows from them). A = I + E with E the
    // least-norm solution of Pc Eᵀ = Xc − Pc: directions the points do not span keep the
    // identity.
    const Eigen::RowVector3d p_mean = P.colwise().mean(), x_mean = X.colwise().mean();
    const MatrixXd Pc = P.rowwise() - p_mean, Xc = X.rowwise() - x_mean;
    const double scale = std::max(Pc.cwiseAbs().maxCoeff(), 1e-300);
    Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(Pc / scale);
    cod.setThreshold(1e-10);
    const MatrixXd Et = cod.solve((Xc - Pc) / scale);
    Affine34d m;
    const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + Et.transpose();
    m.leftCols<3>() = A;
    m.col(3) = x_mean.transpose() - A * p_mean.transpose();
    return m;
}

Affine34d chain_affine(const Affine34d& m, const Affine34d& then) {
    Affine34d r;
    r.leftCols<3>() = then.leftCols<3>() * m.leftCols<3>();
    r.col(3) = then.leftCols<3>() * m.col(3) + then.col(3);
    return r;
}

std::vector<Anchor> constraint_anchors(const Document& doc, const MatrixXd& rest) {
    std::vector<Anchor> all = doc.anchors;
    for (const Group& g : doc.groups) {
        for (const int v : g.vertices)
            all.push_back({v, apply_affine(g.affine, row3(rest, v)), g.kind});
    }
    return all;
}

Eigen::Vector3f default_group_colour(int id, AnchorKind kind) {
    static const float handles[][3] = {
        {1.0f, 0.55f, 0.1f}, {0.95f, 0.25f, 0.6f}, {1.0f, 0.85f, 0.2f}, {0.7f, 0.35f, 1.0f}};
    static const float fixed[][3] = {
        {0.2f, 0.5f, 1.0f}, {0.1f, 0.8f, 0.7f}, {0.45f, 0.75f, 0.25f}, {0.55f, 0.6f, 0.95f}};
    const float* c = kind == AnchorKind::Handle ? handles[id % 4] : fixed[id % 4];
    return {c[0], c[1], c[2]};
}

AffineParts decompose_affine(const Affine34d& m, const Vector3d& pivot) {
    AffineParts p;
    const Eigen::Matrix3d A = m.leftCols<3>();
    // x -> A (x - pivot) + pivot + t, so t = A pivot + c - pivot.
    p.translate = A * pivot + m.col(3) - pivot;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
    if (R.determinant() < 0) {
        // A reflection: put the sign into the scale so R stays a rotation.
        Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
        D(2, 2) = -1;
        R = svd.matrixU() * D * svd.matrixV().transpose();
    }
    const Eigen::Matrix3d S = R.transpose() * A;
    p.scale = S.diagonal();
    const Eigen::AngleAxisd aa(R);
    p.degrees = aa.angle() * 180.0 / M_PI;
    p.axis = p.degrees == 0 ? Vector3d::UnitZ() : aa.axis();
    return p;
}

}  // namespace lapedit

// Document's group look-ups live here with the rest of the group code.
namespace lapedit {

int Document::find_group(int id) const {
    for (size_t i = 0; i < groups.size(); ++i) {
        if (groups[i].id == id)
            return static_cast<int>(i);
    }
    return -1;
}

int Document::group_of(int vertex) const {
    for (size_t i = 0; i < groups.size(); ++i) {
        const std::vector<int>& v = groups[i].vertices;
        if (std::find(v.begin(), v.end(), vertex) != v.end())
            return static_cast<int>(i);
    }
    return -1;
}

}  // namespace lapedit
