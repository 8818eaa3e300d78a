// Screen-space overlays of the tools, on ImGui's background draw list: over the 3D view
// (drawn before ImGui), under every panel.
#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "ui/tools/gizmo.h"
#include "ui/tools/key_bindings.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

// Dots drawn for a stroke in progress; past this a stroke shows only its circle.
constexpr size_t kMaxStrokeDots = 20000;

ImVec2 to_window(const EditorView& view, double x, double y) {
    const double s = view.pixel_scale > 0 ? view.pixel_scale : 1.0;
    return ImVec2(static_cast<float>(view.viewport_x + x / s),
                  static_cast<float>(view.viewport_y + y / s));
}

bool project_to_window(const EditorView& view, const Camera& camera, const Vector3d& p,
                       ImVec2& out) {
    const Vector3d q = camera.project(p);
    if (!q.allFinite() || q.z() < 0.0 || q.z() > 1.0)
        return false;
    out = to_window(view, q.x(), q.y());
    return true;
}

//! Dots on `ids` (displayed positions); past kMaxStrokeDots only every k-th, so a huge set
//! still shows where it is without costing a frame.
void draw_vertex_dots(const EditorView& view, const Camera& camera, const std::vector<int>& ids,
                      ImU32 colour, float radius) {
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    const MatrixXd& V = view.positions();
    const size_t step = 1 + ids.size() / kMaxStrokeDots;
    for (size_t i = 0; i < ids.size(); i += step) {
        ImVec2 w;
        if (ids[i] >= 0 && ids[i] < V.rows() && project_to_window(view, camera, row3(V, ids[i]), w))
            draw->AddCircleFilled(w, radius, colour, 6);
    }
}

//! Dots on `ids` at their uvs (z = 0) as the uv view's camera shows them; nothing when the uvs
//! are not one per vertex.
void draw_uv_dots(const EditorView& view, const Camera& camera, const std::vector<int>& ids,
                  ImU32 colour, float radius) {
    const std::shared_ptr<const MatrixXd>& uv = view.doc().uv;
    if (!uv || uv->rows() != view.editor.rest().num_vertices() || uv->cols() < 2)
        return;
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    const size_t step = 1 + ids.size() / kMaxStrokeDots;
    for (size_t i = 0; i < ids.size(); i += step) {
        ImVec2 w;
        const int v = ids[i];
        if (v >= 0 && v < uv->rows() &&
            project_to_window(view, camera, Vector3d((*uv)(v, 0), (*uv)(v, 1), 0.0), w))
            draw->AddCircleFilled(w, radius, colour, 6);
    }
}

void group_and_selection_overlays(const EditorView& view, const UiState& ui) {
    const Document& doc = view.doc();
    // The uv view shows the chart: markers sit at their uvs, under its own camera.
    const bool uv = doc.view.uv_view;
    const auto dots = [&](const std::vector<int>& ids, ImU32 colour, float radius) {
        if (uv)
            draw_uv_dots(view, ui.uv_camera, ids, colour, radius);
        else
            draw_vertex_dots(view, ui.camera, ids, colour, radius);
    };
    for (const Group& g : doc.groups) {
        if (!g.shown)
            continue;
        const ImU32 c = IM_COL32(int(255 * g.colour.x()), int(255 * g.colour.y()),
                                 int(255 * g.colour.z()), 230);
        dots(g.vertices, c, g.id == ui.active_group ? 3.0f : 2.0f);
    }
    dots(doc.selection, IM_COL32(120, 200, 255, 240), 2.5f);
    if (uv)
        return;  // no box or lasso there

    // Box or lasso in progress.
    const SelectionDrag& d = ui.tools.select_drag;
    if (d.active && d.dragging && !d.path.empty()) {
        ImDrawList* draw = ImGui::GetBackgroundDrawList();
        const ImU32 c =
            d.op == SelectOp::Remove ? IM_COL32(235, 90, 80, 230) : IM_COL32(120, 200, 255, 230);
        if (ui.tools.select_shape == SelectShape::Lasso) {
            std::vector<ImVec2> pts;
            for (const Eigen::Vector2d& q : d.path)
                pts.push_back(to_window(view, q.x(), q.y()));
            draw->AddPolyline(pts.data(), static_cast<int>(pts.size()), c, ImDrawFlags_Closed,
                              1.5f);
        } else {
            const ImVec2 a = to_window(view, d.path.front().x(), d.path.front().y());
            const ImVec2 b = to_window(view, d.path.back().x(), d.path.back().y());
            draw->AddRect(ImVec2(std::min(a.x, b.x), std::min(a.y, b.y)),
                          ImVec2(std::max(a.x, b.x), std::max(a.y, b.y)), c, 0.0f, 0, 1.5f);
        }
    }
}

