#pragma once

//! \file Mouse and keyboard in the 3D view: camera (orbit, pan, zoom to cursor), picking,
//! handle drags, anchor placement, brushes, and the key bindings. Reads ImGui's IO (so the
//! GLFW backend and headless tests drive it the same way) and stays out of the way when ImGui
//! wants the mouse or keyboard.

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! Handles this frame's input over the viewport. Call between ImGui::NewFrame and Render,
//! after the panels (so io.WantCaptureMouse is up to date).
void viewport_tools(const EditorView& view, UiState& ui, UiActions& out);

//! Keyboard shortcuts that work anywhere unless a text field has focus: SPACE update,
//! p parameterize, m membrane, Ctrl+Z undo, Ctrl+Shift+Z / Ctrl+Y redo, Delete, F fit, H help.
void key_bindings(const EditorView& view, UiState& ui, UiActions& out);

//! Screen-space overlays of the tools (brush circle, hovered vertex) via ImGui's draw list.
void tool_overlays(const EditorView& view, const UiState& ui);

}  // namespace lapedit::ui
