// Keyboard shortcuts: the key table and the loop that runs it. Dear ImGui 1.86's input API
// indexes io.KeysDown by the backend's key codes, which are GLFW's here (letters and digits are
// their ASCII capitals).
#include <algorithm>
#include <cstdio>
#include <utility>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"
#include "ui/panels/group_commands.h"
#include "ui/panels/panel_commands.h"
#include "ui/tools/gizmo.h"
#include "ui/tools/key_bindings.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

void resize_brush(UiState& ui, double factor) {
    if (ui.tools.tool == Tool::Select)
        return;
    BrushSettings& b = detail::brush_settings(ui.tools, ui.tools.tool);
    if (b.geodesic)
        b.radius_geodesic = std::clamp(b.radius_geodesic * factor, 1e-4, 1.0);
    else
        b.radius_pixels = static_cast<float>(std::clamp(b.radius_pixels * factor, 1.0, 1000.0));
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
    out.emit_if(select_command(doc, std::move(next)));
}

// ---- what the keys do ----------------------------------------------------------------------

void selection_action(KeyCall& c, SelectionAction a) {
    const Document& doc = c.view.doc();
    c.out.emit_if(select_command(doc, apply_selection_action(c.view.editor.rest(), doc, a)));
}

//! Ctrl+G (Ctrl+Shift+G): the selection as a handle (fixed) group, made the active one.
void group_from_selection(KeyCall& c, AnchorKind kind) {
    const Document& doc = c.view.doc();
    if (auto command = group_from_selection_command(doc, kind)) {
        c.ui.active_group = doc.next_group_id;
        c.out.emit(std::move(*command));
    } else if (!doc.selection.empty()) {
        c.ui.status = "The selection holds an anchored or grouped vertex";
    } else {
        c.ui.status = "Nothing selected: select vertices first (V, then click, box or lasso)";
    }
}

//! G, R, S: a transform of the active group; without one the status line says what the key
//! needs and which key resets the view, selects or paints, and nothing else changes.
void begin_transform(KeyCall& c, GizmoMode mode) {
    const char* what = mode == GizmoMode::Translate ? "G moves"
                       : mode == GizmoMode::Rotate  ? "R rotates"
                                                    : "S scales";
    if (c.view.doc().view.uv_view) {
        c.ui.status = std::string(what) + " the active group in the 3D view, not the uv view";
        return;
    }
    if (c.view.doc().find_group(c.ui.active_group) < 0) {
        const char* instead = mode == GizmoMode::Rotate  ? "; Home resets the view"
                              : mode == GizmoMode::Scale ? "; Esc is the select tool"
                                                         : "; Shift+B is the function brush";
        c.ui.status = std::string(what) +
                      " the active group: none is active (make one from a selection with "
                      "Ctrl+G, or click one in Groups)" +
                      instead;
        return;
    }
    begin_gizmo_from_keys(c.view, c.ui, mode);
}

//! Enter and Esc: `End` confirms or cancels the transform, and the keys after it do not run.
template <void (*End)(UiState&, UiActions&)>
void end_transform(KeyCall& c) {
    End(c.ui, c.out);
    c.done = true;
}

void toggle_view(KeyCall& c, ViewToggle which) {
    c.out.emit(toggle_view_command(c.view.doc().view, which));
}

void toggle_anchor_kind(KeyCall& c) {
    const Document& doc = c.view.doc();
    const int v = c.ui.selected_vertex;
    if (v < 0)
        return;
    if (const int i = doc.find_anchor(v); i >= 0) {
        c.out.emit(set_anchor_kind_command(
            v, doc.anchors[i].kind == AnchorKind::Handle ? AnchorKind::Fixed : AnchorKind::Handle));
    }
}

void remove_selected_anchor(KeyCall& c) {
    const UiState& ui = c.ui;
    UiActions& out = c.out;
    const Document& doc = c.view.doc();
    if (ui.selected_vertex >= 0 && doc.find_anchor(ui.selected_vertex) >= 0)
        out.emit(RemoveAnchorCommand{.vertex = ui.selected_vertex});
}

