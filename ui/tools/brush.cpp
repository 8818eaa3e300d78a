// Brushes: the ROI brush (paint / erase the region of interest) and the function brush (paint
// values for the harmonic interpolation). One command per stroke, on release.
//
// Screen-space collection: every vertex whose projection falls under the brush and that is
// visible. Visibility is tested per vertex, by picking through the vertex's own pixel (see
// vertex_visible), not by comparing with the depth picked at the circle's centre: a circle
// that straddles a silhouette or a fold covers surfaces at very different depths, and a
// single depth with a tolerance either lets the far side through or drops the near side's own
// slope. The cost stays small: projections are computed once per stroke (the camera and the
// positions do not change while painting; the cache is rebuilt if they do), each frame scans
// them (a subtraction and a compare per vertex), and only vertices newly under the brush are
// picked, once each per stroke (a pick costs microseconds).
#include <algorithm>
#include <cmath>
#include <limits>

#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace detail {

void project_all(const Camera& camera, const MatrixXd& V, std::vector<double>& xy) {
    const Eigen::Matrix4d M = camera.projection_matrix() * camera.view_matrix();
    const double w = camera.width(), h = camera.height();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    xy.resize(2 * static_cast<size_t>(V.rows()));
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        const Eigen::Vector4d clip = M * Eigen::Vector4d(V(i, 0), V(i, 1), V(i, 2), 1.0);
        double x = nan, y = nan;
        if (clip.w() > 0.0 && std::abs(clip.z()) <= clip.w()) {
            x = (clip.x() / clip.w() + 1.0) * 0.5 * w;
            y = (1.0 - clip.y() / clip.w()) * 0.5 * h;
        }
        xy[2 * i] = x;
        xy[2 * i + 1] = y;
    }
}

//! Squared distance from q to the segment [a, b].
double segment_distance2(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + s * ab - q).squaredNorm();
}

bool visible_through(const EditorView& view, const Camera& camera, int v,
                     const Eigen::Vector2d& pixel) {
    if (!view.pick)
        return true;
    const std::optional<PickHit> hit = view.pick(pixel.x(), pixel.y());
    if (!hit)
        return true;  // nothing in front of it (a silhouette vertex the ray grazes)
    const MatrixXi& F = view.editor.rest().faces();
    if (hit->face >= 0 && hit->face < F.rows() &&
        (F(hit->face, 0) == v || F(hit->face, 1) == v || F(hit->face, 2) == v))
        return true;
    // Depths along the ray (t of pick need not be in the same units as this ray's).
    const Ray ray = camera.ray_through_pixel(pixel.x(), pixel.y());
    const double t_vertex = (row3(view.positions(), v) - ray.origin).dot(ray.direction);
    const double t_hit = (hit->point - ray.origin).dot(ray.direction);
    return t_hit >= t_vertex - 1e-4 * view.bbox_diagonal;
}

}  // namespace detail

namespace {

using detail::project_all;
using detail::segment_distance2;
using detail::visible_through;

constexpr std::uint8_t kUntested = 0, kCollected = 1, kHidden = 2;

//! Collects into `stroke` the untested vertices under the brush swept from a to b (hidden ones
//! too when `through`).
void collect_screen(const EditorView& view, const Camera& camera, const std::vector<double>& xy,
                    const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, bool through,
                    std::vector<std::uint8_t>& state, std::vector<int>& stroke) {
    const double r2 = radius * radius;
    const Eigen::Vector2d lo = a.cwiseMin(b).array() - radius;
    const Eigen::Vector2d hi = a.cwiseMax(b).array() + radius;
    const int n = static_cast<int>(state.size());
    for (int i = 0; i < n; ++i) {
        if (state[i] != kUntested)
            continue;
        const Eigen::Vector2d q(xy[2 * i], xy[2 * i + 1]);
        // NaN (clipped) fails these compares and is skipped.
        if (!(q.x() >= lo.x() && q.x() <= hi.x() && q.y() >= lo.y() && q.y() <= hi.y()))
            continue;
        if (segment_distance2(q, a, b) > r2)
            continue;
        if (through || visible_through(view, camera, i, q)) {
            state[i] = kCollected;
            stroke.push_back(i);
        } else {
            state[i] = kHidden;
        }
    }
}

bool same_pose(const CameraPose& a, const CameraPose& b) {
    return a.target == b.target && a.orientation.coeffs() == b.orientation.coeffs() &&
           a.distance == b.distance && a.fov_y_degrees == b.fov_y_degrees &&
           a.projection == b.projection;
}

}  // namespace

bool vertex_visible(const EditorView& view, const Camera& camera, int v) {
    const Vector3d q = camera.project(row3(view.positions(), v));
    return visible_through(view, camera, v, q.head<2>());
}

