#include <algorithm>
#include <chrono>

#include <imgui.h>

#include "ui/editor_ui.h"
#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {

namespace {

struct Control {
    const char* input;
    const char* action;
};

struct ControlGroup {
    const char* title;
    std::initializer_list<Control> controls;
};

// The bindings viewport_tools and key_bindings implement; keep the two in step.
const ControlGroup kControls[] = {
    {"Camera",
     {{"Left-drag on empty space", "orbit (turntable; trackball if enabled)"},
      {"Alt+left-drag", "orbit, also over the mesh"},
      {"Right-drag or middle-drag", "pan (in the brush tools middle-drag only)"},
      {"Wheel", "zoom to the cursor"},
      {"F", "fit the mesh to the view"},
      {"R", "reset the view"},
      {"1 - 6", "preset views: front, back, left, right, top, bottom"}}},
    {"Editing",
     {{"Click a vertex", "select it; without an anchor it becomes a handle"},
      {"Shift+click a vertex", "make it a fixed anchor"},
      {"Drag a handle", "live edit; the release commits the move"},
      {"Ctrl+drag a vertex", "place an anchor at the release position"},
      {"Delete / Backspace", "remove the selected anchor"},
      {"Space", "update (solve now)"},
      {"P", "parameterize from the selected vertex"},
      {"M", "membrane"}}},
    {"Tools",
     {{"B", "ROI brush"},
      {"G", "function brush"},
      {"S / Esc", "select tool"},
      {"Left-drag (brush tools)", "paint"},
      {"Right-drag (brush tools)", "erase"},
      {"[ and ]", "brush radius smaller / larger"}}},
    {"Commands",
     {{"Ctrl+Z", "undo"},
      {"Ctrl+Shift+Z / Ctrl+Y", "redo"},
      {"Ctrl+O", "open a mesh"},
      {"Ctrl+S", "save the session"},
      {"H", "show or hide this help"},
      {"F12", "save a PNG of the whole window (lapedit-window-N.png)"},
      {"Ctrl+Q", "quit"},
      {"Drop a file on the window", "open a mesh (.off .obj .ply .stl) or a session (.json)"},
      {"Open with unsaved edits", "asks first: Save / Discard / Cancel (Esc)"}}},
};

// Must match the height editor_ui leaves under the side panel.
constexpr float kStatusBarHeight = 24.0f;

}  // namespace

void help_window(const EditorView&, UiState& ui) {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(
        ImVec2(viewport->WorkPos.x + kSidePanelWidth + 16.0f, viewport->WorkPos.y + 16.0f),
        ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(560.0f, 0.0f), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Help", &ui.show_help)) {
        ImGui::End();
        return;
    }
    const ImGuiTableFlags flags =
        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
    for (const ControlGroup& group : kControls) {
        ImGui::TextDisabled("%s", group.title);
        if (ImGui::BeginTable(group.title, 2, flags)) {
            ImGui::TableSetupColumn("input", ImGuiTableColumnFlags_WidthStretch, 1.0f);
            ImGui::TableSetupColumn("action", ImGuiTableColumnFlags_WidthStretch, 1.3f);
            for (const Control& c : group.controls) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextWrapped("%s", c.input);
                ImGui::TableNextColumn();
                ImGui::TextWrapped("%s", c.action);
            }
            ImGui::EndTable();
        }
        ImGui::Spacing();
    }
    ImGui::End();
}

void status_bar(const EditorView& view, UiState& ui, UiActions& out) {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(
        ImVec2(viewport->WorkPos.x, viewport->WorkPos.y + viewport->WorkSize.y - kStatusBarHeight));
    ImGui::SetNextWindowSize(ImVec2(viewport->WorkSize.x, kStatusBarHeight));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8.0f, 4.0f));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0.0f);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(1.0f, 1.0f));  // thinner than 32
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus;
    const bool visible = ImGui::Begin("##status_bar", nullptr, flags);
    ImGui::PopStyleVar(3);
    if (!visible) {
        ImGui::End();
        return;
    }

    // Background jobs (membrane, parameterization) have no start time in the editor; the
    // status bar notes when it first saw them busy, in its own window storage.
    const bool busy = view.editor.busy();
    ImGuiStorage* storage = ImGui::GetStateStorage();
    const ImGuiID busy_key = ImGui::GetID("busy_since");
    float& busy_since = *storage->GetFloatRef(busy_key, -1.0f);
    if (!busy) {
        busy_since = -1.0f;
    } else if (busy_since < 0.0f) {
        busy_since = static_cast<float>(ImGui::GetTime());
    }
    const double busy_seconds = busy ? ImGui::GetTime() - busy_since : -1.0;
    const StatusLine line = status_line(view, ui, std::chrono::steady_clock::now(), busy_seconds);

    if (!line.progress.empty()) {
        const char* spinner = "|/-\\";
        const int frame = static_cast<int>(ImGui::GetTime() * 8.0) % 4;
        ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "%c %s", spinner[frame],
                           line.progress.c_str());
        // Long work (half a second on) can be stopped: its command fails with "cancelled" and
        // the document stays as it was.
        if (busy_seconds >= 0.5) {
            ImGui::SameLine();
            if (ImGui::SmallButton("Cancel"))
                out.cancel_work = true;
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("Stop the background work (a factorization finishes first)");
        }
        ImGui::SameLine(0.0f, 24.0f);
    }
    ImGui::TextUnformatted(line.file.c_str());
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s%s", view.session_path.empty() ? "session not saved" : "session: ",
                          view.session_path.c_str());
    }
    if (!line.status.empty()) {
        ImGui::SameLine(0.0f, 24.0f);
        if (!line.problem.empty() && line.status == line.problem)
            ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", line.status.c_str());
        else
            ImGui::TextUnformatted(line.status.c_str());
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", line.status.c_str());
    }
    const float width = ImGui::CalcTextSize(line.frame.c_str()).x;
    const float after_last = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + 16.0f;
    ImGui::SameLine(std::max(after_last, ImGui::GetWindowContentRegionMax().x - width));
    ImGui::TextDisabled("%s", line.frame.c_str());
    ImGui::End();
}

}  // namespace lapedit::ui
