#include <imgui.h>

#include "engine/edit/editing_methods.h"
#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

void weights_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const DeformSettings& s = view.doc().deform;
    ImGui::TextUnformatted("Laplacian weights");
    if (ImGui::RadioButton("Umbrella (uniform)", s.weights == Weights::Uniform) &&
        s.weights != Weights::Uniform) {
        out.emit(set_weights_command(Weights::Uniform));
    }
    ImGui::SameLine();
    if (ImGui::RadioButton("Cotangent", s.weights == Weights::Cotangent) &&
        s.weights != Weights::Cotangent) {
        out.emit(set_weights_command(Weights::Cotangent));
    }
    // Soft anchors: the weight of their rows against the Laplacian rows (log scale: useful
    // values span orders of magnitude).
    const double w = anchor_weight_in_effect(s, !view.doc().roi.empty());
    if (slider_on_release("Anchor weight", ui.panels.anchor_weight, w, 0.01, 1000.0, "%.3g",
                          ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
        out.emit(set_anchor_weight_command(ui.panels.anchor_weight.value));
    }
    if (s.hard)
        ImGui::TextDisabled("(hard constraints: the anchor weight has no effect)");
}

}  // namespace lapedit::ui
