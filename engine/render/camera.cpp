#include "engine/render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

namespace {

double radians(double degrees) {
    return degrees * std::numbers::pi / 180.0;
}

Eigen::Quaterniond axis_angle(double angle, const Eigen::Vector3d& axis) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

// Room for handles dragged out of the fitted sphere before anything is clipped.
constexpr double kDepthRoom = 3.0;
constexpr double kFitMargin = 1.05;

}  // namespace

Eigen::Vector2d window_to_framebuffer(const Eigen::Vector2d& cursor,
                                      const Eigen::Vector2i& window_size,
                                      const Eigen::Vector2i& framebuffer_size) {
    const double sx =
        window_size.x() > 0 ? static_cast<double>(framebuffer_size.x()) / window_size.x() : 1.0;
    const double sy =
        window_size.y() > 0 ? static_cast<double>(framebuffer_size.y()) / window_size.y() : 1.0;
    return {cursor.x() * sx, cursor.y() * sy};
}

void Camera::set_viewport(int width, int height) {
    width_ = std::max(1, width);
    height_ = std::max(1, height);
}

void Camera::set_pose(const CameraPose& pose) {
    if (!(pose.distance > 0.0) || !std::isfinite(pose.distance))
        throw InvalidInputException("Camera::set_pose: distance must be positive, got " +
                                    std::to_string(pose.distance));
    if (!(pose.fov_y_degrees > 0.0 && pose.fov_y_degrees < 180.0))
        throw InvalidInputException("Camera::set_pose: fov_y_degrees must be in (0, 180), got " +
                                    std::to_string(pose.fov_y_degrees));
    if (!pose.target.allFinite() || !pose.orientation.coeffs().allFinite() ||
        pose.orientation.norm() == 0.0)
        throw InvalidInputException("Camera::set_pose: target or orientation is not finite");
    pose_ = pose;
    pose_.orientation.normalize();
}

void Camera::fit_to_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    if (!lo.allFinite() || !hi.allFinite() || (hi - lo).minCoeff() < 0.0)
        throw InvalidInputException("Camera::fit_to_box: box is empty or not finite");
    fit_to_sphere(0.5 * (lo + hi), 0.5 * (hi - lo).norm());
}

void Camera::fit_to_points(const MatrixXd& V) {
    if (V.rows() == 0 || V.cols() != 3 || !V.allFinite())
        throw InvalidInputException("Camera::fit_to_points: need #V by 3 finite points, got " +
                                    std::to_string(V.rows()) + " by " + std::to_string(V.cols()));
    const Eigen::Vector3d center =
        0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff()).transpose();
    const double radius = (V.rowwise() - center.transpose()).rowwise().norm().maxCoeff();
    fit_to_sphere(center, radius);
}

void Camera::fit_to_sphere(const Eigen::Vector3d& center, double radius) {
    if (!center.allFinite() || !std::isfinite(radius) || radius < 0.0)
        throw InvalidInputException("Camera::fit_to_sphere: centre or radius is not finite");
    scene_center_ = center;
    scene_radius_ = radius;
    if (!(scene_radius_ > 0.0))
        scene_radius_ = 1.0;  // a single point: any scale will do
    pose_.target = scene_center_;
    // A 5% margin, so the silhouette does not touch the frame.
    const double r = kFitMargin * scene_radius_;
    const double half_fov_y = 0.5 * radians(pose_.fov_y_degrees);
    const double tan_y = std::tan(half_fov_y);
    const double tan_min = tan_y * std::min(1.0, aspect());
    if (pose_.projection == Projection::Perspective) {
        // The sphere is inside the frustum when its centre is r / sin(half angle) away.
        const double half_min = std::atan(tan_min);
        pose_.distance = r / std::sin(half_min);
    } else {
        pose_.distance = r / tan_min;
    }
    home_ = pose_;
}