//! The tool and mode line at the viewport's top-left corner; none for the plain select tool
//! (the default: a click selects, a drag orbits), so the view is the scene alone then.
void mode_line(const EditorView& view, const UiState& ui) {
    std::string line = tool_mode_line(view, ui);
    if (line == "Select")
        return;
    if (ui.tools.gizmo.mode != GizmoMode::None)
        line += "  (type a value; Enter or a click confirms, Esc cancels)";
    const ImVec2 at(static_cast<float>(view.viewport_x) + 10.0f,
                    static_cast<float>(view.viewport_y) + 8.0f);
    detail::backed_text(ImGui::GetBackgroundDrawList(), at, IM_COL32(235, 235, 235, 255),
                        line.c_str());
}

}  // namespace

namespace detail {

void backed_text(ImDrawList* draw, ImVec2 at, ImU32 colour, const char* text) {
    const ImVec2 size = ImGui::CalcTextSize(text);
    const float pad = 4.0f;
    draw->AddRectFilled(ImVec2(at.x - pad, at.y - pad / 2),
                        ImVec2(at.x + size.x + pad, at.y + size.y + pad / 2),
                        IM_COL32(20, 22, 26, 200), 3.0f);
    draw->AddText(at, colour, text);
}

}  // namespace detail

void tool_overlays(const EditorView& view, const UiState& ui) {
    const ImGuiIO& io = ImGui::GetIO();
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    const ToolState& t = ui.tools;
    const Camera& camera = ui.camera;
    const MatrixXd& V = view.positions();
    const bool mouse_valid = ImGui::IsMousePosValid(&io.MousePos);
    const bool over_view =
        mouse_valid && view.in_viewport(io.MousePos.x, io.MousePos.y) && !io.WantCaptureMouse;
    group_and_selection_overlays(view, ui);
    gizmo_overlay(view, ui);
    mode_line(view, ui);
    if (view.doc().view.uv_view)
        return;  // the tools below act in the 3D view only

    // Brush: the circle at the cursor and the vertices the stroke has collected so far.
    const bool brush_tool =
        t.tool != Tool::Select && (t.tool != Tool::Region || t.select_shape == SelectShape::Brush);
    if (t.brush.active || (brush_tool && over_view)) {
        const Tool tool = t.brush.active ? t.brush.tool : t.tool;
        const BrushSettings& b = detail::brush_settings(t, tool);
        const bool erase =
            t.brush.active ? t.brush.erase : (tool == Tool::RoiBrush && t.brush_erase);
        const ImU32 color = erase                         ? IM_COL32(235, 70, 60, 230)
                            : tool == Tool::FunctionBrush ? IM_COL32(250, 170, 40, 230)
                            : tool == Tool::Region        ? IM_COL32(120, 200, 255, 230)
                                                          : IM_COL32(90, 220, 120, 230);
        if (t.brush.active && t.stroke.size() <= kMaxStrokeDots) {
            for (const int v : t.stroke) {
                ImVec2 w;
                if (project_to_window(view, camera, row3(V, v), w))
                    draw->AddCircleFilled(w, 2.0f, color, 6);
            }
        }
        if (mouse_valid) {
            float radius = b.radius_pixels;
            bool draw_circle = true;
            if (b.geodesic) {
                // The disk's size on screen where the cursor touches the surface.
                draw_circle = t.hover_hit;
                if (draw_circle) {
                    const double r = b.radius_geodesic * view.bbox_diagonal;
                    const Vector3d c = camera.project(t.hover_point);
                    const Vector3d e = camera.project(t.hover_point + r * camera.right());
                    radius = static_cast<float>((e - c).head<2>().norm() /
                                                std::max(1e-6f, view.pixel_scale));
                }
            }
            if (draw_circle && std::isfinite(radius))
                draw->AddCircle(io.MousePos, std::max(1.0f, radius), color, 48, 1.5f);
        }
    }

    // Hovered vertex (Select tool, nothing dragged).
    if (t.tool == Tool::Select && !t.drag.active && t.hovered_vertex >= 0 &&
        t.hovered_vertex < V.rows()) {
        ImVec2 w;
        if (project_to_window(view, camera, row3(V, t.hovered_vertex), w)) {
            draw->AddCircleFilled(w, 4.0f, IM_COL32(255, 230, 80, 220), 12);
            draw->AddCircle(w, 5.0f, IM_COL32(30, 30, 30, 200), 12, 1.0f);
        }
    }

    // Drags: CTRL placement shows where the anchor will go; a handle drag its path.
    if (t.drag.active && t.drag.vertex >= 0 && t.drag.vertex < V.rows()) {
        ImVec2 from;
        const Vector3d origin = t.drag.placing ? row3(V, t.drag.vertex) : t.drag.start;
        if (project_to_window(view, camera, origin, from)) {
            if (t.drag.placing) {
                const ImVec2 to = mouse_valid ? io.MousePos : from;
                draw->AddLine(from, to, IM_COL32(255, 140, 40, 240), 2.0f);
                draw->AddCircleFilled(to, 4.0f, IM_COL32(255, 140, 40, 240), 12);
            } else if (t.drag.moved) {
                ImVec2 to;
                if (project_to_window(view, camera, t.drag.target, to))
                    draw->AddLine(from, to, IM_COL32(255, 255, 255, 120), 1.0f);
            }
        }
    }
}

}  // namespace lapedit::ui
