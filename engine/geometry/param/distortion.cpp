#include "engine/geometry/param/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"

namespace lapedit {
namespace {

constexpr double kNoise = 16 * std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

DistortionStats summarize(std::vector<double> values) {
    DistortionStats s;
    s.count = static_cast<int>(values.size());
    if (values.empty())
        return s;
    std::sort(values.begin(), values.end());
    s.min = values.front();
    s.max = values.back();
    s.mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
    auto rank = [&](double p) {  // nearest rank: the smallest value with >= p of them below
        const auto k = static_cast<size_t>(std::ceil(p * values.size()));
        return values[std::clamp<size_t>(k, 1, values.size()) - 1];
    };
    s.median = rank(0.5);
    s.p90 = rank(0.9);
    s.p95 = rank(0.95);
    s.p99 = rank(0.99);
    return s;
}

// σ1 / σ2 of [a b; c d]: σ = √((a+d)²+(c−b)²)/2 ± √((a−d)²+(c+b)²)/2.
double singular_value_ratio(double a, double b, double c, double d) {
    const double s_plus = 0.5 * std::hypot(a + d, c - b);
    const double s_minus = 0.5 * std::hypot(a - d, c + b);
    return (s_plus + s_minus) / std::abs(s_plus - s_minus);
}

// The polygons whose fan triangles are all among `face_ids` (a chart may hold part of one).
std::vector<int> whole_polygons(const Mesh& mesh, const std::vector<int>& face_ids) {
    const PolygonFaces& P = mesh.polygons();
    std::vector<int> count(P.num_polygons(), 0);
    for (const int f : face_ids)
        ++count[P.triangle_polygon[f]];
    std::vector<int> ids;
    for (int p = 0; p < P.num_polygons(); ++p) {
        const int triangles = P.triangle_offsets[p + 1] - P.triangle_offsets[p];
        if (triangles > 0 && count[p] == triangles)
            ids.push_back(p);
    }
    return ids;
}

// One polygon's 3D area, signed uv area and angle distortion: J is the least-squares affine
// map from the corners in an orthonormal frame of the polygon's plane (its Newell normal) to
// their uv, exact for a planar polygon mapped affinely (a triangle's J). Returns 2 for a
// degenerate 3D polygon, 1 for a degenerate uv one, else 0.
int polygon_distortion(const MatrixXd& V, const MatrixXd& uv, std::span<const int> corners,
                       double& area3, double& signed_uv_area, double& angle) {
    const int k = static_cast<int>(corners.size());
    Vector3d centre = Vector3d::Zero();
    Eigen::Vector2d uv_centre = Eigen::Vector2d::Zero();
    for (const int c : corners) {
        centre += row3(V, c);
        uv_centre += uv.row(c).transpose();
    }
    centre /= k;
    uv_centre /= k;
    Vector3d normal = Vector3d::Zero();
    double spread3 = 0, spread2 = 0, cross2 = 0;
    for (int i = 0; i < k; ++i) {
        const Vector3d a = row3(V, corners[i]) - centre;
        const Vector3d b = row3(V, corners[(i + 1) % k]) - centre;
        const Eigen::Vector2d u = uv.row(corners[i]).transpose() - uv_centre;
        const Eigen::Vector2d w = uv.row(corners[(i + 1) % k]).transpose() - uv_centre;
        normal += a.cross(b);
        cross2 += u.x() * w.y() - u.y() * w.x();
        spread3 += a.squaredNorm();
        spread2 += u.squaredNorm();
    }
    const double cross3 = normal.norm();
    area3 = 0.5 * cross3;
    signed_uv_area = 0.5 * cross2;
    if (!(cross3 > kNoise * spread3)) {
        area3 = 0;
        angle = kNaN;
        return 2;
    }
    if (!(std::abs(cross2) > kNoise * spread2)) {
        angle = std::numeric_limits<double>::infinity();
        return 1;
    }
    const Vector3d n = normal / cross3;
    Vector3d ex = Vector3d::Zero();
    for (const int c : corners) {  // the corner farthest from the centre sets the frame's x
        const Vector3d a = row3(V, c) - centre;
        const Vector3d in_plane = a - a.dot(n) * n;
        if (in_plane.squaredNorm() > ex.squaredNorm())
            ex = in_plane;
    }
    ex.normalize();
    const Vector3d ey = n.cross(ex);
    Eigen::Matrix2d QQ = Eigen::Matrix2d::Zero(), DQ = Eigen::Matrix2d::Zero();
    for (const int c : corners) {
        const Vector3d a = row3(V, c) - centre;
        const Eigen::Vector2d q(a.dot(ex), a.dot(ey));
        const Eigen::Vector2d d = uv.row(c).transpose() - uv_centre;
        QQ += q * q.transpose();
        DQ += d * q.transpose();
    }
    const Eigen::Matrix2d J = DQ * QQ.inverse();
    angle = singular_value_ratio(J(0, 0), J(0, 1), J(1, 0), J(1, 1));
    return 0;
}

}  // namespace

DistortionReport parameterization_distortion(const Mesh& mesh, const MatrixXd& uv,
                                             std::optional<std::vector<int>> face_ids) {
    // Angles and area ratios do not depend on the mesh's position or size: measured in its
    // frame (frame.h), the 3D area mapped back.
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity()) {
        DistortionReport r =
            parameterization_distortion(frame.local(mesh), uv, std::move(face_ids));
        r.surface_area = frame.to_world_units(r.surface_area, 2);
        return r;
    }
    constexpr const char* who = "parameterization_distortion";
    if (uv.rows() != mesh.num_vertices() || uv.cols() != 2) {
        throw InvalidInputException(std::string(who) + ": uv must be " +
                                    std::to_string(mesh.num_vertices()) + " by 2, got " +
                                    std::to_string(uv.rows()) + " by " + std::to_string(uv.cols()));
    }
    if (!uv.allFinite())
        throw InvalidInputException(std::string(who) + ": uv has a non-finite entry");
    DistortionReport r;
    if (face_ids) {
        for (const int f : *face_ids) {
            if (f < 0 || f >= mesh.num_faces()) {
                throw InvalidInputException(std::string(who) + ": face id " + std::to_string(f) +
                                            " is out of range (the mesh has " +
                                            std::to_string(mesh.num_faces()) + " faces)");
            }
        }
        r.face_ids = std::move(*face_ids);
    } else {
        r.face_ids.resize(mesh.num_faces());
        std::iota(r.face_ids.begin(), r.face_ids.end(), 0);
    }
    if (mesh.has_polygons()) {
        r.per_polygon = true;
        r.face_ids = whole_polygons(mesh, r.face_ids);
    }
    const int m = static_cast<int>(r.face_ids.size());
    r.num_faces = m;
    r.signed_uv_area.resize(m);
    r.angle_distortion.resize(m);
    r.area_distortion.resize(m);

