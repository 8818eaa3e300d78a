#include "engine/geometry/param/distortion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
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
    for (int i = 0; i < m; ++i) {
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
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.faces()(report.face_ids[i], k);
            sum[v] += report.angle_distortion[static_cast<Eigen::Index>(i)];
            count[v] += 1;
        }
    }
    return sum.cwiseQuotient(count.cwiseMax(1.0));
}

}  // namespace lapedit
