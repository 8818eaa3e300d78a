#include <string>
#include <vector>

#include <imgui.h>

#include "ui/panels/panels.h"

namespace lapedit::ui {

void undo_history_window(const EditorView& view, UiState& ui, UiActions& out) {
    ImGui::SetNextWindowSize(ImVec2(340, 360), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Undo History", &ui.show_history)) {
        ImGui::End();
        return;
    }
    const std::vector<std::string> lines = view.editor.history();
    const int present = static_cast<int>(view.editor.history_position());
    if (view.editor.dropped_steps() > 0) {
        ImGui::TextDisabled("%d older steps dropped (kept in the session)",
                            static_cast<int>(view.editor.dropped_steps()));
    }
    for (int i = 0; i < static_cast<int>(lines.size()); ++i) {
        // Steps after the present (redo) are greyed, as in Blender's list. The index keeps
        // equal lines apart ("Move anchor on vertex 3" twice).
        if (i > present)
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        const std::string label = lines[i] + "##" + std::to_string(i);
        if (ImGui::Selectable(label.c_str(), i == present) && i != present)
            out.history_steps = i - present;
        if (i > present)
            ImGui::PopStyleColor();
    }
    ImGui::End();
}

}  // namespace lapedit::ui