    const MatrixXd& V = mesh.positions();
    const MatrixXi& F = mesh.faces();
    VectorXd area3(m);
    std::vector<char> degenerate(m, 0);  // 1: uv, 2: 3D
    int positive = 0, negative = 0;
    for (int i = 0; i < m && r.per_polygon; ++i) {
        degenerate[i] = static_cast<char>(
            polygon_distortion(V, uv, mesh.polygons().polygon(r.face_ids[i]), area3[i],
                               r.signed_uv_area[i], r.angle_distortion[i]));
        r.degenerate_3d += degenerate[i] == 2;
        r.degenerate_uv += degenerate[i] == 1;
        if (degenerate[i] == 0)
            (r.signed_uv_area[i] > 0 ? positive : negative)++;
    }
    for (int i = 0; i < m && !r.per_polygon; ++i) {
        const int f = r.face_ids[i];
        const Vector3d p0 = row3(V, F(f, 0)), e1 = row3(V, F(f, 1)) - p0,
                       e2 = row3(V, F(f, 2)) - p0;
        const Vector3d normal = e1.cross(e2);
        const double l1 = e1.norm(), l2 = e2.norm(), cross3 = normal.norm();
        area3[i] = 0.5 * cross3;
        const Eigen::Vector2d t0 = uv.row(F(f, 0)).transpose();
        const Eigen::Vector2d d1 = uv.row(F(f, 1)).transpose() - t0;
        const Eigen::Vector2d d2 = uv.row(F(f, 2)).transpose() - t0;
        const double cross2 = d1.x() * d2.y() - d1.y() * d2.x();
        r.signed_uv_area[i] = 0.5 * cross2;
        if (!(cross3 > kNoise * l1 * l2)) {
            degenerate[i] = 2;
            ++r.degenerate_3d;
            area3[i] = 0;
            r.angle_distortion[i] = kNaN;
            continue;
        }
        if (!(std::abs(cross2) > kNoise * d1.norm() * d2.norm())) {
            degenerate[i] = 1;
            ++r.degenerate_uv;
            r.angle_distortion[i] = std::numeric_limits<double>::infinity();
            continue;
        }
        (cross2 > 0 ? positive : negative)++;
        // The triangle in an orthonormal frame of its plane: q1 = (l1, 0), q2 = (x2, y2), y2 > 0.
        const Vector3d ex = e1 / l1, ey = (normal / cross3).cross(ex);
        const double x2 = e2.dot(ex), y2 = e2.dot(ey);
        // J = [d1 d2] · [q1 q2]⁻¹, with [q1 q2]⁻¹ = [1/l1, −x2/(l1 y2); 0, 1/y2].
        const double a = d1.x() / l1, c = d1.y() / l1;
        const double b = (d2.x() - a * x2) / y2, d = (d2.y() - c * x2) / y2;
        // Closed-form singular values of [a b; c d]: σ = √((a+d)²+(c−b)²)/2 ± √((a−d)²+(c+b)²)/2.
        const double s_plus = 0.5 * std::hypot(a + d, c - b);
        const double s_minus = 0.5 * std::hypot(a - d, c + b);
        r.angle_distortion[i] = (s_plus + s_minus) / std::abs(s_plus - s_minus);
    }
    r.orientation = negative > positive ? -1 : 1;

