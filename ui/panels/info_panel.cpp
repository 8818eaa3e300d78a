#include <algorithm>
#include <chrono>
#include <memory>

#include <imgui.h>

#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {

namespace {

constexpr const char* kGenusTooltip =
    "(2 - chi - boundary loops) / 2, for one connected, manifold,\n"
    "orientable surface. With several components, each has its own.";

// Name / value rows in a two-column table; the longest name of these rows sets the first
// column, and a value longer than the rest wraps.
void draw_rows(const char* id, const std::vector<InfoRow>& rows) {
    if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_SizingStretchProp))
        return;
    float name_width = 0;
    for (const InfoRow& row : rows)
        name_width = std::max(name_width, ImGui::CalcTextSize(row.name.c_str()).x);
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthFixed, name_width);
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
    for (const InfoRow& row : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row.name.c_str());
        ImGui::TableNextColumn();
        ImGui::TextWrapped("%s", row.value.c_str());
        if (row.name == "Genus" && ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", kGenusTooltip);
    }
    ImGui::EndTable();
}

void components_table(const MeshStatistics& s) {
    if (s.components < 2)
        return;
    ImGui::TextDisabled("Per component (genus if orientable):");
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                  ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchSame;
    const float height = ImGui::GetTextLineHeightWithSpacing() *
                         (static_cast<float>(std::min(s.components, 8)) + 1.5f);
    if (!ImGui::BeginTable("##components", 5, flags, ImVec2(0.0f, height)))
        return;
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* name : {"V", "F", "b", "chi", "genus"})
        ImGui::TableSetupColumn(name);
    ImGui::TableHeadersRow();
    ImGuiListClipper clipper;  // thousands of components (a triangle soup) stay cheap
    clipper.Begin(s.components);
    while (clipper.Step()) {
        for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
            const ComponentStatistics& c = s.per_component[i];
            ImGui::TableNextRow();
            for (const int value :
                 {c.vertices, c.faces, c.boundary_loops, c.euler_characteristic}) {
                ImGui::TableNextColumn();
                ImGui::Text("%d", value);
            }
            ImGui::TableNextColumn();
            if (c.genus) {
                ImGui::Text("%d", *c.genus);
            } else {
                ImGui::TextDisabled("%s", c.manifold ? "non-orient." : "non-manif.");
            }
        }
    }
    ImGui::EndTable();
}

}  // namespace

void info_panel(const EditorView& view, UiState& ui, UiActions&) {
    draw_rows("##mesh", mesh_rows(quick_statistics(view.editor.rest()), view.mesh_path));
    // The linear part runs only while its node is open (a few ms per frame at 100k faces).
    if (ImGui::TreeNode("Orientation and components")) {
        if (!ui.info_stats)
            ui.info_stats = std::make_shared<MeshStatisticsCache>();
        const MeshStatistics& stats = ui.info_stats->get(view.editor.rest());
        draw_rows("##detail", detail_rows(stats));
        components_table(stats);
        ImGui::TreePop();
    }
    ImGui::Separator();
    draw_rows("##bounds", bounds_rows(view.positions(), view.bbox_diagonal));
    ImGui::Separator();
    draw_rows("##editing", editing_rows(view, std::chrono::steady_clock::now()));
}

}  // namespace lapedit::ui
