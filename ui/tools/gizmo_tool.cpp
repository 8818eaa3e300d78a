// The gizmo's input and drawing: G, R, S start a transform of the active group that the cursor
// drives (Blender's modal transform), a press on the gizmo's axes or centre drags one. Previews
// go through the Editor's preview path on every change; a confirm emits one transform_group.
#define GLFW_INCLUDE_NONE
#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "ui/panels/group_commands.h"
#include "ui/tools/gizmo.h"
#include "ui/tools/key_bindings.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

const Group* active_group(const EditorView& view, const UiState& ui) {
    const int i = view.doc().find_group(ui.active_group);
    return i >= 0 ? &view.doc().groups[i] : nullptr;
}

void preview(const UiState& ui, UiActions& out) {
    const GizmoDrag& d = ui.tools.gizmo;
    out.preview_group = PreviewGroup{d.group, gizmo_result(ui.camera, d)};
}

void confirm(UiState& ui, UiActions& out) {
    const GizmoDrag& d = ui.tools.gizmo;
    out.emit(transform_group_command(d.group, gizmo_result(ui.camera, d)));
    ui.tools.gizmo = GizmoDrag{};
}

void cancel(UiState& ui, UiActions& out) {
    out.cancel_preview = true;
    ui.tools.gizmo = GizmoDrag{};
}

//! The screen ends of the gizmo's three axes (viewport pixels) and its centre.
struct GizmoScreen {
    Eigen::Vector2d centre;
    Eigen::Vector2d ends[3];
    bool valid = false;
};

GizmoScreen gizmo_screen(const EditorView& view, const UiState& ui, const GizmoDrag& axes) {
    GizmoScreen s;
    const Group* g = active_group(view, ui);
    if (!g)
        return s;
    const Vector3d P = group_pivot(view, *g, ui.tools.pivot_offset);
    const Vector3d c = ui.camera.project(P);
    if (!c.allFinite() || c.z() < 0 || c.z() > 1)
        return s;
    s.centre = c.head<2>();
    // World length of one pixel at the pivot's depth, so the axes keep their screen size.
    const double per_pixel = (point_on_view_plane(ui.camera, P, c.x() + 1, c.y()) - P).norm();
    const double length = kGizmoAxisLength * view.pixel_scale * per_pixel;
    for (int k = 0; k < 3; ++k)
        s.ends[k] = ui.camera.project(P + length * gizmo_axis(axes, k)).head<2>();
    s.valid = true;
    return s;
}

//! The drag for the gizmo's axes as drawn now (world or local).
GizmoDrag axes_of(const EditorView& view, const UiState& ui) {
    GizmoDrag d;
    if (const Group* g = active_group(view, ui))
        d.start = g->affine;
    d.local = ui.tools.gizmo_local;
    return d;
}

}  // namespace

bool begin_gizmo(const EditorView& view, UiState& ui, GizmoMode mode, bool from_keys,
                 const Eigen::Vector2d& cursor) {
    const Group* g = active_group(view, ui);
    if (!g || mode == GizmoMode::None)
        return false;
    GizmoDrag& d = ui.tools.gizmo;
    d = GizmoDrag{};
    d.mode = mode;
    d.group = g->id;
    d.from_keys = from_keys;
    d.local = ui.tools.gizmo_local;
    d.start = g->affine;
    d.pivot = group_pivot(view, *g, ui.tools.pivot_offset);
    d.start_cursor = d.cursor = cursor;
    return true;
}

bool begin_gizmo_from_keys(const EditorView& view, UiState& ui, GizmoMode mode) {
    const ImGuiIO& io = ImGui::GetIO();
    Eigen::Vector2d cursor = view.to_viewport(io.MousePos.x, io.MousePos.y);
    if (!ImGui::IsMousePosValid(&io.MousePos) || !view.in_viewport(io.MousePos.x, io.MousePos.y))
        cursor = Eigen::Vector2d(view.viewport_width / 2.0, view.viewport_height / 2.0);
    return begin_gizmo(view, ui, mode, true, cursor);
}

void gizmo_preview(const UiState& ui, UiActions& out) {
    preview(ui, out);
}

void gizmo_confirm(UiState& ui, UiActions& out) {
    confirm(ui, out);
}

void gizmo_cancel(UiState& ui, UiActions& out) {
    cancel(ui, out);
}

void gizmo_lock_axis(UiState& ui, int k, bool plane) {
    GizmoDrag& d = ui.tools.gizmo;
    if (plane && d.mode != GizmoMode::Rotate) {
        d.axis = k;
        d.plane = true;
        d.local = ui.tools.gizmo_local;
    } else if (d.axis != k || d.plane) {
        d.axis = k;
        d.plane = false;
        d.local = ui.tools.gizmo_local;
    } else if (d.local == ui.tools.gizmo_local) {
        d.local = !d.local;  // the same axis again: the other space
    } else {
        d.axis = -1;  // and a third time: free
        d.local = ui.tools.gizmo_local;
    }
    d.trackball = false;
}

void gizmo_switch_mode(UiState& ui, GizmoMode mode) {
    GizmoDrag& d = ui.tools.gizmo;
    if (mode == GizmoMode::Rotate && d.mode == GizmoMode::Rotate) {
        d.trackball = !d.trackball;  // R twice: trackball
        d.axis = -1;
    } else if (mode != d.mode) {
        d.mode = mode;
        d.trackball = false;
    }
}

