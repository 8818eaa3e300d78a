#include "ui/tools/viewport_tools.h"

#include <imgui.h>

namespace lapedit::ui {

void viewport_tools(const EditorView&, UiState&, UiActions&) {}
void key_bindings(const EditorView&, UiState&, UiActions&) {}
void tool_overlays(const EditorView&, const UiState&) {}

}  // namespace lapedit::ui