std::vector<int> screen_brush_vertices(const EditorView& view, const Camera& camera,
                                       const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                       double radius) {
    std::vector<double> xy;
    project_all(camera, view.positions(), xy);
    std::vector<std::uint8_t> state(view.positions().rows(), kUntested);
    std::vector<int> ids;
    collect_screen(view, camera, xy, from, to, radius, false, state, ids);
    std::sort(ids.begin(), ids.end());
    return ids;
}

namespace detail {

BrushSettings& brush_settings(ToolState& tools, Tool tool) {
    return tool == Tool::FunctionBrush ? tools.function_brush
           : tool == Tool::Region      ? tools.select_brush
                                       : tools.roi_brush;
}

const BrushSettings& brush_settings(const ToolState& tools, Tool tool) {
    return tool == Tool::FunctionBrush ? tools.function_brush
           : tool == Tool::Region      ? tools.select_brush
                                       : tools.roi_brush;
}

namespace {

//! Adds the vertices under the brush moved from the stroke's last position to `to`.
void stamp(const EditorView& view, UiState& ui, const Eigen::Vector2d& to) {
    ToolState& t = ui.tools;
    BrushStroke& s = t.brush;
    const BrushSettings& b = brush_settings(t, s.tool);
    const Eigen::Vector2d from(s.last_x, s.last_y);
    if (!b.geodesic) {
        const MatrixXd& V = view.positions();
        const CameraPose& pose = ui.camera.pose();
        if (s.projected.empty() || !same_pose(s.pose, pose) || s.width != ui.camera.width() ||
            s.height != ui.camera.height() || s.positions_key != V.data()) {
            // A zoom or a new solve result mid-stroke: project again, retest the hidden ones.
            project_all(ui.camera, V, s.projected);
            for (auto& st : s.state)
                st = st == kHidden ? kUntested : st;
            s.pose = pose;
            s.width = ui.camera.width();
            s.height = ui.camera.height();
            s.positions = view.editor.display_positions_shared();
            s.positions_key = V.data();
        }
        collect_screen(view, ui.camera, s.projected, from, to, b.radius_pixels * view.pixel_scale,
                       t.through, s.state, t.stroke);
        return;
    }
    if (!view.geodesic_disk)
        return;
    // Geodesic: a disk around the picked vertex, stamped along the path half a radius apart
    // (sampled every few pixels so a fast stroke leaves no gaps).
    const double radius = b.radius_geodesic * view.bbox_diagonal;
    const double step = 2.0 * view.pixel_scale;
    const int samples = 1 + static_cast<int>(std::ceil((to - from).norm() / step));
    for (int k = 0; k < samples; ++k) {
        const double u = samples > 1 ? static_cast<double>(k + 1) / samples : 1.0;
        const std::optional<PickHit> hit = pick_at(view, from + u * (to - from));
        if (!hit)
            continue;
        if (s.has_stamp && (hit->point - s.last_stamp).norm() < 0.5 * radius)
            continue;
        s.has_stamp = true;
        s.last_stamp = hit->point;
        for (const int v : view.geodesic_disk(hit->vertex, radius)) {
            if (v >= 0 && v < static_cast<int>(s.state.size()) && s.state[v] != kCollected) {
                s.state[v] = kCollected;
                t.stroke.push_back(v);
            }
        }
    }
}

}  // namespace

void begin_stroke(const EditorView& view, UiState& ui, int button, bool erase, const Pointer& p) {
    ToolState& t = ui.tools;
    BrushStroke& s = t.brush;
    s.active = true;
    s.tool = t.tool;
    s.erase = erase;
    s.button = button;
    s.state.assign(view.positions().rows(), kUntested);
    s.projected.clear();
    s.has_stamp = false;
    t.stroke.clear();
    // The press itself is a stamp (a click paints a disk).
    s.last_x = p.cursor.x();
    s.last_y = p.cursor.y();
    stamp(view, ui, p.cursor);
}

void continue_stroke(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p) {
    ToolState& t = ui.tools;
    BrushStroke& s = t.brush;
    if (p.valid && (p.cursor.x() != s.last_x || p.cursor.y() != s.last_y)) {
        stamp(view, ui, p.cursor);
        s.last_x = p.cursor.x();
        s.last_y = p.cursor.y();
    }
    if (p.down[s.button])
        return;
    std::vector<int> ids = std::move(t.stroke);
    std::sort(ids.begin(), ids.end());
    if (!ids.empty()) {
        if (s.tool == Tool::FunctionBrush) {
            out.emit(PaintFunctionCommand{.vertices = ids, .value = Real(t.function_brush.value)});
        } else if (s.tool == Tool::Region) {
            // The selection brush adds (erases with Ctrl or the right button).
            emit_selection(view, out, ids, s.erase ? SelectOp::Remove : SelectOp::Add);
        } else {
            out.emit(RoiPaintCommand{.vertices = ids, .erase = s.erase});
        }
    }
    t.stroke.clear();
    s = BrushStroke{};
}

}  // namespace detail

}  // namespace lapedit::ui