void Camera::set_preset(ViewPreset preset) {
    using Eigen::Vector3d;
    const double half_pi = 0.5 * std::numbers::pi;
    switch (preset) {
        case ViewPreset::Front:
            pose_.orientation = Eigen::Quaterniond::Identity();
            break;
        case ViewPreset::Back:
            pose_.orientation = axis_angle(std::numbers::pi, Vector3d::UnitY());
            break;
        case ViewPreset::Right:
            pose_.orientation = axis_angle(half_pi, Vector3d::UnitY());
            break;
        case ViewPreset::Left:
            pose_.orientation = axis_angle(-half_pi, Vector3d::UnitY());
            break;
        case ViewPreset::Top:
            pose_.orientation = axis_angle(-half_pi, Vector3d::UnitX());
            break;
        case ViewPreset::Bottom:
            pose_.orientation = axis_angle(half_pi, Vector3d::UnitX());
            break;
    }
}

void Camera::orbit(double dx, double dy) {
    const double per_pixel = std::numbers::pi / height_;
    const Eigen::Quaterniond yaw = axis_angle(-dx * per_pixel, Eigen::Vector3d::UnitY());
    const Eigen::Quaterniond pitch = axis_angle(-dy * per_pixel, Eigen::Vector3d::UnitX());
    // Yaw in world space (left of q), pitch in camera space (right of q).
    pose_.orientation = (yaw * pose_.orientation * pitch).normalized();
}

void Camera::trackball(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    const double s = std::min(width_, height_);
    auto on_sphere = [&](const Eigen::Vector2d& p) {
        Eigen::Vector3d v((2.0 * p.x() - width_) / s, (height_ - 2.0 * p.y()) / s, 0.0);
        const double r2 = v.head<2>().squaredNorm();
        if (r2 <= 1.0)
            v.z() = std::sqrt(1.0 - r2);
        else
            v.normalize();
        return v;
    };
    const Eigen::Vector3d a = on_sphere(from), b = on_sphere(to);
    if ((a - b).squaredNorm() == 0.0)
        return;
    // The scene turns from a to b in camera space, so the camera turns the other way.
    const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(a, b);
    pose_.orientation = (pose_.orientation * turn.inverse()).normalized();
}

void Camera::pan(double dx, double dy) {
    const double s = pixel_size_at_target();
    pose_.target += (-dx * s) * right() + (dy * s) * up();
}

void Camera::zoom(double factor) {
    if (!(factor > 0.0) || !std::isfinite(factor))
        return;
    pose_.distance *= factor;
}

void Camera::zoom_to_cursor(double x, double y, double factor) {
    const Ray ray = ray_through_pixel(x, y);
    // Intersect with the plane through the target facing the camera.
    const double along = ray.direction.dot(forward());
    const double t = (pose_.target - ray.origin).dot(forward()) / along;
    zoom_about(ray.at(t), factor);
}

void Camera::zoom_about(const Eigen::Vector3d& point, double factor) {
    if (!(factor > 0.0) || !std::isfinite(factor) || !point.allFinite())
        return;
    pose_.target = point + factor * (pose_.target - point);
    pose_.distance *= factor;
}

Eigen::Vector3d Camera::eye() const {
    return pose_.target - pose_.distance * forward();
}

Eigen::Matrix4d Camera::view_matrix() const {
    const Eigen::Matrix3d r = pose_.orientation.toRotationMatrix().transpose();
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = r;
    m.topRightCorner<3, 1>() = -r * eye();
    return m;
}

Camera Camera::in_frame(const Eigen::Vector3d& centre, double scale) const {
    Camera c = *this;
    for (CameraPose* pose : {&c.pose_, &c.home_}) {
        pose->target = (pose->target - centre) / scale;
        pose->distance /= scale;
    }
    c.scene_center_ = (scene_center_ - centre) / scale;
    c.scene_radius_ = scene_radius_ / scale;
    return c;
}

