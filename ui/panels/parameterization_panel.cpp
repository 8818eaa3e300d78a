#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

namespace {

void method_controls(const EditorView& view, UiState& ui, UiActions& out) {
    PanelState& p = ui.panels;
    const int nv = view.editor.rest().num_vertices();
    struct Choice {
        const char* label;
        ParameterizationMethod method;
    };
    static const Choice methods[] = {{"Square cut", ParameterizationMethod::SquareCut},
                                     {"Harmonic", ParameterizationMethod::Harmonic},
                                     {"LSCM", ParameterizationMethod::Lscm}};
    for (const Choice& c : methods) {
        if (&c != methods)
            ImGui::SameLine();
        if (ImGui::RadioButton(c.label, p.parameterize_method == c.method))
            p.parameterize_method = c.method;
    }
    if (p.parameterize_method == ParameterizationMethod::Harmonic) {
        ImGui::TextUnformatted("Boundary:");
        ImGui::SameLine();
        if (ImGui::RadioButton("Square", p.parameterize_boundary == BoundaryShape::Square))
            p.parameterize_boundary = BoundaryShape::Square;
        ImGui::SameLine();
        if (ImGui::RadioButton("Circle", p.parameterize_boundary == BoundaryShape::Circle))
            p.parameterize_boundary = BoundaryShape::Circle;
    }
    // The cut: the square cut cuts at an edge of this vertex; harmonic and LSCM open the surface
    // around it when the mesh is closed.
    ImGui::SetNextItemWidth(120);
    if (ImGui::InputInt("Cut", &p.parameterize_vertex))
        p.parameterize_vertex = std::clamp(p.parameterize_vertex, -1, nv - 1);
    item_tooltip("The vertex to cut at: an id, or -1 for the selected vertex (0 if none)");
    const int vertex = pick_vertex(p.parameterize_vertex, ui.selected_vertex, nv, 0);
    ImGui::SameLine();
    ImGui::TextDisabled("vertex %d", vertex);
    if (ImGui::Button("Parameterize (p)"))
        out.emit(parameterize_command(p, vertex));
}

void view_controls(const Document& doc, UiActions& out) {
    ImGui::BeginDisabled(!doc.uv);
    if (ImGui::RadioButton("3D", !doc.view.uv_view) && doc.view.uv_view)
        out.emit(set_view_command(false, doc.view.checker));
    ImGui::SameLine();
    if (ImGui::RadioButton("2D uv", doc.view.uv_view) && !doc.view.uv_view)
        out.emit(set_view_command(true, doc.view.checker));
    ImGui::SameLine();
    bool checker = doc.view.checker;
    if (ImGui::Checkbox("Checker", &checker))
        out.emit(set_view_command(doc.view.uv_view, checker));
    ImGui::EndDisabled();
}

//! A value in at most 7 characters (a column of five fits the default panel): 3 digits, or
//! 2 and an exponent when it is large or tiny.
void compact_value(double v) {
    const double a = std::abs(v);
    if (std::isfinite(v) && (a >= 1e4 || (a > 0 && a < 1e-3)))
        ImGui::Text("%.1e", v);
    else
        ImGui::Text("%.3g", v);
}

void stats_table(const DistortionReport& d) {
    struct Row {
        const char* name;
        const char* tip;
        const DistortionStats& stats;
    };
    const Row rows[] = {
        {"angle", "s1/s2 of each face's Jacobian: 1 for a similarity", d.angle},
        {"area", "uv share of the area over the 3D share: 1 keeps it", d.area},
        {"area x", "max(r, 1/r) of the area ratio r: the factor either way", d.area_symmetric},
    };
    if (!ImGui::BeginTable("distortion", 5, ImGuiTableFlags_SizingStretchSame))
        return;
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, ImGui::CalcTextSize("area x").x);
    for (const char* h : {"mean", "median", "p95", "max"})
        ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const Row& r : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r.name);
        item_tooltip(r.tip);
        for (const double v : {r.stats.mean, r.stats.median, r.stats.p95, r.stats.max}) {
            ImGui::TableNextColumn();
            compact_value(v);
        }
    }
    ImGui::EndTable();
}

void distortion_report(const Document& doc, PanelState& p, UiActions& out) {
    const DistortionReport& d = *doc.distortion;
    ImGui::Text("%d %s, %d flipped", d.num_faces, d.per_polygon ? "polygons" : "faces", d.flipped);
    if (d.flipped > 0) {
        ImGui::SameLine();
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.3f, 1.0f), "(not a bijection)");
    }
    if (d.degenerate_uv + d.degenerate_3d > 0)
        ImGui::Text("Degenerate: %d in uv, %d in 3D", d.degenerate_uv, d.degenerate_3d);
    else
        ImGui::TextDisabled("no degenerate triangles");
    stats_table(d);
    ImGui::SetNextItemWidth(120);
    ImGui::SliderInt("Bins", &p.histogram_bins, 5, 100);
    const ImVec2 size(ImGui::GetContentRegionAvail().x, 70);
    update_distortion_histograms(p.distortion_histograms, doc.distortion, p.histogram_bins);
    histogram_plot("angle distortion", p.distortion_histograms.angle, size);
    histogram_plot("log2 area ratio", p.distortion_histograms.area, size);
    ImGui::BeginDisabled(doc.field.kind == FieldKind::Distortion);
    if (ImGui::Button("Show distortion field")) {
        FieldSettings f = doc.field;
        f.kind = FieldKind::Distortion;
        out.emit(show_field_command(f));
    }
    ImGui::EndDisabled();
}

}  // namespace

void parameterization_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    method_controls(view, ui, out);
    ImGui::Separator();
    view_controls(doc, out);
    ImGui::Separator();
    if (doc.distortion) {
        distortion_report(doc, ui.panels, out);
    } else if (doc.uv) {
        ImGui::TextDisabled("distortion not computed yet");
    } else {
        ImGui::TextDisabled("no parameterization yet");
    }
}

}  // namespace lapedit::ui
