#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <imgui.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/selection.h"
#include "ui/panels/option_controls.h"
#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

namespace {

//! Switch the selected anchor between handle and fixed (`set_anchor`; T in the view). Always
//! drawn, greyed out without a selected anchor, so the lines below keep their place.
void anchor_kind_controls(const Document& doc, int selected, UiActions& out) {
    const int i = selected >= 0 ? doc.find_anchor(selected) : -1;
    const bool handle = i >= 0 && doc.anchors[i].kind == AnchorKind::Handle;
    ImGui::BeginDisabled(i < 0);
    if (ImGui::Button(i < 0 ? "Make fixed / handle" : handle ? "Make fixed" : "Make handle"))
        out.emit(
            set_anchor_kind_command(selected, handle ? AnchorKind::Fixed : AnchorKind::Handle));
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (i < 0)
        ImGui::TextDisabled("(select an anchor; T)");
    else
        ImGui::Text("anchor on vertex %d: %s", selected, handle ? "handle" : "fixed");
}

void solve_controls(const Document& doc, UiActions& out) {
    int handles = 0;
    for (const Anchor& a : doc.anchors)
        handles += a.kind == AnchorKind::Handle;
    ImGui::Text("%d anchors (%d handles, %d fixed)", static_cast<int>(doc.anchors.size()), handles,
                static_cast<int>(doc.anchors.size()) - handles);
    ImGui::BeginDisabled(!doc.has_constraints());
    if (ImGui::Button(doc.deform.live ? "Update" : "Update (SPACE)"))
        out.emit(update_command());
    ImGui::SameLine();
    if (ImGui::Button("Clear anchors"))
        out.emit(clear_anchors_command());
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!doc.has_constraints() && !doc.positions);
    if (ImGui::Button("Reset"))
        out.emit(reset_command());
    ImGui::EndDisabled();
    // Clearing anchors returns to the rest pose; this keeps the shape instead (docs/editor.md).
    ImGui::BeginDisabled(!doc.positions || doc.positions == doc.rest_positions);
    if (ImGui::Button("Apply shape as rest"))
        out.emit(apply_shape_as_rest_command());
    ImGui::EndDisabled();
    item_tooltip(
        "Make the current shape the rest pose: later edits deform it, clearing the "
        "anchors returns to it (undoable)");
}

//! Grow or shrink the ROI by a ring, keep its part connected to the selected vertex, or take the
//! selection as the ROI.
void roi_region_tools(const EditorView& view, const UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    const Mesh& mesh = view.editor.rest();
    ImGui::BeginDisabled(doc.roi.empty());
    if (ImGui::SmallButton("Grow ROI"))
        out.emit(roi_set_command(grow_selection(mesh, doc.roi)));
    same_line_if_fits(small_button_width("Shrink ROI"));
    if (ImGui::SmallButton("Shrink ROI")) {
        const std::vector<int> less = shrink_selection(mesh, doc.roi);
        out.emit(less.empty() ? clear_roi_command() : roi_set_command(less));
    }
    same_line_if_fits(small_button_width("Connected part"));
    const int v = ui.selected_vertex;
    const bool inside = v >= 0 && std::binary_search(doc.roi.begin(), doc.roi.end(), v);
    ImGui::BeginDisabled(!inside);
    if (ImGui::SmallButton("Connected part"))
        out.emit(roi_set_command(connected_part(mesh, doc.roi, {v})));
    ImGui::EndDisabled();
    item_tooltip("Keep the part of the ROI connected to the selected vertex");
    ImGui::EndDisabled();
    same_line_if_fits(small_button_width("ROI = selection"));
    ImGui::BeginDisabled(doc.selection.empty());
    if (ImGui::SmallButton("ROI = selection"))
        out.emit(roi_set_command(doc.selection));
    ImGui::EndDisabled();
}