    for (int i = 0; i < m; ++i) {
        if (degenerate[i] == 0) {
            r.uv_area += std::abs(r.signed_uv_area[i]);
            r.surface_area += area3[i];
            if (r.orientation * r.signed_uv_area[i] < 0)
                r.flipped_faces.push_back(r.face_ids[i]);
        } else if (degenerate[i] == 1) {
            r.surface_area += area3[i];
        }
    }
    r.flipped = static_cast<int>(r.flipped_faces.size());
    std::sort(r.flipped_faces.begin(), r.flipped_faces.end());

    std::vector<double> angles, areas, symmetric;
    for (int i = 0; i < m; ++i) {
        if (degenerate[i] == 2) {
            r.area_distortion[i] = kNaN;
            continue;
        }
        if (degenerate[i] == 1) {
            r.area_distortion[i] = 0;
            continue;
        }
        const double ratio =
            r.uv_area > 0 && r.surface_area > 0
                ? (std::abs(r.signed_uv_area[i]) / r.uv_area) / (area3[i] / r.surface_area)
                : kNaN;
        r.area_distortion[i] = ratio;
        angles.push_back(r.angle_distortion[i]);
        areas.push_back(ratio);
        symmetric.push_back(std::max(ratio, 1 / ratio));
    }
    r.angle = summarize(std::move(angles));
    r.area = summarize(std::move(areas));
    r.area_symmetric = summarize(std::move(symmetric));
    return r;
}

DistortionReport parameterization_distortion(const Mesh& mesh,
                                             const ParameterizationResult& result) {
    return parameterization_distortion(mesh, result.uv, result.face_ids);
}

VectorXd vertex_angle_distortion(const Mesh& mesh, const DistortionReport& report) {
    VectorXd sum = VectorXd::Zero(mesh.num_vertices());
    VectorXd count = VectorXd::Zero(mesh.num_vertices());
    for (size_t i = 0; i < report.face_ids.size(); ++i) {
        if (report.per_polygon) {
            for (const int v : mesh.polygons().polygon(report.face_ids[i])) {
                sum[v] += report.angle_distortion[static_cast<Eigen::Index>(i)];
                count[v] += 1;
            }
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.faces()(report.face_ids[i], k);
            sum[v] += report.angle_distortion[static_cast<Eigen::Index>(i)];
            count[v] += 1;
        }
    }
    return sum.cwiseQuotient(count.cwiseMax(1.0));
}

}  // namespace lapedit
