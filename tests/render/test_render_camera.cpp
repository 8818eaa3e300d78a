// Camera maths against analytic answers: a fitted sphere lies inside the frustum, the centre
// ray meets the target, pan and zoom-to-cursor keep the point under the cursor in place.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/render/camera.h"

namespace lapedit {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double distance_to_ray(const Ray& ray, const Vector3d& p) {
    const Vector3d d = ray.direction.normalized();
    const Vector3d w = p - ray.origin;
    return (w - w.dot(d) * d).norm();
}

// Points on a sphere, roughly uniform (Fibonacci lattice).
std::vector<Vector3d> sphere_points(const Vector3d& c, double r, int n) {
    std::vector<Vector3d> points;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / n;
        const double rr = std::sqrt(1.0 - y * y);
        points.push_back(c + r * Vector3d(rr * std::cos(golden * i), y, rr * std::sin(golden * i)));
    }
    return points;
}

Camera moved_camera(Projection projection) {
    Camera camera;
    camera.set_viewport(640, 360);
    camera.set_projection(projection);
    camera.fit_to_box(Vector3d(-1, -2, 0), Vector3d(3, 1, 2));
    camera.orbit(57, -31);
    camera.pan(13, 22);
    camera.zoom(0.8);
    return camera;
}

TEST(Camera, fit_to_box_contains_the_bounding_sphere) {
    const Vector3d lo(-1.0, 2.0, -3.0), hi(4.0, 3.0, 1.0);
    const Vector3d center = 0.5 * (lo + hi);
    const double radius = 0.5 * (hi - lo).norm();
    for (Projection projection : {Projection::Perspective, Projection::Orthographic})
        for (auto [w, h] : {std::pair{800, 600}, std::pair{300, 900}, std::pair{1000, 100}}) {
            Camera camera;
            camera.set_viewport(w, h);
            camera.set_projection(projection);
            camera.orbit(120, 45);  // an oblique view: fit must not depend on the axes
            camera.fit_to_box(lo, hi);

            // Analytic frustum test (perspective): the angle between the view axis and the
            // direction to the sphere's silhouette must not exceed the half field of view.
            double max_x = 0.0, max_y = 0.0;
            for (const Vector3d& p : sphere_points(center, radius, 2000)) {
                const Vector3d q = camera.project(p);
                EXPECT_GE(q.x(), -1e-6);
                EXPECT_LE(q.x(), w + 1e-6);
                EXPECT_GE(q.y(), -1e-6);
                EXPECT_LE(q.y(), h + 1e-6);
                EXPECT_GT(q.z(), 0.0);  // between the near and far planes
                EXPECT_LT(q.z(), 1.0);
                max_x = std::max(max_x, std::abs(q.x() - 0.5 * w) / (0.5 * w));
                max_y = std::max(max_y, std::abs(q.y() - 0.5 * h) / (0.5 * h));
            }
            // Tight along the limiting axis: the sphere touches the frame there.
            EXPECT_GT(std::max(max_x, max_y), 0.9) << w << "x" << h;
        }
}

TEST(Camera, fit_to_points_keeps_every_point_in_view_and_is_tight) {
    MatrixXd V(400, 3);
    for (int i = 0; i < V.rows(); ++i) {
        const double a = 0.1 * i, b = 0.37 * i;
        V.row(i) << 2.0 + std::cos(a) * std::sin(b), -1.0 + std::sin(a) * std::sin(b), std::cos(b);
    }
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        Camera camera;
        camera.set_viewport(500, 300);
        camera.set_projection(projection);
        camera.orbit(33, 12);
        camera.fit_to_points(V);
        double extent = 0.0;
        for (int i = 0; i < V.rows(); ++i) {
            const Vector3d q = camera.project(V.row(i).transpose());
            EXPECT_GE(q.x(), 0.0);
            EXPECT_LE(q.x(), 500.0);
            EXPECT_GE(q.y(), 0.0);
            EXPECT_LE(q.y(), 300.0);
            extent = std::max(
                {extent, std::abs(q.x() - 250.0) / 250.0, std::abs(q.y() - 150.0) / 150.0});
        }
        EXPECT_GT(extent, 0.7);  // the box's sphere would leave more room
        Camera loose = camera;
        loose.fit_to_box(V.colwise().minCoeff().transpose(), V.colwise().maxCoeff().transpose());
        EXPECT_LT(camera.pose().distance, loose.pose().distance);
    }
    EXPECT_THROW(Camera().fit_to_points(MatrixXd(0, 3)), InvalidInputException);
}

TEST(Camera, perspective_fit_distance_is_radius_over_sine_of_half_fov) {
    Camera camera;
    camera.set_viewport(400, 400);
    camera.fit_to_box(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
    const double half_fov = 0.5 * 45.0 * std::numbers::pi / 180.0;
    EXPECT_NEAR(camera.pose().distance, 1.05 * std::sqrt(3.0) / std::sin(half_fov), 1e-12);
    EXPECT_NEAR((camera.pose().target).norm(), 0.0, 1e-15);
}

TEST(Camera, ray_through_the_centre_pixel_passes_through_the_target) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        const Camera camera = moved_camera(projection);
        const Ray ray = camera.ray_through_pixel(320.0, 180.0);
        EXPECT_LT(distance_to_ray(ray, camera.pose().target), 1e-9);
        EXPECT_NEAR(ray.direction.norm(), 1.0, 1e-12);
        EXPECT_GT((camera.pose().target - ray.origin).dot(ray.direction), 0.0);
    }
}

