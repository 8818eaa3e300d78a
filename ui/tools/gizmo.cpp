// The gizmo's maths: cursor positions to world-space maps about the pivot (see gizmo.h).
#include "ui/tools/gizmo.h"

#include <cmath>
#include <cstdlib>

#include <Eigen/SVD>

#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

//! x -> M (x - pivot) + pivot + d.
Affine34d about(const Vector3d& pivot, const Eigen::Matrix3d& M, const Vector3d& d) {
    Affine34d m;
    m.leftCols<3>() = M;
    m.col(3) = pivot - M * pivot + d;
    return m;
}

Affine34d translation(const Vector3d& d) {
    return about(Vector3d::Zero(), Eigen::Matrix3d::Identity(), d);
}

Eigen::Matrix3d rotation(const Vector3d& axis, double radians) {
    if (!(axis.norm() > 1e-12) || !std::isfinite(radians))
        return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix();
}

//! Scale by k: uniform (axis < 0), along `a`, or in the plane normal to `a`.
Eigen::Matrix3d scaling(double k, int axis, bool plane, const Vector3d& a) {
    if (axis < 0)
        return k * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d aa = a * a.transpose();
    if (plane)
        return k * Eigen::Matrix3d::Identity() + (1 - k) * aa;
    return Eigen::Matrix3d::Identity() + (k - 1) * aa;
}

//! Parameter t of the point pivot + t·a of the axis line nearest the ray through `pixel`;
//! nothing when the line is seen end on.
std::optional<double> along_axis(const Camera& camera, const Vector3d& pivot, const Vector3d& a,
                                 const Eigen::Vector2d& pixel) {
    const Ray ray = camera.ray_through_pixel(pixel.x(), pixel.y());
    const Vector3d u = ray.direction;
    const Vector3d w0 = pivot - ray.origin;
    const double b = a.dot(u), c = u.dot(u), d = a.dot(w0), e = u.dot(w0);
    const double denom = a.dot(a) * c - b * b;
    if (!(std::abs(denom) > 1e-9 * c))
        return std::nullopt;
    return (b * e - c * d) / denom;
}

//! Where the ray through `pixel` meets the plane through `pivot` normal to `n`.
std::optional<Vector3d> on_plane(const Camera& camera, const Vector3d& pivot, const Vector3d& n,
                                 const Eigen::Vector2d& pixel) {
    const Ray ray = camera.ray_through_pixel(pixel.x(), pixel.y());
    const double un = ray.direction.dot(n);
    if (!(std::abs(un) > 1e-6 * ray.direction.norm()))
        return std::nullopt;
    return ray.at((pivot - ray.origin).dot(n) / un);
}

//! The rotation of an affine map's linear part (its polar factor).
Eigen::Matrix3d rotation_of(const Affine34d& m) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m.leftCols<3>(),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
    if (R.determinant() < 0) {
        Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
        D(2, 2) = -1;
        R = svd.matrixU() * D * svd.matrixV().transpose();
    }
    return R;
}

//! The rotation axis of a drag: locked, or the view axis toward the viewer.
Vector3d rotation_axis(const Camera& camera, const GizmoDrag& drag) {
    return drag.axis >= 0 ? gizmo_axis(drag, drag.axis) : Vector3d(-camera.forward());
}

}  // namespace

Vector3d gizmo_axis(const GizmoDrag& drag, int k) {
    const Vector3d e = Vector3d::Unit(k);
    return drag.local ? Vector3d(rotation_of(drag.start) * e) : e;
}

