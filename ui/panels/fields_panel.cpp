#include <imgui.h>

#include "ui/panels/panels.h"

namespace lapedit::ui {

void fields_panel(const EditorView&, UiState&, UiActions&) {}

}  // namespace lapedit::ui