bool gizmo_type(UiState& ui, char c) {
    std::string& typed = ui.tools.gizmo.typed;
    if (c >= '0' && c <= '9') {
        typed += c;
    } else if (c == '.') {
        if (typed.find('.') != std::string::npos)
            return false;
        typed += '.';
    } else if (c == '-') {
        // Minus toggles the sign, wherever the cursor is in the number.
        typed = !typed.empty() && typed[0] == '-' ? typed.substr(1) : "-" + typed;
    } else if (c == '\b') {
        if (typed.empty())
            return false;
        typed.pop_back();
    } else {
        return false;
    }
    return true;
}

bool gizmo_mouse(const EditorView& view, UiState& ui, UiActions& out) {
    const detail::Pointer p = detail::read_pointer(view);
    GizmoDrag& d = ui.tools.gizmo;
    if (d.mode != GizmoMode::None) {
        const bool moved = p.valid && p.cursor != d.cursor;
        if (moved)
            d.cursor = p.cursor;
        if (d.from_keys) {
            if (p.free && p.pressed[0]) {
                confirm(ui, out);
            } else if (p.free && p.pressed[1]) {
                cancel(ui, out);
            } else if (moved && d.typed.empty()) {
                preview(ui, out);
            }
            return true;
        }
        if (p.down[d.button]) {
            if (moved)
                preview(ui, out);
            return true;
        }
        // Released: a drag confirms, a click on the gizmo changes nothing.
        if ((d.cursor - d.start_cursor).norm() > p.slop)
            confirm(ui, out);
        else
            cancel(ui, out);
        return true;
    }
    if (!p.free || !p.pressed[0] || p.alt || ui.tools.tool == Tool::RoiBrush ||
        ui.tools.tool == Tool::FunctionBrush || view.doc().view.uv_view) {
        return false;
    }
    const GizmoScreen s = gizmo_screen(view, ui, axes_of(view, ui));
    if (!s.valid)
        return false;
    const double grab = kGizmoGrabRadius * view.pixel_scale;
    int axis = -2;
    if ((p.cursor - s.centre).norm() <= 1.5 * grab) {
        axis = -1;
    } else {
        double best = grab * grab;
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2d a = s.centre + 0.3 * (s.ends[k] - s.centre);
            const double d2 = detail::segment_distance2(p.cursor, a, s.ends[k]);
            if (d2 <= best) {
                best = d2;
                axis = k;
            }
        }
    }
    if (axis == -2)
        return false;
    begin_gizmo(view, ui, ui.tools.gizmo_kind, false, p.cursor);
    d.axis = axis;
    d.trackball = axis < 0 && d.mode == GizmoMode::Rotate;
    d.button = 0;
    return true;
}

void gizmo_overlay(const EditorView& view, const UiState& ui) {
    if (view.doc().view.uv_view)
        return;
    const GizmoDrag& d = ui.tools.gizmo;
    const bool active = d.mode != GizmoMode::None;
    const GizmoScreen s = gizmo_screen(view, ui, active ? d : axes_of(view, ui));
    if (!s.valid)
        return;
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    const double scale = view.pixel_scale > 0 ? view.pixel_scale : 1.0;
    const auto window = [&](const Eigen::Vector2d& q) {
        return ImVec2(static_cast<float>(view.viewport_x + q.x() / scale),
                      static_cast<float>(view.viewport_y + q.y() / scale));
    };
    const ImU32 colours[3] = {IM_COL32(230, 60, 60, 255), IM_COL32(90, 200, 70, 255),
                              IM_COL32(70, 120, 240, 255)};
    const ImVec2 c = window(s.centre);
    for (int k = 0; k < 3; ++k) {
        const bool locked = active && d.axis == k;
        if (active && d.axis >= 0 && !locked && !d.plane)
            continue;  // a locked axis hides the others
        const ImVec2 e = window(s.ends[k]);
        if (locked && !d.plane) {
            // The whole line the transform is locked to.
            const ImVec2 far(c.x + 20 * (e.x - c.x), c.y + 20 * (e.y - c.y));
            const ImVec2 back(c.x - 20 * (e.x - c.x), c.y - 20 * (e.y - c.y));
            draw->AddLine(back, far, colours[k], 1.0f);
        }
        draw->AddLine(c, e, colours[k], locked ? 3.0f : 2.0f);
        const GizmoMode kind = active ? d.mode : ui.tools.gizmo_kind;
        if (kind == GizmoMode::Scale)
            draw->AddRectFilled(ImVec2(e.x - 4, e.y - 4), ImVec2(e.x + 4, e.y + 4), colours[k]);
        else if (kind == GizmoMode::Rotate)
            draw->AddCircle(e, 5.0f, colours[k], 12, 2.0f);
        else
            draw->AddCircleFilled(e, 4.5f, colours[k], 12);
    }
    draw->AddCircle(c, static_cast<float>(1.5 * kGizmoGrabRadius), IM_COL32(240, 240, 240, 220), 24,
                    1.5f);
    if (active) {
        // The transform and its typed value beside the cursor, over a box: readable on the
        // light background past the mesh as on the mesh itself.
        const ImVec2 at = window(d.cursor);
        detail::backed_text(draw, ImVec2(at.x + 14, at.y + 10), IM_COL32(255, 255, 255, 255),
                            tool_mode_line(view, ui).c_str());
    }
}

}  // namespace lapedit::ui
