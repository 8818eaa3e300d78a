// Camera gestures: orbit (turntable or trackball), pan, and zoom to the cursor.
#include <cmath>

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

void wheel_zoom(const EditorView& view, UiState& ui, const Pointer& p) {
    const double factor = std::pow(kWheelZoom, p.wheel);
    // About the surface point under the cursor, so what the person points at stays put; over
    // empty space about the point of the target plane there.
    if (const auto hit = pick_at(view, p.cursor))
        ui.camera.zoom_about(hit->point, factor);
    else
        ui.camera.zoom_to_cursor(p.cursor.x(), p.cursor.y(), factor);
}

}  // namespace lapedit::ui::detail