void roi_controls(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    const int nv = view.editor.rest().num_vertices();
    // Two lines whatever the region: the warning's line is kept when there is nothing to warn
    // about, so the buttons below stay where they are.
    // Said before the solve fails, counted as the solve counts (single anchors and the groups'
    // vertices; anchors_outside_roi, the same rule in `lap` and replay).
    const AnchorsOutsideRoi roi_check = anchors_outside_roi(doc);
    if (doc.roi.empty())
        ImGui::TextUnformatted("Region of interest: the whole mesh");
    else
        ImGui::Text("Region of interest: %d vertices", static_cast<int>(doc.roi.size()));
    if (roi_check.outside > 0) {
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "%d of %d anchors outside it",
                           roi_check.outside, roi_check.total);
    } else {
        ImGui::TextDisabled(doc.roi.empty() ? "(paint or set a region to limit the edit)"
                                            : "every anchor inside it");
    }

    tool_selector(ui.tools);
    // The brush settings are always drawn, greyed out unless the ROI brush is the tool.
    ImGui::BeginDisabled(ui.tools.tool != Tool::RoiBrush);
    ImGui::PushID("roi_brush");
    brush_radius_settings(ui.tools.roi_brush);
    ImGui::Checkbox("Erase (or the right button)", &ui.tools.brush_erase);
    ImGui::Checkbox("Through the mesh", &ui.tools.through);
    item_tooltip("The brush takes hidden vertices too");
    ImGui::PopID();
    ImGui::EndDisabled();
    roi_region_tools(view, ui, out);

    // Dijkstra ROI: the geodesic disk around a centre, re-applied when the radius is let go.
    PanelState& p = ui.panels;
    ImGui::TextUnformatted("Geodesic disk (Dijkstra):");
    ImGui::SetNextItemWidth(120);
    if (ImGui::InputInt("Centre", &p.dijkstra_center))
        p.dijkstra_center = std::clamp(p.dijkstra_center, -1, nv - 1);
    item_tooltip("A vertex id, or -1 for the selected vertex");
    const int center = pick_vertex(p.dijkstra_center, ui.selected_vertex, nv);
    ImGui::SameLine();
    if (center >= 0)
        ImGui::TextDisabled("vertex %d", center);
    else
        ImGui::TextDisabled("none selected");
    const double lo = 0.002, hi = 1.0;
    ImGui::SliderScalar("Radius", ImGuiDataType_Double, &p.dijkstra_radius, &lo, &hi, "%.3f",
                        ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    item_tooltip(
        "Along the surface, in units of the bounding-box diagonal; letting go of "
        "the slider sets the region");
    const bool released = ImGui::IsItemDeactivatedAfterEdit();
    ImGui::BeginDisabled(center < 0 || !view.geodesic_disk);
    const bool apply = ImGui::Button("Set ROI from disk");
    ImGui::EndDisabled();
    if ((apply || released) && center >= 0 && view.geodesic_disk) {
        const std::vector<int> disk =
            view.geodesic_disk(center, world_radius(p.dijkstra_radius, view.bbox_diagonal));
        if (!disk.empty())
            out.emit(roi_set_command(disk));
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(doc.roi.empty());
    if (ImGui::Button("Clear ROI"))
        out.emit(clear_roi_command());
    ImGui::EndDisabled();
}

const char* solver_phase_name(SolveStatus::Phase phase) {
    switch (phase) {
        case SolveStatus::Phase::Idle:
            return "idle";
        case SolveStatus::Phase::Preparing:
            return "factoring";
        case SolveStatus::Phase::Solving:
            return "solving";
    }
    return "?";
}

void figures(const EditorView& view, PanelState& panels) {
    const Editor& editor = view.editor;
    const SolveStatus status = editor.solve_status();
    if (status.phase == SolveStatus::Phase::Idle) {
        ImGui::Text("Solver: idle%s", editor.busy() ? " (work queued)" : "");
    } else {
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - status.since).count();
        ImGui::Text("Solver: %s for %.1f s", solver_phase_name(status.phase), s);
    }
    // A solve whose structure was already factored reports 0: say so, with the last real one.
    if (editor.last_prepare_ms() > 0) {
        panels.last_factor_ms = editor.last_prepare_ms();
        ImGui::Text("Factor (prepare): %.1f ms", editor.last_prepare_ms());
    } else if (panels.last_factor_ms > 0 && editor.last_solve_ms() > 0) {
        ImGui::Text("Factor: reused (last built in %.1f ms)", panels.last_factor_ms);
    } else {
        ImGui::TextUnformatted("Factor (prepare): -");
    }
    ImGui::Text("Solve: %.2f ms", editor.last_solve_ms());
    // Always one line (the layout stays put): the state's problem in red, or "none" greyed.
    // A long problem is clipped at the panel's edge; the tooltip has all of it.
    if (const std::string problem = editor.problem(); !problem.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "Problem: %s", problem.c_str());
        if (ImGui::IsItemHovered()) {
            ImGui::BeginTooltip();
            ImGui::PushTextWrapPos(480.0f);
            ImGui::TextUnformatted(problem.c_str());
            ImGui::PopTextWrapPos();
            ImGui::EndTooltip();
        }
    } else {
        ImGui::TextDisabled("Problem: none");
    }
    if (std::isfinite(editor.last_residual()))
        ImGui::Text("Residual: %.3g", editor.last_residual());
    else
        ImGui::TextUnformatted("Residual: -");
    item_tooltip(
        "|L V' - delta| / |delta|: how far the Laplacian coordinates of the result are from "
        "the rest pose's");

    // The energy plot's place is kept for the other methods (the panels below stay put).
    const float plot_height = 70;
    const std::vector<double>& energies = editor.last_energies();
    if (energies.empty()) {
        ImGui::TextDisabled("Energy: - (iterative methods only)");
        ImGui::Dummy(ImVec2(ImGui::GetContentRegionAvail().x, plot_height));
        return;
    }
    // Energies fall over orders of magnitude: plot log10 so the tail stays visible.
    const std::vector<double> logs = log10_values(energies);
    const auto [lo, hi] = finite_range(logs);
    std::vector<float> plot;
    for (const double v : logs)
        plot.push_back(static_cast<float>(std::isfinite(v) ? v : lo));
    // The count goes in the plot, so the line fits the panel whatever the numbers.
    ImGui::Text("ARAP energy: %.4g -> %.4g", energies.front(), energies.back());
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "log10 energy, %d iterations",
                  static_cast<int>(energies.size()));
    ImGui::PlotLines("##arap_energy", plot.data(), static_cast<int>(plot.size()), 0, overlay,
                     static_cast<float>(lo), static_cast<float>(hi),
                     ImVec2(ImGui::GetContentRegionAvail().x, plot_height));
}

}  // namespace

void deformation_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    // Method, iterations, tolerance, the constraints: from the option table.
    option_controls(OptionPanel::Deformation, doc, ui.panels, out);
    solve_controls(doc, out);
    anchor_kind_controls(doc, ui.selected_vertex, out);
    ImGui::Separator();
    roi_controls(view, ui, out);
    ImGui::Separator();
    figures(view, ui.panels);
}

}  // namespace lapedit::ui
