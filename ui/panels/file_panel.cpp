#include <imgui.h>

#include "ui/panels/panels.h"

namespace lapedit::ui {

void main_menu(const EditorView&, UiState&, UiActions&) {}

void file_dialogs(const EditorView&, UiState&, UiActions&) {}

}  // namespace lapedit::ui
