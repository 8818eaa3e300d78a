#pragma once

//! \file One frame of the editor's interface: menu, side panels, dialogs, status bar, viewport
//! tools. Between ImGui::NewFrame() and ImGui::Render(); everything asked for lands in `out`.

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! Width of the side panel in window units (the viewport is the rest of the window).
inline constexpr float kSidePanelWidth = 330.0f;

void draw_editor_ui(const EditorView& view, UiState& ui, UiActions& out);

}  // namespace lapedit::ui
