// Camera gestures: orbit (turntable or trackball), pan, and zoom to the cursor.
#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui::detail {

void begin_camera_drag(UiState& ui, CameraDrag::Mode mode, int button,
                       const Eigen::Vector2d& from) {
    CameraDrag& d = ui.tools.camera_drag;
    d.mode = mode;
    d.button = button;
    d.last_x = from.x();
    d.last_y = from.y();
}

void continue_camera_drag(UiState& ui, const Pointer& p) {
    CameraDrag& d = ui.tools.camera_drag;
    if (p.valid) {
        const Eigen::Vector2d last(d.last_x, d.last_y);
        const Eigen::Vector2d delta = p.cursor - last;
        if (delta.squaredNorm() > 0.0) {
            if (d.mode == CameraDrag::Mode::Pan)
                ui.camera.pan(delta.x(), delta.y());
            else if (ui.tools.trackball)
                ui.camera.trackball(last, p.cursor);
            else
                ui.camera.orbit(delta.x(), delta.y());
            d.last_x = p.cursor.x();
            d.last_y = p.cursor.y();
        }
    }
    if (!p.down[d.button])
        d = CameraDrag{};
}

namespace {

// Time constant of the glide (seconds): a notch is nearly all there after about 0.1 s.
constexpr double kWheelGlideSeconds = 0.035;
// What is left once below this (a 0.2 % zoom) is applied at once.
constexpr double kWheelGlideRest = 0.002;

void apply_zoom(UiState& ui, double log_factor) {
    WheelZoom& z = ui.tools.wheel_zoom;
    (z.uv ? ui.uv_camera : ui.camera).zoom_about(z.point, std::exp(log_factor));
    z.remaining_log -= log_factor;
}

}  // namespace

void start_wheel_zoom(UiState& ui, bool uv, const Vector3d& point, double notches) {
    finish_wheel_zoom(ui);
    WheelZoom& z = ui.tools.wheel_zoom;
    z.uv = uv;
    z.point = point;
    z.remaining_log = notches * std::log(kWheelZoom);
    advance_wheel_zoom(ui, ImGui::GetIO().DeltaTime);
}

void advance_wheel_zoom(UiState& ui, double seconds) {
    WheelZoom& z = ui.tools.wheel_zoom;
    if (!z.active())
        return;
    const double keep = std::exp(-std::max(0.0, seconds) / kWheelGlideSeconds);
    if (std::abs(z.remaining_log * keep) < kWheelGlideRest) {
        finish_wheel_zoom(ui);
        return;
    }
    apply_zoom(ui, z.remaining_log * (1.0 - keep));
}

void wheel_zoom(const EditorView& view, UiState& ui, const Pointer& p) {
    // About the surface point under the cursor, so what the person points at stays put; over
    // empty space about the point of the target plane there.
    const auto hit = pick_at(view, p.cursor);
    const Vector3d point =
        hit ? hit->point
            : point_on_view_plane(ui.camera, ui.camera.pose().target, p.cursor.x(), p.cursor.y());
    start_wheel_zoom(ui, false, point, p.wheel);
}

}  // namespace lapedit::ui::detail
