#include <algorithm>
#include <chrono>
#include <string_view>
#include <utility>
#include <vector>

#include <imgui.h>

#include "ui/editor_ui.h"
#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"
#include "ui/tools/key_bindings.h"

namespace lapedit::ui {

namespace {

struct Control {
    const char* input;
    const char* action;
};

// The mouse; the keys come from the key table (ui/tools/key_bindings.h), which binds them.
const Control kMouse[] = {
    {"Left-drag on empty space", "orbit (turntable; trackball if enabled)"},
    {"Alt+left-drag", "orbit, also over the mesh"},
    {"Right-drag or middle-drag", "pan (in the brush tools middle-drag only)"},
    {"Wheel", "zoom to the cursor (12 % a notch)"},
    {"Click a vertex", "select it; without an anchor it becomes a handle"},
    {"Shift+click a vertex", "make it a fixed anchor"},
    {"Drag a handle", "live edit; the release commits the move"},
    {"Ctrl+drag a vertex", "place an anchor at the release position"},
    {"Left-drag (brush tools)", "paint"},
    {"Right-drag (brush tools)", "erase"},
    {"Region tool (V): click, drag", "select; box or lasso (Shift adds, Ctrl removes)"},
    {"Drag the gizmo's axes or centre", "move, rotate or scale the active group"},
    {"Drop a file on the window", "open a mesh (.off .obj .ply .stl) or a session (.json)"},
};

//! A titled two-column table of (input, action) rows.
template <typename Rows>
void control_table(const char* title, const Rows& rows) {
    ImGui::TextDisabled("%s", title);
    const ImGuiTableFlags flags =
        ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable(title, 2, flags)) {
        ImGui::TableSetupColumn("input", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("action", ImGuiTableColumnFlags_WidthStretch, 1.6f);
        for (const auto& [input, action] : rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextWrapped("%s", input);
            ImGui::TableNextColumn();
            ImGui::TextWrapped("%s", action);
        }
        ImGui::EndTable();
    }
    ImGui::Spacing();
}

}  // namespace

void help_window(const EditorView&, UiState& ui) {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(
        ImVec2(viewport->WorkPos.x + ui.panel_width + 16.0f, viewport->WorkPos.y + 16.0f),
        ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(600.0f, viewport->WorkSize.y - 80.0f), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Help", &ui.show_help)) {
        ImGui::End();
        return;
    }
    control_table("Mouse", kMouse);
    // Every key, by section, in the table's order.
    const std::span<const KeyBinding> keys = key_table();
    std::vector<const char*> sections;
    for (const KeyBinding& b : keys) {
        if (std::find_if(sections.begin(), sections.end(), [&](const char* s) {
                return std::string_view(s) == b.section;
            }) == sections.end())
            sections.push_back(b.section);
    }
    for (const char* section : sections) {
        std::vector<std::pair<const char*, const char*>> rows;
        for (const KeyBinding& b : keys) {
            if (std::string_view(b.section) == section)
                rows.emplace_back(b.keys, b.action);
        }
        control_table(section, rows);
    }
    ImGui::TextDisabled("With unsaved edits, opening or quitting asks Save / Discard / Cancel.");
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
