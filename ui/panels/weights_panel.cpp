#include <imgui.h>

#include "ui/panels/option_controls.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {

void weights_panel(const EditorView& view, UiState& ui, UiActions& out) {
    // Umbrella / cotangent and the anchor weight: from the option table.
    option_controls(OptionPanel::Weights, view.doc(), ui.panels, out);
    if (view.doc().deform.hard)
        ImGui::TextDisabled("(hard constraints: the anchor weight has no effect)");
}

}  // namespace lapedit::ui