double Camera::near_plane() const {
    const double d = (eye() - scene_center_).norm();
    const double room = kDepthRoom * scene_radius_;
    if (pose_.projection == Projection::Orthographic)
        return d - room;  // may be negative: an orthographic volume can reach behind the eye
    return std::max(1e-3 * (d + room), d - room);
}

double Camera::far_plane() const {
    return (eye() - scene_center_).norm() + kDepthRoom * scene_radius_;
}

double Camera::half_height_at(double depth) const {
    return depth * std::tan(0.5 * radians(pose_.fov_y_degrees));
}

double Camera::pixel_size_at_target() const {
    return 2.0 * half_height_at(pose_.distance) / height_;
}

Eigen::Matrix4d Camera::projection_matrix() const {
    const double n = near_plane(), f = far_plane();
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    if (pose_.projection == Projection::Perspective) {
        const double cot = 1.0 / std::tan(0.5 * radians(pose_.fov_y_degrees));
        p(0, 0) = cot / aspect();
        p(1, 1) = cot;
        p(2, 2) = -(f + n) / (f - n);
        p(2, 3) = -2.0 * f * n / (f - n);
        p(3, 2) = -1.0;
    } else {
        const double hh = half_height_at(pose_.distance), hw = hh * aspect();
        p(0, 0) = 1.0 / hw;
        p(1, 1) = 1.0 / hh;
        p(2, 2) = -2.0 / (f - n);
        p(2, 3) = -(f + n) / (f - n);
        p(3, 3) = 1.0;
    }
    return p;
}

Ray Camera::ray_through_pixel(double x, double y) const {
    const double ndc_x = 2.0 * x / width_ - 1.0;
    const double ndc_y = 1.0 - 2.0 * y / height_;
    Ray ray;
    if (pose_.projection == Projection::Perspective) {
        const double t = std::tan(0.5 * radians(pose_.fov_y_degrees));
        const Eigen::Vector3d local(ndc_x * t * aspect(), ndc_y * t, -1.0);
        ray.origin = eye();
        ray.direction = (pose_.orientation * local).normalized();
    } else {
        const double hh = half_height_at(pose_.distance), hw = hh * aspect();
        ray.origin = eye() + (ndc_x * hw) * right() + (ndc_y * hh) * up();
        ray.direction = forward();
    }
    return ray;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& point) const {
    const Eigen::Vector4d clip = projection_matrix() * view_matrix() * point.homogeneous();
    const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
    return {(ndc.x() + 1.0) * 0.5 * width_, (1.0 - ndc.y()) * 0.5 * height_, (ndc.z() + 1.0) * 0.5};
}

Camera make_uv_camera(const MatrixXd& uv, int width, int height) {
    Camera camera;
    camera.set_viewport(width, height);
    camera.set_projection(Projection::Orthographic);
    Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(1.0, 1.0, 0.0);
    if (uv.rows() > 0 && uv.cols() >= 2 && uv.leftCols(2).allFinite()) {
        lo.head<2>() = uv.leftCols(2).colwise().minCoeff().transpose();
        hi.head<2>() = uv.leftCols(2).colwise().maxCoeff().transpose();
    }
    // Fit the rectangle itself, not its bounding sphere: the uv plane faces the camera.
    const Eigen::Vector3d center = 0.5 * (lo + hi);
    const double half_w = 0.5 * (hi.x() - lo.x()), half_h = 0.5 * (hi.y() - lo.y());
    camera.fit_to_box(lo, hi);
    CameraPose pose = camera.pose();
    pose.target = center;
    const double tan_half = std::tan(0.5 * radians(pose.fov_y_degrees));
    double half_height = std::max(half_h, half_w / camera.aspect());
    if (!(half_height > 0.0))
        half_height = 0.5;
    pose.distance = 1.05 * half_height / tan_half;
    camera.set_pose(pose);
    return camera;
}

}  // namespace lapedit
