#include <algorithm>
#include <string>

#include <imgui.h>

#include "engine/edit/jobs/jobs.h"
#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

void membrane_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    PanelState& p = ui.panels;
    const int nv = view.editor.rest().num_vertices();

    if (ImGui::RadioButton("Fixed points", !p.membrane_region))
        p.membrane_region = false;
    ImGui::SameLine();
    if (ImGui::RadioButton("Geodesic disk", p.membrane_region))
        p.membrane_region = true;

    if (!p.membrane_region) {
        // Count and seed are always drawn (greyed out with constraints), so the button keeps
        // its place whatever the anchors.
        const bool anchors = doc.has_constraints();
        if (anchors) {
            ImGui::Text("Over %d anchors and %d groups", static_cast<int>(doc.anchors.size()),
                        static_cast<int>(doc.groups.size()));
            item_tooltip("At their targets: the membrane spans the constrained shape");
        } else {
            ImGui::TextUnformatted("No anchors: over random vertices");
        }
        ImGui::BeginDisabled(anchors);
        ImGui::SetNextItemWidth(120);
        if (ImGui::InputInt("Count", &p.membrane_count))
            p.membrane_count = std::clamp(p.membrane_count, 1, std::max(nv, 1));
        ImGui::SetNextItemWidth(120);
        if (ImGui::InputInt("Seed", &p.membrane_seed))
            p.membrane_seed = std::max(p.membrane_seed, 0);
        ImGui::EndDisabled();
        // The engine's rule, the one apply_command refuses the command with.
        const MembraneCommand command = membrane_command(p, anchors);
        const std::string refusal = membrane_command_refusal(view.editor.rest(), doc, command);
        ImGui::BeginDisabled(!refusal.empty());
        if (ImGui::Button("Build membrane (m)"))
            out.emit(command);
        ImGui::EndDisabled();
        if (!refusal.empty())
            ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "%s", refusal.c_str());
        else
            ImGui::TextDisabled("(at least two fixed points per part)");
    } else {
        const int center = pick_vertex(-1, ui.selected_vertex, nv);
        const double lo = 0.002, hi = 1.0;
        ImGui::SliderScalar("Radius", ImGuiDataType_Double, &p.membrane_radius, &lo, &hi, "%.3f",
                            ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
        item_tooltip("Along the surface, in units of the bounding-box diagonal");
        ImGui::BeginDisabled(center < 0);
        if (ImGui::Button("Build membrane in disk")) {
            out.emit(membrane_region_command(center,
                                             world_radius(p.membrane_radius, view.bbox_diagonal)));
        }
        ImGui::EndDisabled();
        ImGui::SameLine();
        if (center < 0)
            ImGui::TextDisabled("select a centre vertex");
        else
            ImGui::TextDisabled("centre: vertex %d", center);
    }
    if (doc.membrane_fixed && !doc.membrane_fixed->empty()) {
        ImGui::Text("Last membrane: %d fixed points (red)",
                    static_cast<int>(doc.membrane_fixed->size()));
    }
}

}  // namespace lapedit::ui
