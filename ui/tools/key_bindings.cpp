// Keyboard shortcuts. Dear ImGui 1.86's input API indexes io.KeysDown by the backend's key
// codes, which are GLFW's here (letters and digits are their ASCII capitals).
#include <algorithm>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

bool pressed(int key, bool repeat = false) {
    return ImGui::IsKeyPressed(key, repeat);
}

const char* parameterize_method_name(int method) {
    switch (method) {
        case 1:
            return "harmonic";
        case 2:
            return "lscm";
        default:
            return "seed";
    }
}

void resize_brush(UiState& ui, double factor) {
    if (ui.tools.tool == Tool::Select)
        return;
    BrushSettings& b = detail::brush_settings(ui.tools, ui.tools.tool);
    if (b.geodesic)
        b.radius_geodesic = std::clamp(b.radius_geodesic * factor, 1e-4, 1.0);
    else
        b.radius_pixels = static_cast<float>(std::clamp(b.radius_pixels * factor, 1.0, 1000.0));
}

}  // namespace

void key_bindings(const EditorView& view, UiState& ui, UiActions& out) {
    const ImGuiIO& io = ImGui::GetIO();
    // Typing in a field, or a menu or dialog open: the keys are theirs.
    if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopup))
        return;

    if (io.KeyCtrl) {
        // Held Ctrl+Z steps through the history, as editors do.
        if (pressed('Z', true)) {
            if (io.KeyShift)
                out.redo = true;
            else
                out.undo = true;
        }
        if (pressed('Y', true))
            out.redo = true;
        if (pressed('S'))
            save_session_or_ask(view, ui, out);
        return;  // Ctrl+letter never falls through to the plain binding
    }
    if (io.KeyAlt)
        return;

    const Document& doc = view.doc();
    if (pressed(GLFW_KEY_SPACE))
        out.emit({{"type", "update"}});
    if (pressed(GLFW_KEY_DELETE) || pressed(GLFW_KEY_BACKSPACE)) {
        if (ui.selected_vertex >= 0 && doc.find_anchor(ui.selected_vertex) >= 0)
            out.emit({{"type", "remove_anchor"}, {"vertex", ui.selected_vertex}});
    }
    if (pressed('P')) {
        const int n = view.editor.rest().num_vertices();
        const int v = ui.selected_vertex >= 0 && ui.selected_vertex < n ? ui.selected_vertex : 0;
        const int method = ui.panels.parameterize_method;
        Command c = {
            {"type", "parameterize"}, {"method", parameterize_method_name(method)}, {"vertex", v}};
        if (method == 1)
            c["boundary"] = ui.panels.parameterize_boundary == 1 ? "circle" : "square";
        out.emit(std::move(c));
    }
    if (pressed('M')) {
        // With anchors the membrane is over them (commands.cpp ignores count and seed then).
        Command c = {{"type", "membrane"}};
        if (doc.anchors.empty()) {
            c["count"] = std::max(1, ui.panels.membrane_count);
            c["seed"] = ui.panels.membrane_seed;
        }
        out.emit(std::move(c));
    }

    // Camera.
    if (pressed('F') && view.positions().rows() > 0)
        ui.camera.fit_to_points(view.positions());
    if (pressed('R'))
        ui.camera.reset();
    const ViewPreset presets[] = {ViewPreset::Front, ViewPreset::Back, ViewPreset::Left,
                                  ViewPreset::Right, ViewPreset::Top,  ViewPreset::Bottom};
    for (int k = 0; k < 6; ++k) {
        if (pressed('1' + k))
            ui.camera.set_preset(presets[k]);
    }

    // Tools.
    if (pressed('B'))
        ui.tools.tool = Tool::RoiBrush;
    if (pressed('G'))
        ui.tools.tool = Tool::FunctionBrush;
    if (pressed('S') || pressed(GLFW_KEY_ESCAPE))
        ui.tools.tool = Tool::Select;
    if (pressed(GLFW_KEY_LEFT_BRACKET, true))
        resize_brush(ui, 1.0 / 1.2);
    if (pressed(GLFW_KEY_RIGHT_BRACKET, true))
        resize_brush(ui, 1.2);

    if (pressed('H'))
        ui.show_help = !ui.show_help;
}

}  // namespace lapedit::ui