void update(KeyCall& c) {
    UiActions& out = c.out;
    out.emit(update_command());
}

// The same commands as the panels' buttons (ui/panels/panel_commands.h); `p` cuts at the
// selected vertex, as the first document's binding does.
void parameterize(KeyCall& c) {
    const int n = c.view.editor.rest().num_vertices();
    c.out.emit(parameterize_command(c.ui.panels, pick_vertex(c.ui.selected_vertex, -1, n, 0)));
}

// A membrane the engine refuses (one fixed vertex) is refused by the Editor with its reason,
// which the status bar shows.
void membrane(KeyCall& c) {
    c.out.emit(membrane_command(c.ui.panels, c.view.doc().has_constraints()));
}

//! Esc: the select tool with no group active -- unless it closed a menu this frame (main_menu),
//! which was its one effect.
void escape(KeyCall& c) {
    if (c.ui.escape_closed_menu)
        return;
    c.ui.tools.tool = Tool::Select;
    c.ui.active_group = -1;
}

//! The typed value's character of a key (digits, the point, the minus), or 0.
char typed_char(int key) {
    if (key >= '0' && key <= '9')
        return static_cast<char>(key);
    if (key >= GLFW_KEY_KP_0 && key <= GLFW_KEY_KP_9)
        return static_cast<char>('0' + key - GLFW_KEY_KP_0);
    if (key == GLFW_KEY_PERIOD || key == GLFW_KEY_KP_DECIMAL)
        return '.';
    if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT)
        return '-';
    return 0;
}

KeyChord key(int k) {
    return {.key = k};
}
KeyChord ctrl(int k, bool shift = false) {
    return {.key = k, .ctrl = true, .shift = shift};
}
KeyChord shift(int k) {
    return {.key = k, .shift = true};
}

std::vector<KeyChord> keys(std::initializer_list<int> ks) {
    std::vector<KeyChord> out;
    for (const int k : ks)
        out.push_back(key(k));
    return out;
}

std::vector<KeyChord> typed_value_keys() {
    std::vector<KeyChord> out;
    for (int k = 0; k < 10; ++k) {
        out.push_back({.key = '0' + k, .any_shift = true});
        out.push_back({.key = GLFW_KEY_KP_0 + k, .any_shift = true});
    }
    for (const int k : {GLFW_KEY_PERIOD, GLFW_KEY_KP_DECIMAL, GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT})
        out.push_back({.key = k, .any_shift = true});
    return out;
}

using S = KeyScope;

