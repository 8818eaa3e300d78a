#include "ui/tools/viewport_tools.h"

#include <cmath>
#include <limits>

#include <imgui.h>

#include "ui/tools/gizmo.h"
#include "ui/tools/tool_detail.h"

namespace lapedit::ui {

namespace detail {

Pointer read_pointer(const EditorView& view) {
    const ImGuiIO& io = ImGui::GetIO();
    Pointer p;
    p.valid = ImGui::IsMousePosValid(&io.MousePos);
    if (p.valid) {
        p.cursor = view.to_viewport(io.MousePos.x, io.MousePos.y);
        p.in_view = view.in_viewport(io.MousePos.x, io.MousePos.y);
    }
    // WantCaptureMouse stays true while a button pressed over a panel is held, so a press that
    // began over ImGui never starts a viewport gesture, even when dragged onto the view.
    p.free = p.valid && p.in_view && !io.WantCaptureMouse;
    for (int b = 0; b < 3; ++b) {
        p.down[b] = io.MouseDown[b];
        p.pressed[b] = io.MouseClicked[b];
    }
    p.ctrl = io.KeyCtrl;
    p.shift = io.KeyShift;
    p.alt = io.KeyAlt;
    p.wheel = io.MouseWheel;
    p.slop = kClickSlop * view.pixel_scale;
    p.grab_radius = kHandleGrabRadius * view.pixel_scale;
    return p;
}

std::optional<PickHit> pick_at(const EditorView& view, const Eigen::Vector2d& p) {
    if (!view.pick)
        return std::nullopt;
    return view.pick(p.x(), p.y());
}

}  // namespace detail

Vector3d point_on_view_plane(const Camera& camera, const Vector3d& through, double x, double y) {
    const Ray ray = camera.ray_through_pixel(x, y);
    const Vector3d n = camera.forward();
    // Every pixel ray points into the view (direction·forward > 0), so this never divides by 0.
    const double t = (through - ray.origin).dot(n) / ray.direction.dot(n);
    return ray.at(t);
}

int handle_near_cursor(const Document& doc, const Camera& camera, const Eigen::Vector2d& cursor,
                       double radius, AnchorKind kind) {
    int best = -1;
    double best_d2 = radius * radius;
    for (const Anchor& a : doc.anchors) {
        if (a.kind != kind)
            continue;
        const Vector3d q = camera.project(a.target);
        if (!q.allFinite() || q.z() < 0.0 || q.z() > 1.0)
            continue;
        const double d2 = (q.head<2>() - cursor).squaredNorm();
        if (d2 <= best_d2) {
            best_d2 = d2;
            best = a.vertex;
        }
    }
    return best;
}

void reset_view(const EditorView& view, UiState& ui) {
    if (view.doc().view.uv_view) {
        ui.uv_camera_initialized = false;  // framed on the chart again at the next frame
        return;
    }
    const int w = ui.camera.width(), h = ui.camera.height();
    ui.camera = ui.opening_camera;
    ui.camera.set_viewport(w, h);
}

void finish_wheel_zoom(UiState& ui) {
    WheelZoom& z = ui.tools.wheel_zoom;
    if (z.active())
        (z.uv ? ui.uv_camera : ui.camera).zoom_about(z.point, std::exp(z.remaining_log));
    z.remaining_log = 0;
}

void preset_view(UiState& ui, ViewPreset preset) {
    // The opening view's direction in the ground plane, squared to a quarter turn.
    const Vector3d f = ui.opening_camera.forward();
    const double yaw = std::atan2(-f.x(), -f.z());
    const double quarter = 0.5 * M_PI;
    const double front = quarter * std::round(yaw / quarter);
    ui.camera.set_preset(preset);
    CameraPose pose = ui.camera.pose();
    pose.orientation =
        (Eigen::AngleAxisd(front, Vector3d::UnitY()) * pose.orientation).normalized();
    ui.camera.set_pose(pose);
}

namespace {

// The 2D uv view: any button drags the chart, the wheel zooms about the cursor. Nothing is
// picked there (its vertices are at their uvs, not their positions).
void uv_view_tools(UiState& ui, const detail::Pointer& p) {
    using namespace detail;
    CameraDrag& d = ui.tools.camera_drag;
    if (d.mode != CameraDrag::Mode::None) {
        if (p.valid) {
            ui.uv_camera.pan(p.cursor.x() - d.last_x, p.cursor.y() - d.last_y);
            d.last_x = p.cursor.x();
            d.last_y = p.cursor.y();
        }
        if (!p.down[d.button])
            d = CameraDrag{};
        return;
    }
    if (!p.free)
        return;
    if (p.wheel != 0.0) {
        const Vector3d point = point_on_view_plane(ui.uv_camera, ui.uv_camera.pose().target,
                                                   p.cursor.x(), p.cursor.y());
        start_wheel_zoom(ui, true, point, p.wheel);
    }
    for (int b = 0; b < 3; ++b) {
        if (p.pressed[b]) {
            begin_camera_drag(ui, CameraDrag::Mode::Pan, b, p.cursor);
            break;
        }
    }
}

}  // namespace

void viewport_tools(const EditorView& view, UiState& ui, UiActions& out) {
    using namespace detail;
    const Pointer p = read_pointer(view);
    ToolState& t = ui.tools;
    if (t.wheel_zoom.active() && t.wheel_zoom.uv != view.doc().view.uv_view)
        finish_wheel_zoom(ui);  // the view changed under it
    advance_wheel_zoom(ui, ImGui::GetIO().DeltaTime);
    if (view.doc().view.uv_view) {
        t.hovered_vertex = -1;
        t.hover_hit = false;
        if (ui.uv_camera_initialized)
            uv_view_tools(ui, p);
        return;
    }

    // A group transform (keys or a drag on the gizmo) takes the mouse first.
    if (t.camera_drag.mode == CameraDrag::Mode::None && !t.drag.active && !t.click.active &&
        !t.brush.active && !t.select_drag.active && gizmo_mouse(view, ui, out)) {
        if (p.free && p.wheel != 0.0)
            wheel_zoom(view, ui, p);
        return;
    }

    // Gestures in progress follow the mouse wherever it is (a drag may cross a panel) and end
    // when their button is up, so a release over a panel still finishes them.
    if (t.camera_drag.mode != CameraDrag::Mode::None)
        continue_camera_drag(ui, p);
    else if (t.drag.active)
        continue_handle_drag(view, ui, out, p);
    else if (t.click.active)
        continue_click(view, ui, out, p);
    else if (t.brush.active)
        continue_stroke(view, ui, out, p);
    else if (t.select_drag.active)
        continue_region_drag(view, ui, out, p);

    const bool busy = t.camera_drag.mode != CameraDrag::Mode::None || t.drag.active ||
                      t.click.active || t.brush.active || t.select_drag.active;

    // Hover: the vertex under the cursor (picks cost microseconds, so every frame is fine).
    t.hovered_vertex = -1;
    t.hover_hit = false;
    if (p.free && (!busy || t.brush.active)) {
        if (const auto hit = pick_at(view, p.cursor)) {
            t.hovered_vertex = hit->vertex;
            t.hover_hit = true;
            t.hover_point = hit->point;
        }
    }

    if (!p.free)
        return;
    if (p.wheel != 0.0)
        wheel_zoom(view, ui, p);
    if (busy)
        return;

    // New presses, one gesture at a time.
    if (p.pressed[0]) {
        if (p.alt)
            begin_camera_drag(ui, CameraDrag::Mode::Orbit, 0, p.cursor);
        else if (t.tool == Tool::Select)
            begin_select_press(view, ui, p);
        else if (t.tool == Tool::Region)
            begin_region_press(view, ui, 0, p);
        else
            begin_stroke(view, ui, 0, t.tool == Tool::RoiBrush && t.brush_erase, p);
    } else if (p.pressed[1]) {
        if (t.tool == Tool::Region && t.select_shape == SelectShape::Brush)
            begin_region_press(view, ui, 1, p);  // the selection brush erases
        else if (t.tool == Tool::Select || t.tool == Tool::Region)
            begin_camera_drag(ui, CameraDrag::Mode::Pan, 1, p.cursor);
        else if (t.tool == Tool::RoiBrush)
            begin_stroke(view, ui, 1, true, p);
        // The function brush has nothing to erase with: its right button does nothing.
    } else if (p.pressed[2]) {
        begin_camera_drag(ui, CameraDrag::Mode::Pan, 2, p.cursor);
    }
}

}  // namespace lapedit::ui
