#pragma once

//! \file One frame of the editor's interface: menu, side panels, dialogs, status bar, viewport
//! tools. Between ImGui::NewFrame() and ImGui::Render(); everything asked for lands in `out`.

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! The side panel: the panels in collapsing sections, in a window along the left edge whose
//! right edge the person drags (ui.panel_width follows it, kept within its bounds and two
//! thirds of the window).
void side_panel(const EditorView& view, UiState& ui, UiActions& out);

//! The room the side panel leaves right of each field and slider for its label.
float side_panel_label_width();

void draw_editor_ui(const EditorView& view, UiState& ui, UiActions& out);

}  // namespace lapedit::ui