const std::vector<KeyBinding>& table() {
    static const std::vector<KeyBinding> t = {
        // Camera.
        {"Camera",
         "F",
         "fit the mesh to the view",
         S::View,
         {key('F')},
         [](KeyCall& c) {
             if (c.view.positions().rows() > 0)
                 c.ui.camera.fit_to_points(c.view.positions());
         }},
        {"Camera",
         "Home",
         "back to the view the document opened with (uv view: the whole chart)",
         S::View,
         {key(GLFW_KEY_HOME)},
         [](KeyCall& c) { reset_view(c.view, c.ui); }},
        {"Camera", "1 - 6",
         "preset views: front, back, left, right, top, bottom (front: the side the document "
         "opened on, squared to an axis; a bare mesh opens on +Z)",
         S::View, keys({'1', '2', '3', '4', '5', '6'}),
         [](KeyCall& c) { preset_view(c.ui, kViewPresets[c.key - '1']); }},
        {"Camera",
         "Z",
         "wireframe on / off",
         S::View,
         {key('Z')},
         [](KeyCall& c) { toggle_view(c, ViewToggle::Wireframe); }},
        {"Camera",
         "Shift+Z",
         "flat / smooth shading",
         S::View,
         {shift('Z')},
         [](KeyCall& c) { toggle_view(c, ViewToggle::FlatShading); }},
        // Editing.
        {"Editing", "Space", "update (solve now)", S::View, {key(GLFW_KEY_SPACE)}, update},
        {"Editing",
         "T",
         "switch the selected anchor between handle and fixed",
         S::View,
         {key('T')},
         toggle_anchor_kind},
        {"Editing", "Delete / Backspace", "remove the selected anchor", S::View,
         keys({GLFW_KEY_DELETE, GLFW_KEY_BACKSPACE}), remove_selected_anchor},
        {"Editing",
         "P",
         "parameterize from the selected vertex",
         S::View,
         {key('P')},
         parameterize},
        {"Editing",
         "M",
         "membrane over the anchors (random vertices when there are none)",
         S::View,
         {key('M')},
         membrane},
        // Tools.
        {"Tools",
         "V",
         "the Region tool: select vertices (click, box, lasso or brush)",
         S::View,
         {key('V')},
         [](KeyCall& c) { c.ui.tools.tool = Tool::Region; }},
        {"Tools",
         "B",
         "ROI brush",
         S::View,
         {key('B')},
         [](KeyCall& c) { c.ui.tools.tool = Tool::RoiBrush; }},
        {"Tools",
         "Shift+B",
         "function brush",
         S::View,
         {shift('B')},
         [](KeyCall& c) { c.ui.tools.tool = Tool::FunctionBrush; }},
        {"Tools",
         "Esc",
         "the select tool, no group active (after closing a menu: nothing more)",
         S::View,
         {key(GLFW_KEY_ESCAPE)},
         escape},
        {"Tools", "[ and ]", "brush radius smaller / larger", S::View,
         keys({GLFW_KEY_LEFT_BRACKET, GLFW_KEY_RIGHT_BRACKET}),
         [](KeyCall& c) { resize_brush(c.ui, c.key == GLFW_KEY_LEFT_BRACKET ? 1.0 / 1.2 : 1.2); },
         true},
        // Selection and groups.
        {"Selection and groups",
         "Ctrl+A",
         "select all",
         S::Chord,
         {ctrl('A')},
         [](KeyCall& c) { selection_action(c, SelectionAction::All); }},
        {"Selection and groups",
         "Alt+A",
         "select none",
         S::View,
         {{.key = 'A', .alt = true}},
         [](KeyCall& c) { c.out.emit_if(select_command(c.view.doc(), {})); }},
        {"Selection and groups",
         "Ctrl+I",
         "invert the selection",
         S::Chord,
         {ctrl('I')},
         [](KeyCall& c) { selection_action(c, SelectionAction::Invert); }},
        {"Selection and groups",
         "Ctrl+= / Ctrl+-",
         "grow / shrink the selection by one ring",
         S::Chord,
         {{.key = GLFW_KEY_EQUAL, .ctrl = true, .any_shift = true},
          {.key = GLFW_KEY_KP_ADD, .ctrl = true, .any_shift = true},
          {.key = GLFW_KEY_MINUS, .ctrl = true, .any_shift = true},
          {.key = GLFW_KEY_KP_SUBTRACT, .ctrl = true, .any_shift = true}},
         [](KeyCall& c) {
             const bool grow = c.key == GLFW_KEY_EQUAL || c.key == GLFW_KEY_KP_ADD;
             selection_action(c, grow ? SelectionAction::Grow : SelectionAction::Shrink);
         },
         true},
        {"Selection and groups",
         "L",
         "over a selected vertex: keep its connected part of the selection; over another: add "
         "its connected part",
         S::View,
         {key('L')},
         [](KeyCall& c) { select_connected(c.view, c.ui, c.out); }},
        {"Selection and groups",
         "Ctrl+G",
         "the selection becomes a handle group (the active one)",
         S::Chord,
         {ctrl('G')},
         [](KeyCall& c) { group_from_selection(c, AnchorKind::Handle); }},
        {"Selection and groups",
         "Ctrl+Shift+G",
         "the selection becomes a fixed group (the active one)",
         S::Chord,
         {ctrl('G', true)},
         [](KeyCall& c) { group_from_selection(c, AnchorKind::Fixed); }},
        {"Selection and groups", "G / R / S",
         "move / rotate / scale the active group with the cursor (without one: the status line "
         "says so)",
         S::View, keys({'G', 'R', 'S'}),
         [](KeyCall& c) {
             begin_transform(c, c.key == 'G'   ? GizmoMode::Translate
                                : c.key == 'R' ? GizmoMode::Rotate
                                               : GizmoMode::Scale);
         }},
        // A group transform in progress.
        {"While moving, rotating or scaling a group", "X / Y / Z",
         "lock to that world axis; again: the group's own axis; a third time: free", S::Transform,
         keys({'X', 'Y', 'Z'}),
         [](KeyCall& c) {
             gizmo_lock_axis(c.ui, c.key - 'X', false);
             c.changed = true;
         }},
        {"While moving, rotating or scaling a group",
         "Shift+X / Y / Z",
         "move or scale in the plane normal to that axis",
         S::Transform,
         {shift('X'), shift('Y'), shift('Z')},
         [](KeyCall& c) {
             gizmo_lock_axis(c.ui, c.key - 'X', true);
             c.changed = true;
         }},
        {"While moving, rotating or scaling a group", "G / R / S",
         "switch to move / rotate / scale; R while rotating: trackball", S::Transform,
         keys({'G', 'R', 'S'}),
         [](KeyCall& c) {
             gizmo_switch_mode(c.ui, c.key == 'G'   ? GizmoMode::Translate
                                     : c.key == 'R' ? GizmoMode::Rotate
                                                    : GizmoMode::Scale);
             c.changed = true;
         }},
        {"While moving, rotating or scaling a group", "0 - 9, ., -",
         "type an exact value: distance along the axis (x when free), degrees, scale factor; - "
         "flips the sign",
         S::Transform, typed_value_keys(),
         [](KeyCall& c) { c.changed |= gizmo_type(c.ui, typed_char(c.key)); }},
        {"While moving, rotating or scaling a group",
         "Backspace",
         "delete the last typed character",
         S::Transform,
         {key(GLFW_KEY_BACKSPACE)},
         [](KeyCall& c) { c.changed |= gizmo_type(c.ui, '\b'); },
         true},
        {"While moving, rotating or scaling a group", "Enter", "confirm (one transform_group)",
         S::Transform, keys({GLFW_KEY_ENTER, GLFW_KEY_KP_ENTER}), end_transform<gizmo_confirm>},
        {"While moving, rotating or scaling a group",
         "Esc",
         "cancel: the group stays as it was",
         S::Transform,
         {key(GLFW_KEY_ESCAPE)},
         end_transform<gizmo_cancel>},
        // Commands.
        {"Commands",
         "Ctrl+Z",
         "undo",
         S::Chord,
         {ctrl('Z')},
         [](KeyCall& c) { c.out.undo = true; },
         true},
        {"Commands",
         "Ctrl+Shift+Z / Ctrl+Y",
         "redo",
         S::Chord,
         {ctrl('Z', true), ctrl('Y')},
         [](KeyCall& c) { c.out.redo = true; },
         true},
        {"Commands",
         "Ctrl+O",
         "open a mesh",
         S::Chord,
         {ctrl('O')},
         [](KeyCall& c) { ask_for_file(c.view, c.ui, FileBrowserState::Purpose::OpenMesh); }},
        {"Commands",
         "Ctrl+S",
         "save the session (asks for a file the first time)",
         S::Chord,
         {ctrl('S')},
         [](KeyCall& c) { save_session_or_ask(c.view, c.ui, c.out); }},
        {"Commands",
         "Ctrl+Shift+S",
         "save the session as a new file",
         S::Chord,
         {ctrl('S', true)},
         [](KeyCall& c) { ask_for_file(c.view, c.ui, FileBrowserState::Purpose::SaveSession); }},
        {"Commands",
         "Ctrl+Q",
         "quit (asks first with unsaved edits)",
         S::Chord,
         {ctrl('Q')},
         [](KeyCall& c) { request_quit(c.view, c.ui, c.out); }},
        {"Commands",
         "H",
         "show or hide this help",
         S::View,
         {key('H')},
         [](KeyCall& c) { c.ui.show_help = !c.ui.show_help; }},
        // The window loop takes F12 itself (it reads the framebuffer the frame drew).
        {"Commands",
         "F12",
         "save a PNG of the whole window (lapedit-window-N.png)",
         S::Chord,
         {key(GLFW_KEY_F12)},
         nullptr},
    };
    return t;
}

