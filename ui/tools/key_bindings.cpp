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
#include "ui/panels/group_commands.h"
#include "ui/panels/panel_commands.h"
#include "ui/tools/gizmo.h"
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

void emit_if_set(UiActions& out, std::optional<Command> c) {
    if (c)
        out.emit(std::move(*c));
}

//! Ctrl+A all, Ctrl+I invert, Ctrl+= grow, Ctrl+- shrink, Ctrl+G (Ctrl+Shift+G) the selection
//! as a handle (fixed) group.
void selection_keys_ctrl(const EditorView& view, UiState& ui, UiActions& out, bool shift) {
    const Document& doc = view.doc();
    const Mesh& mesh = view.editor.rest();
    const auto act = [&](SelectionAction a) {
        emit_if_set(out, select_command(doc, apply_selection_action(mesh, doc, a)));
    };
    if (pressed('A'))
        act(SelectionAction::All);
    if (pressed('I'))
        act(SelectionAction::Invert);
    if (pressed(GLFW_KEY_EQUAL, true) || pressed(GLFW_KEY_KP_ADD, true))
        act(SelectionAction::Grow);
    if (pressed(GLFW_KEY_MINUS, true) || pressed(GLFW_KEY_KP_SUBTRACT, true))
        act(SelectionAction::Shrink);
    if (pressed('G')) {
        if (auto c =
                group_from_selection_command(doc, shift ? AnchorKind::Fixed : AnchorKind::Handle)) {
            ui.active_group = doc.next_group_id;
            out.emit(std::move(*c));
        } else if (!doc.selection.empty()) {
            ui.status = "The selection holds an anchored or grouped vertex";
        }
    }
}

//! L over a selected vertex: keep the part of the selection connected to it (drop what a
//! selection through the mesh took on the far side); over an unselected one: add the connected
//! part of the mesh under the cursor.
void select_connected(const EditorView& view, const UiState& ui, UiActions& out) {
    const int v = ui.tools.hovered_vertex;
    if (v < 0)
        return;
    const Document& doc = view.doc();
    const Mesh& mesh = view.editor.rest();
    const bool inside = std::binary_search(doc.selection.begin(), doc.selection.end(), v);
    std::vector<int> next =
        inside ? connected_part(mesh, doc.selection, {v})
               : combine_selection(doc.selection, connected_part(mesh, {}, {v}), SelectOp::Add);
    emit_if_set(out, select_command(doc, std::move(next)));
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
    // A group transform (G, R, S with an active group) takes every key until it ends.
    if (!menu_open && gizmo_keys(view, ui, out))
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
        if (pressed('O'))
            ask_for_file(view, ui, FileBrowserState::Purpose::OpenMesh);
        if (pressed('Q'))
            request_quit(view, ui, out);
        selection_keys_ctrl(view, ui, out, io.KeyShift);
        return;  // Ctrl+letter never falls through to the plain binding
    }
    if (menu_open)
        return;
    if (io.KeyAlt) {
        if (pressed('A'))
            emit_if_set(out, select_command(view.doc(), {}));
        return;
    }

    const Document& doc = view.doc();
    if (pressed(GLFW_KEY_SPACE))
        out.emit({{"type", "update"}});
    // T switches the selected anchor between handle and fixed.
    if (pressed('T') && ui.selected_vertex >= 0) {
        if (const int i = doc.find_anchor(ui.selected_vertex); i >= 0) {
            out.emit(set_anchor_kind_command(ui.selected_vertex,
                                             doc.anchors[i].kind == AnchorKind::Handle
                                                 ? AnchorKind::Fixed
                                                 : AnchorKind::Handle));
        }
    }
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
    // A membrane the engine refuses (one fixed vertex) is refused by the Editor with its
    // reason, which the status bar shows.
    if (pressed('M'))
        out.emit(membrane_command(ui.panels, doc.has_constraints()));

    // Camera.
    if (pressed('F') && view.positions().rows() > 0)
        ui.camera.fit_to_points(view.positions());
    // R resets the view unless a group is active (then it rotates the group, gizmo_keys);
    // Home always does.
    if (pressed('R') || pressed(GLFW_KEY_HOME))
        reset_view(view, ui);
    const ViewPreset presets[] = {ViewPreset::Front, ViewPreset::Back, ViewPreset::Left,
                                  ViewPreset::Right, ViewPreset::Top,  ViewPreset::Bottom};
    for (int k = 0; k < 6; ++k) {
        if (pressed('1' + k))
            ui.camera.set_preset(presets[k]);
    }

    if (pressed('L'))
        select_connected(view, ui, out);

    // Tools.
    if (pressed('V'))
        ui.tools.tool = Tool::Region;
    if (pressed('B'))
        ui.tools.tool = Tool::RoiBrush;
    if (pressed('G'))
        ui.tools.tool = Tool::FunctionBrush;
    if (pressed('S') || (pressed(GLFW_KEY_ESCAPE) && !escape_used))
        ui.tools.tool = Tool::Select;
    if (pressed(GLFW_KEY_ESCAPE))
        ui.active_group = -1;  // and R is the view reset again
    if (pressed(GLFW_KEY_LEFT_BRACKET, true))
        resize_brush(ui, 1.0 / 1.2);
    if (pressed(GLFW_KEY_RIGHT_BRACKET, true))
        resize_brush(ui, 1.2);

    if (pressed('H'))
        ui.show_help = !ui.show_help;
}

}  // namespace lapedit::ui