TEST(Camera, ray_and_projection_agree) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        const Camera camera = moved_camera(projection);
        for (const Vector2d& pixel :
             {Vector2d(0.5, 0.5), Vector2d(639.5, 10.25), Vector2d(100, 300)}) {
            const Ray ray = camera.ray_through_pixel(pixel.x(), pixel.y());
            for (double t : {0.5, 2.0, 5.0}) {
                const Vector3d q = camera.project(ray.at(t));
                EXPECT_NEAR(q.x(), pixel.x(), 1e-7);
                EXPECT_NEAR(q.y(), pixel.y(), 1e-7);
            }
        }
    }
}

TEST(Camera, view_matrix_puts_the_eye_at_the_origin_looking_down_minus_z) {
    const Camera camera = moved_camera(Projection::Perspective);
    const Eigen::Matrix4d view = camera.view_matrix();
    EXPECT_LT((view * camera.eye().homogeneous()).head<3>().norm(), 1e-12);
    const Vector3d t = (view * camera.pose().target.homogeneous()).head<3>();
    EXPECT_NEAR(t.x(), 0.0, 1e-12);
    EXPECT_NEAR(t.y(), 0.0, 1e-12);
    EXPECT_NEAR(t.z(), -camera.pose().distance, 1e-12);
}

TEST(Camera, zoom_to_cursor_keeps_the_point_under_the_cursor) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        Camera camera = moved_camera(projection);
        const double x = 500.25, y = 77.5;
        // Analytic: the point of the target plane under the cursor.
        const Ray ray = camera.ray_through_pixel(x, y);
        const Vector3d n = camera.forward();
        const double t = (camera.pose().target - ray.origin).dot(n) / ray.direction.dot(n);
        const Vector3d p = ray.at(t);
        const double distance = camera.pose().distance;
        const Vector3d target = camera.pose().target;

        camera.zoom_to_cursor(x, y, 0.5);
        const Vector3d q = camera.project(p);
        EXPECT_NEAR(q.x(), x, 1e-7);
        EXPECT_NEAR(q.y(), y, 1e-7);
        EXPECT_NEAR(camera.pose().distance, 0.5 * distance, 1e-12);
        // A homothety about p: the target moved half way towards it.
        EXPECT_LT((camera.pose().target - (p + 0.5 * (target - p))).norm(), 1e-12);
    }
}

TEST(Camera, zoom_about_a_surface_point_keeps_its_pixel) {
    Camera camera = moved_camera(Projection::Perspective);
    const Vector3d p(0.3, -0.2, 1.1);  // any point in front of the camera
    const Vector3d before = camera.project(p);
    camera.zoom_about(p, 0.3);
    const Vector3d after = camera.project(p);
    EXPECT_NEAR(after.x(), before.x(), 1e-7);
    EXPECT_NEAR(after.y(), before.y(), 1e-7);
}

TEST(Camera, pan_moves_target_plane_points_with_the_cursor) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        Camera camera = moved_camera(projection);
        const Ray ray = camera.ray_through_pixel(200.0, 100.0);
        const Vector3d p = ray.at(camera.pose().distance / ray.direction.dot(camera.forward()));
        camera.pan(35.0, -12.0);
        const Vector3d q = camera.project(p);
        EXPECT_NEAR(q.x(), 235.0, 1e-7);
        EXPECT_NEAR(q.y(), 88.0, 1e-7);
    }
}

