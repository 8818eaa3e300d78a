#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <filesystem>

#include <imgui.h>

#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"

namespace lapedit::ui {

namespace {

void row(const char* name, const char* format, ...) IM_FMTARGS(2);

// One name / value row of a two-column table.
void row(const char* name, const char* format, ...) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(name);
    ImGui::TableNextColumn();
    va_list args;
    va_start(args, format);
    ImGui::TextV(format, args);
    va_end(args);
}

bool begin_rows(const char* id) {
    if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_SizingStretchProp))
        return false;
    // The longest name sets the first column, so no name is cut.
    ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthFixed,
                            ImGui::CalcTextSize("Non-manifold vertices").x);
    ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
    return true;
}

// The genus, or why there is none; before the orientation check it says what it assumes.
std::string genus_text(const MeshStatistics& s) {
    if (s.genus)
        return std::to_string(*s.genus) + (s.detailed ? "" : " (if orientable)");
    if (s.components == 0)
        return "-";
    if (s.non_manifold_edges > 0 || s.non_manifold_vertices > 0)
        return "- (non-manifold)";
    if (s.detailed && !s.orientable)
        return "- (non-orientable)";
    if (s.components > 1)
        return "- (" + std::to_string(s.components) + " components)";
    return "-";
}

void genus_tooltip() {
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "(2 - chi - boundary loops) / 2, for one connected, manifold,\n"
            "orientable surface. With several components, each has its own.");
    }
}

void mesh_section(const EditorView& view, const MeshStatistics& s) {
    if (!begin_rows("##mesh"))
        return;
    if (!view.mesh_path.empty()) {
        row("Mesh", "%s", std::filesystem::path(view.mesh_path).filename().string().c_str());
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s", view.mesh_path.c_str());
    }
    row("Vertices", "%d", s.vertices);
    row("Faces", "%d", s.faces);
    row("Edges", "%d", s.edges);
    row("Components", "%d", s.components);
    row("Boundary loops", "%d", s.boundary_loops);
    row("Euler char. V-E+F", "%d", s.euler_characteristic);
    row("Genus", "%s", genus_text(s).c_str());
    genus_tooltip();
    row("Isolated vertices", "%d", s.isolated_vertices);
    row("Non-manifold edges", "%d", s.non_manifold_edges);
    row("Non-manifold vertices", "%d", s.non_manifold_vertices);
    ImGui::EndTable();
}

// Orientation, boundary loops counted by edges, and each component: linear in the mesh.
void detail_section(const MeshStatistics& s) {
    if (begin_rows("##detail")) {
        row("Orientation", "%s",
            !s.orientable ? "non-orientable"
                          : (s.consistently_oriented ? "consistent" : "orientable, faces flipped"));
        row("Boundary loops", "%d", s.boundary_loops);
        row("Genus", "%s", genus_text(s).c_str());
        genus_tooltip();
        ImGui::EndTable();
    }
    if (s.components < 2)
        return;
    ImGui::TextDisabled("%d components; genus if connected and orientable", s.components);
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
            ImGui::TableNextColumn();
            ImGui::Text("%d", c.vertices);
            ImGui::TableNextColumn();
            ImGui::Text("%d", c.faces);
            ImGui::TableNextColumn();
            ImGui::Text("%d", c.boundary_loops);
            ImGui::TableNextColumn();
            ImGui::Text("%d", c.euler_characteristic);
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

void bounds_section(const EditorView& view) {
    Vector3d lo, hi;
    bounding_box(view.positions(), lo, hi);
    const Vector3d size = hi - lo;
    if (!begin_rows("##bounds"))
        return;
    row("Bounds min", "%.4g %.4g %.4g", lo.x(), lo.y(), lo.z());
    row("Bounds max", "%.4g %.4g %.4g", hi.x(), hi.y(), hi.z());
    row("Size", "%.4g x %.4g x %.4g", size.x(), size.y(), size.z());
    row("Diagonal", "%.4g (rest %.4g)", size.norm(), view.bbox_diagonal);
    ImGui::EndTable();
}

void editing_section(const EditorView& view) {
    const Document& doc = view.doc();
    const auto handles = std::count_if(doc.anchors.begin(), doc.anchors.end(), [](const Anchor& a) {
        return a.kind == AnchorKind::Handle;
    });
    const SolveStatus status = view.editor.solve_status();
    if (!begin_rows("##editing"))
        return;
    row("Anchors", "%zu (%td handles, %td fixed)", doc.anchors.size(), handles,
        static_cast<std::ptrdiff_t>(doc.anchors.size()) - handles);
    if (doc.roi.empty()) {
        row("Region of interest", "whole mesh");
    } else {
        row("Region of interest", "%zu vertices", doc.roi.size());
    }
    row("Method", "%s%s", to_string(doc.deform.method), doc.deform.hard ? ", hard" : "");
    if (status.phase == SolveStatus::Phase::Idle) {
        row("Solver", "%s", view.editor.busy() ? "idle, jobs running" : "idle");
    } else {
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - status.since).count();
        row("Solver", "%s %.1f s (request %llu)", phase_name(status.phase), seconds,
            static_cast<unsigned long long>(status.seq));
    }
    row("Last prepare", "%.1f ms", view.editor.last_prepare_ms());
    row("Last solve", "%.2f ms", view.editor.last_solve_ms());
    if (!view.editor.last_energies().empty()) {
        row("ARAP energy", "%.4g (%zu iterations)", view.editor.last_energies().back(),
            view.editor.last_energies().size());
    }
    row("Frame", "%.1f ms (%.0f fps)", view.frame_ms,
        view.frame_ms > 0 ? 1000.0 / view.frame_ms : 0.0);
    ImGui::EndTable();
}

}  // namespace

void info_panel(const EditorView& view, UiState&, UiActions&) {
    mesh_section(view, quick_statistics(view.editor.rest()));
    // The linear part runs only while its node is open (a few ms per frame at 100k faces).
    if (ImGui::TreeNode("Orientation and components")) {
        detail_section(mesh_statistics(view.editor.rest()));
        ImGui::TreePop();
    }
    ImGui::Separator();
    bounds_section(view);
    ImGui::Separator();
    editing_section(view);
}

}  // namespace lapedit::ui
