#include <imgui.h>

#include "ui/panels/panels.h"

namespace lapedit::ui {

void info_panel(const EditorView&, UiState&, UiActions&) {}

}  // namespace lapedit::ui