bool matches(const ImGuiIO& io, const KeyChord& chord, bool repeat) {
    return io.KeyCtrl == chord.ctrl && io.KeyAlt == chord.alt &&
           (chord.any_shift || io.KeyShift == chord.shift) &&
           ImGui::IsKeyPressed(chord.key, repeat);
}

const char* axis_name(int axis) {
    return axis == 0 ? "X" : axis == 1 ? "Y" : "Z";
}

}  // namespace

std::span<const KeyBinding> key_table() {
    return table();
}

void key_bindings(const EditorView& view, UiState& ui, UiActions& out) {
    const ImGuiIO& io = ImGui::GetIO();
    // Typing in a field, or a dialog open (the quit question, the recovery offer, the file
    // browser): the keys are theirs (Esc cancels them).
    if (io.WantTextInput || dialog_open(view, ui))
        return;
    // A menu open: Esc closed it (main_menu); the chords still work (they are what the menus
    // offer: undo, redo, save, quit), plain keys wait until the menu is closed. A group
    // transform (G, R, S with an active group) takes every key until it ends.
    const bool menu_open = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopup);
    const bool transforming = ui.tools.gizmo.mode != GizmoMode::None && !menu_open;
    KeyCall call{.view = view, .ui = ui, .out = out, .shift = io.KeyShift};
    for (const KeyBinding& b : table()) {
        const bool listens =
            transforming ? b.scope == KeyScope::Transform
                         : b.scope == KeyScope::Chord || (b.scope == KeyScope::View && !menu_open);
        if (!listens || !b.run)
            continue;
        for (const KeyChord& chord : b.chords) {
            if (!matches(io, chord, b.repeat))
                continue;
            call.key = chord.key;
            b.run(call);
            if (call.done)
                return;
        }
    }
    if (transforming && call.changed)
        gizmo_preview(ui, out);
}