TEST(Camera, orbit_keeps_target_and_distance) {
    Camera camera = moved_camera(Projection::Perspective);
    const CameraPose before = camera.pose();
    camera.orbit(80, 40);
    EXPECT_LT((camera.pose().target - before.target).norm(), 1e-15);
    EXPECT_NEAR((camera.eye() - camera.pose().target).norm(), before.distance, 1e-12);
    // Half a turn: dragging across the viewport height turns by pi about world up.
    Camera level;
    level.set_viewport(400, 300);
    level.fit_to_box(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
    const Vector3d eye0 = level.eye();
    level.orbit(300, 0);
    EXPECT_LT((level.eye() - Vector3d(-eye0.x(), eye0.y(), -eye0.z())).norm(), 1e-9);
}

TEST(Camera, trackball_drag_to_the_right_turns_the_scene_right) {
    Camera camera;
    camera.set_viewport(400, 400);
    camera.fit_to_box(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
    const CameraPose before = camera.pose();
    camera.trackball(Vector2d(200, 200), Vector2d(200, 200));
    EXPECT_TRUE(camera.pose().orientation.isApprox(before.orientation));
    camera.trackball(Vector2d(200, 200), Vector2d(260, 200));
    // The front of the scene moved right, so the eye went left (towards -x) about world y.
    EXPECT_LT(camera.eye().x(), -0.1);
    EXPECT_NEAR(camera.eye().y(), 0.0, 1e-9);
    EXPECT_NEAR(camera.eye().norm(), before.distance, 1e-9);
    // The sphere point under the cursor follows it: for the centre start, the angle turned
    // is asin of the normalized cursor offset.
    const double angle = std::asin(60.0 / 200.0);
    EXPECT_NEAR(std::atan2(-camera.eye().x(), camera.eye().z()), angle, 1e-9);
}

TEST(Camera, presets_put_the_eye_on_the_axes) {
    Camera camera;
    camera.set_viewport(300, 300);
    camera.fit_to_box(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
    const double d = camera.pose().distance;
    struct Case {
        ViewPreset preset;
        Vector3d eye, up;
    };
    for (const Case& c : {Case{ViewPreset::Front, {0, 0, 1}, {0, 1, 0}},
                          Case{ViewPreset::Back, {0, 0, -1}, {0, 1, 0}},
                          Case{ViewPreset::Right, {1, 0, 0}, {0, 1, 0}},
                          Case{ViewPreset::Left, {-1, 0, 0}, {0, 1, 0}},
                          Case{ViewPreset::Top, {0, 1, 0}, {0, 0, -1}},
                          Case{ViewPreset::Bottom, {0, -1, 0}, {0, 0, 1}}}) {
        camera.set_preset(c.preset);
        EXPECT_LT((camera.eye() - d * c.eye).norm(), 1e-9);
        EXPECT_LT((camera.up() - c.up).norm(), 1e-9);
    }
}

TEST(Camera, reset_returns_to_the_fitted_view) {
    Camera camera;
    camera.fit_to_box(Vector3d(0, 0, 0), Vector3d(1, 2, 3));
    const CameraPose home = camera.pose();
    camera.orbit(40, 10);
    camera.pan(5, 5);
    camera.zoom(0.1);
    camera.reset();
    EXPECT_LT((camera.pose().target - home.target).norm(), 1e-15);
    EXPECT_EQ(camera.pose().distance, home.distance);
    EXPECT_TRUE(camera.pose().orientation.isApprox(home.orientation));
}

TEST(Camera, hidpi_cursor_maps_to_framebuffer_pixels) {
    // A 640x400 window with a 1280x800 framebuffer (content scale 2).
    const Vector2d fb = window_to_framebuffer(Vector2d(320, 200), {640, 400}, {1280, 800});
    EXPECT_EQ(fb, Vector2d(640, 400));
    Camera camera;
    camera.set_viewport(1280, 800);
    camera.fit_to_box(Vector3d(-1, -1, -1), Vector3d(1, 1, 1));
    EXPECT_LT(distance_to_ray(camera.ray_through_pixel(fb.x(), fb.y()), camera.pose().target),
              1e-12);
    const Vector2d corner = window_to_framebuffer(Vector2d(640, 400), {640, 400}, {1280, 800});
    const Vector3d q = camera.project(camera.ray_through_pixel(corner.x(), corner.y()).at(3.0));
    EXPECT_NEAR(q.x(), 1280.0, 1e-7);
    EXPECT_NEAR(q.y(), 800.0, 1e-7);
}

TEST(Camera, uv_camera_frames_the_uv_rectangle) {
    MatrixXd uv(4, 2);
    uv << 0.0, 0.0, 2.0, 0.0, 2.0, 1.0, 0.0, 1.0;
    const Camera camera = make_uv_camera(uv, 400, 400);
    EXPECT_EQ(camera.pose().projection, Projection::Orthographic);
    double min_x = 1e9, max_x = -1e9;
    for (int i = 0; i < 4; ++i) {
        const Vector3d q = camera.project(Vector3d(uv(i, 0), uv(i, 1), 0.0));
        EXPECT_GT(q.x(), 0.0);
        EXPECT_LT(q.x(), 400.0);
        EXPECT_GT(q.y(), 0.0);
        EXPECT_LT(q.y(), 400.0);
        EXPECT_GT(q.z(), 0.0);
        EXPECT_LT(q.z(), 1.0);
        min_x = std::min(min_x, q.x());
        max_x = std::max(max_x, q.x());
    }
    EXPECT_GT(max_x - min_x, 0.9 * 400.0);  // the long side fills the view (5% margins)
    // v grows upwards on screen.
    EXPECT_LT(camera.project(Vector3d(0, 1, 0)).y(), camera.project(Vector3d(0, 0, 0)).y());
}

TEST(Camera, bad_pose_is_rejected_and_nothing_changes) {
    Camera camera;
    const CameraPose before = camera.pose();
    CameraPose bad = before;
    bad.distance = -1.0;
    EXPECT_THROW(camera.set_pose(bad), InvalidInputException);
    bad = before;
    bad.fov_y_degrees = 0.0;
    EXPECT_THROW(camera.set_pose(bad), InvalidInputException);
    EXPECT_EQ(camera.pose().distance, before.distance);
    EXPECT_THROW(camera.fit_to_box(Vector3d(1, 1, 1), Vector3d(0, 0, 0)), InvalidInputException);
}

}  // namespace
}  // namespace lapedit
