#include "ui/editor_ui.h"

#include <algorithm>

#include <imgui.h>

#include "ui/panels/panels.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

float side_panel_label_width() {
    // The longest label beside a field or slider ("Anchor weight", "Pivot offset", "Iterations")
    // and the gap before it.
    return ImGui::CalcTextSize("Anchor weight").x + 2.0f * ImGui::GetStyle().ItemInnerSpacing.x;
}

void side_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    const float height = std::max(1.0f, vp->WorkSize.y - kStatusBarHeight);
    // The 3D view keeps at least a third of the window.
    const float widest =
        std::clamp(vp->WorkSize.x * 2.0f / 3.0f, kSidePanelMinWidth, kSidePanelMaxWidth);
    ui.panel_width = std::clamp(ui.panel_width, kSidePanelMinWidth, widest);
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x, vp->WorkPos.y));
    ImGui::SetNextWindowSize(ImVec2(ui.panel_width, height));
    // Only the width follows a drag of the right edge (or the corner grip).
    ImGui::SetNextWindowSizeConstraints(ImVec2(kSidePanelMinWidth, height), ImVec2(widest, height));
    // The scroll bar's room is always kept, so the panels do not shift when it appears.
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                   ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_AlwaysVerticalScrollbar;
    if (ImGui::Begin("Panels", nullptr, flags)) {
        ui.panel_width = ImGui::GetWindowWidth();
        // Fields and sliders leave their label its room, whatever the width.
        ImGui::PushItemWidth(-side_panel_label_width());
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
        ImGui::PopItemWidth();
    }
    ImGui::End();
}

void draw_editor_ui(const EditorView& view, UiState& ui, UiActions& out) {
    main_menu(view, ui, out);
    if (ui.show_panels)
        side_panel(view, ui, out);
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
