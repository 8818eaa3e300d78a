// Keyboard shortcuts. Dear ImGui 1.86's input API indexes io.KeysDown by the backend's key
// codes, which are GLFW's here (letters and digits are their ASCII capitals).
#include <algorithm>
#include <utility>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"
#include "ui/panels/panel_commands.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

bool pressed(int key, bool repeat = false) {
    return ImGui::IsKeyPressed(key, repeat);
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
    // An Esc that closed a menu this frame (main_menu) does nothing else.
    const bool escape_used = ui.escape_closed_menu;
    // Typing in a field, or a dialog open (the quit question, the recovery offer, the file
    // browser): the keys are theirs (Esc cancels them).
    if (io.WantTextInput || dialog_open(view, ui))
        return;
    // A menu open: Esc closed it (main_menu); the Ctrl chords still work (they are what the
    // menus offer: undo, redo, save, quit), plain keys wait until the menu is closed.
    const bool menu_open = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopup);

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
        if (pressed('Q'))
            request_quit(view, ui, out);
        return;  // Ctrl+letter never falls through to the plain binding
    }
    if (io.KeyAlt || menu_open)
        return;

    const Document& doc = view.doc();
    if (pressed(GLFW_KEY_SPACE))
        out.emit({{"type", "update"}});
    if (pressed(GLFW_KEY_DELETE) || pressed(GLFW_KEY_BACKSPACE)) {
        if (ui.selected_vertex >= 0 && doc.find_anchor(ui.selected_vertex) >= 0)
            out.emit({{"type", "remove_anchor"}, {"vertex", ui.selected_vertex}});
    }
    // The same commands as the panels' buttons (ui/panels/panel_commands.h); `p` cuts at the
    // selected vertex, as the first document's binding does.
    if (pressed('P')) {
        const int n = view.editor.rest().num_vertices();
        out.emit(parameterize_command(ui.panels, pick_vertex(ui.selected_vertex, -1, n, 0)));
    }
    if (pressed('M')) {
        if (const std::string refusal = membrane_refusal(doc); !refusal.empty())
            ui.status = "membrane not built: " + refusal;
        else
            out.emit(membrane_command(ui.panels, !doc.anchors.empty()));
    }

    // Camera.
    if (pressed('F') && view.positions().rows() > 0)
        ui.camera.fit_to_points(view.positions());
    if (pressed('R'))
        reset_view(view, ui);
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
    if (pressed('S') || (pressed(GLFW_KEY_ESCAPE) && !escape_used))
        ui.tools.tool = Tool::Select;
    if (pressed(GLFW_KEY_LEFT_BRACKET, true))
        resize_brush(ui, 1.0 / 1.2);
    if (pressed(GLFW_KEY_RIGHT_BRACKET, true))
        resize_brush(ui, 1.2);

    if (pressed('H'))
        ui.show_help = !ui.show_help;
}

}  // namespace lapedit::ui
