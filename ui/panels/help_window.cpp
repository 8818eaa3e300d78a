#include <imgui.h>

#include "ui/panels/panels.h"

namespace lapedit::ui {

void help_window(const EditorView&, UiState&) {}

void status_bar(const EditorView&, UiState&) {}

}  // namespace lapedit::ui
