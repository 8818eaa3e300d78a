#pragma once

//! \file The view camera: orbit/trackball, pan, zoom to cursor, fit, presets, matrices and rays.
//! Pure maths over Eigen (no GL), so it is unit-tested without a context.
//!
//! Pixel convention: coordinates are framebuffer pixels, origin at the top-left corner, y
//! down (the mouse convention), continuous: pixel (i, j) covers [i, i+1) x [j, j+1) and its
//! centre is (i + 0.5, j + 0.5). On a HiDPI screen the cursor arrives in window units; map it
//! with window_to_framebuffer() first.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/geometry/core/types.h"
#include "engine/render/ray.h"

namespace lapedit {

enum class Projection { Perspective, Orthographic };

//! Axis-aligned views; "Front" looks down -z with +y up (the camera sits on +z).
enum class ViewPreset { Front, Back, Left, Right, Top, Bottom };

//! Everything that defines a view, as plain data (sessions save and restore it).
struct CameraPose {
    //! The orbit centre; it projects to the centre of the viewport.
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    //! Camera-to-world rotation; the camera looks along its -z axis with +y up.
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    //! Eye to target distance (> 0). In orthographic mode it sets the scale as well: the
    //! viewport's half height is distance·tan(fov_y / 2), so switching modes keeps the size.
    double distance = 3.0;
    double fov_y_degrees = 45.0;
    Projection projection = Projection::Perspective;
};

//! A cursor position in window units to framebuffer pixels (they differ on HiDPI screens).
Eigen::Vector2d window_to_framebuffer(const Eigen::Vector2d& cursor,
                                      const Eigen::Vector2i& window_size,
                                      const Eigen::Vector2i& framebuffer_size);

class Camera {
public:
    Camera() = default;

    //! Viewport size in framebuffer pixels (both >= 1; smaller values are clamped to 1).
    void set_viewport(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    double aspect() const { return static_cast<double>(width_) / height_; }

    const CameraPose& pose() const { return pose_; }
    //! \throw InvalidInputException if distance or fov is not positive and finite.
    void set_pose(const CameraPose& pose);
    void set_projection(Projection projection) { pose_.projection = projection; }

    //! Centres the box and backs off until its bounding sphere, plus a 5% margin, fits the
    //! viewport (both axes),
    //! keeping the orientation; also sets the depth range and remembers this as the home view.
    void fit_to_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
    //! As fit_to_box for the sphere around the centre of the points' bounding box that holds
    //! them all (tighter than the box's sphere: a unit sphere fills the frame). V  #V by 3.
    void fit_to_points(const MatrixXd& V);
    //! As fit_to_box for a sphere; a radius of 0 is treated as 1.
    void fit_to_sphere(const Eigen::Vector3d& center, double radius);
    //! Back to the view of the last fit_to_box (or the default pose).
    void reset() { pose_ = home_; }
    //! Orientation of a preset; target and distance are kept.
    void set_preset(ViewPreset preset);

    //! Turntable orbit for a cursor motion in pixels: dx turns about the world +y axis, dy about
    //! the camera's right axis. A drag across the viewport height turns by 180 degrees.
    void orbit(double dx, double dy);
    //! Arcball (Shoemake) from one cursor position to another: the point under the cursor on
    //! the virtual sphere follows it.
    void trackball(const Eigen::Vector2d& from, const Eigen::Vector2d& to);
    //! Moves the view so that points in the target plane follow the cursor motion exactly.
    void pan(double dx, double dy);
    //! Distance times `factor` (< 1 moves closer), about the target. Factor must be > 0.
    void zoom(double factor);
    //! Zooms by `factor` about the point of the target plane under pixel (x, y): that point
    //! stays under the cursor.
    void zoom_to_cursor(double x, double y, double factor);
    //! Zooms by `factor` about `point` (for instance a picked surface point): a homothety of
    //! eye and target, so `point` keeps its pixel.
    void zoom_about(const Eigen::Vector3d& point, double factor);

    Eigen::Vector3d eye() const;
    Eigen::Vector3d forward() const { return pose_.orientation * -Eigen::Vector3d::UnitZ(); }
    Eigen::Vector3d up() const { return pose_.orientation * Eigen::Vector3d::UnitY(); }
    Eigen::Vector3d right() const { return pose_.orientation * Eigen::Vector3d::UnitX(); }

    //! World to camera (OpenGL convention: the camera looks along -z).
    Eigen::Matrix4d view_matrix() const;
    //! Camera to clip space (OpenGL convention, depth in [-1, 1]).
    Eigen::Matrix4d projection_matrix() const;
    //! Near and far clip distances, which cover the fitted scene with room for deformation.
    double near_plane() const;
    double far_plane() const;

    //! The ray from the eye (perspective) or the view plane (orthographic) through the point
    //! (x, y) in framebuffer pixels; direction unit length.
    Ray ray_through_pixel(double x, double y) const;
    //! World point to (x pixel, y pixel, window depth in [0, 1]).
    Eigen::Vector3d project(const Eigen::Vector3d& point) const;

    //! World units per pixel at the target's depth.
    double pixel_size_at_target() const;

    //! The same view of points given in a frame's coordinates q = (p − centre) / scale
    //! (engine/geometry/mesh/frame.h): its matrices take q where this camera's take p, so a mesh
    //! far from the origin or of an extreme size is drawn from frame coordinates, which fit in
    //! 32-bit floats. The identity frame gives this camera itself.
    Camera in_frame(const Eigen::Vector3d& centre, double scale) const;

private:
    double half_height_at(double depth) const;

    int width_ = 800;
    int height_ = 600;
    CameraPose pose_;
    CameraPose home_;
    // The fitted bounding sphere: the clip range is derived from it.
    Eigen::Vector3d scene_center_ = Eigen::Vector3d::Zero();
    double scene_radius_ = 1.0;
};

//! An orthographic front view of the uv rectangle (uv  #V by 2) with a 5% margin, for the 2D
//! parameterization view; the unit square when uv is empty.
Camera make_uv_camera(const MatrixXd& uv, int width, int height);

}  // namespace lapedit
