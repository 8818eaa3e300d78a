#include "ui/editor_ui.h"

#include <imgui.h>

#include "ui/panels/panels.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

void draw_editor_ui(const EditorView& view, UiState& ui, UiActions& out) {
    main_menu(view, ui, out);
    if (ui.show_panels) {
        const ImGuiViewport* vp = ImGui::GetMainViewport();
        ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x, vp->WorkPos.y));
        ImGui::SetNextWindowSize(ImVec2(kSidePanelWidth, vp->WorkSize.y - 24.0f));
        const ImGuiWindowFlags flags =
            ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
        if (ImGui::Begin("Panels", nullptr, flags)) {
            // Sections open by default are the ones a first edit needs.
            struct Section {
                const char* title;
                void (*draw)(const EditorView&, UiState&, UiActions&);
                bool open;
            };
            const Section sections[] = {
                {"Deformation", deformation_panel, true},
                {"Weights", weights_panel, true},
                {"Groups", groups_panel, false},
                {"Fields", fields_panel, false},
                {"Function painting", function_panel, false},
                {"Membrane", membrane_panel, false},
                {"Parameterization", parameterization_panel, false},
                {"Info", info_panel, false},
            };
            for (const Section& s : sections) {
                ImGui::PushID(s.title);
                if (ImGui::CollapsingHeader(s.title, s.open ? ImGuiTreeNodeFlags_DefaultOpen : 0))
                    s.draw(view, ui, out);
                ImGui::PopID();
            }
        }
        ImGui::End();
    }
    file_dialogs(view, ui, out);
    if (ui.show_help)
        help_window(view, ui);
    if (ui.show_history)
        undo_history_window(view, ui, out);
    status_bar(view, ui, out);
    key_bindings(view, ui, out);
    viewport_tools(view, ui, out);
    tool_overlays(view, ui);
}

}  // namespace lapedit::ui