std::string tool_mode_line(const EditorView& view, const UiState& ui) {
    const ToolState& t = ui.tools;
    const GizmoDrag& d = t.gizmo;
    char line[256];
    if (d.mode != GizmoMode::None) {
        const char* names[] = {"", "Move", "Rotate", "Scale"};
        std::string what = names[static_cast<int>(d.mode)];
        if (d.trackball)
            what += " trackball";
        if (d.axis >= 0)
            what += std::string(d.plane ? " plane " : " ") + axis_name(d.axis);
        if (d.axis >= 0 && d.local)
            what += " local";
        if (d.typed.empty())
            return what;
        std::snprintf(line, sizeof line, "%s: %s%s", what.c_str(), d.typed.c_str(),
                      d.mode == GizmoMode::Rotate ? "\xc2\xb0" : "");
        return line;
    }
    if (view.doc().view.uv_view)
        return "UV view: drag pans, the wheel zooms, Home frames the chart";
    std::string tool;
    switch (t.tool) {
        case Tool::Select:
            tool = "Select";
            break;
        case Tool::RoiBrush:
            tool = t.brush_erase ? "ROI brush (erase)" : "ROI brush";
            break;
        case Tool::FunctionBrush:
            std::snprintf(line, sizeof line, "Function brush: value %g", t.function_brush.value);
            tool = line;
            break;
        case Tool::Region:
            tool = t.select_shape == SelectShape::Box     ? "Box select"
                   : t.select_shape == SelectShape::Lasso ? "Lasso select"
                                                          : "Brush select";
            break;
    }
    const Document& doc = view.doc();
    if (const int i = doc.find_group(ui.active_group); i >= 0) {
        std::snprintf(line, sizeof line, "%s  \xc2\xb7  group %d %s: G R S", tool.c_str(),
                      doc.groups[i].id, doc.groups[i].name.c_str());
        return line;
    }
    return tool;
}

}  // namespace lapedit::ui