Affine34d gizmo_delta(const Camera& camera, const GizmoDrag& drag, const Eigen::Vector2d& cursor) {
    const Vector3d& P = drag.pivot;
    const Eigen::Vector2d& from = drag.start_cursor;
    const Affine34d identity = Affine34d::Identity();
    switch (drag.mode) {
        case GizmoMode::None:
            return identity;
        case GizmoMode::Translate: {
            if (drag.axis < 0) {
                return translation(point_on_view_plane(camera, P, cursor.x(), cursor.y()) -
                                   point_on_view_plane(camera, P, from.x(), from.y()));
            }
            const Vector3d a = gizmo_axis(drag, drag.axis);
            if (drag.plane) {
                const auto p0 = on_plane(camera, P, a, from), p1 = on_plane(camera, P, a, cursor);
                return p0 && p1 ? translation(*p1 - *p0) : identity;
            }
            const auto t0 = along_axis(camera, P, a, from), t1 = along_axis(camera, P, a, cursor);
            return t0 && t1 ? translation((*t1 - *t0) * a) : identity;
        }
        case GizmoMode::Rotate: {
            if (drag.trackball) {
                const Eigen::Vector2d d = cursor - from;
                const double angle = M_PI * d.norm() / std::max(1, camera.height());
                const Vector3d axis = camera.up() * d.x() + camera.right() * d.y();
                return about(P, rotation(axis, angle), Vector3d::Zero());
            }
            const Eigen::Vector2d c = camera.project(P).head<2>();
            const Eigen::Vector2d v0 = from - c, v1 = cursor - c;
            if (!(v0.norm() >= 1.0 && v1.norm() >= 1.0))
                return identity;
            // Screen angle, y down: positive turns clockwise as seen.
            const double theta =
                std::atan2(v0.x() * v1.y() - v0.y() * v1.x(), v0.x() * v1.x() + v0.y() * v1.y());
            // Counter-clockwise as seen is a positive turn about an axis toward the viewer.
            const Vector3d axis = rotation_axis(camera, drag);
            const double toward = axis.dot(-camera.forward());
            return about(P, rotation(axis, toward >= 0 ? -theta : theta), Vector3d::Zero());
        }
        case GizmoMode::Scale: {
            const Eigen::Vector2d c = camera.project(P).head<2>();
            const double r0 = (from - c).norm(), r1 = (cursor - c).norm();
            if (!(r0 >= 1.0))
                return identity;
            const Vector3d a = drag.axis >= 0 ? gizmo_axis(drag, drag.axis) : Vector3d::UnitX();
            return about(P, scaling(r1 / r0, drag.axis, drag.plane, a), Vector3d::Zero());
        }
    }
    return identity;
}

Affine34d gizmo_typed_delta(const Camera& camera, const GizmoDrag& drag, double value) {
    const Vector3d& P = drag.pivot;
    const Vector3d a = gizmo_axis(drag, drag.axis >= 0 ? drag.axis : 0);
    switch (drag.mode) {
        case GizmoMode::None:
            break;
        case GizmoMode::Translate:
            return translation(value * a);
        case GizmoMode::Rotate:
            return about(P, rotation(rotation_axis(camera, drag), value * M_PI / 180.0),
                         Vector3d::Zero());
        case GizmoMode::Scale:
            if (value == 0)
                break;  // a zero scale is refused by transform_group: no preview of one either
            return about(P, scaling(value, drag.axis, drag.plane, a), Vector3d::Zero());
    }
    return Affine34d::Identity();
}

std::optional<double> parse_typed(const std::string& typed) {
    if (typed.empty() || typed == "-" || typed == "." || typed == "-.")
        return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(typed.c_str(), &end);
    if (end == typed.c_str() || !std::isfinite(v))
        return std::nullopt;
    return v;
}

Affine34d gizmo_result(const Camera& camera, const GizmoDrag& drag) {
    const std::optional<double> typed = parse_typed(drag.typed);
    const Affine34d delta =
        typed ? gizmo_typed_delta(camera, drag, *typed) : gizmo_delta(camera, drag, drag.cursor);
    return chain_affine(drag.start, delta);
}

Vector3d group_pivot(const EditorView& view, const Group& group, const Vector3d& offset) {
    return apply_affine(group.affine, group_rest_centroid(group, view.editor.rest().positions())) +
           offset;
}

}  // namespace lapedit::ui
