// The Groups panel: the selection (its tools and actions) and the region constraints made from
// it — list, rename, delete, select, recolour, show or hide, switch kind — with the active
// group's translation, rotation and scale as fields. Every change is one command.
#include <algorithm>
#include <cstring>
#include <string>

#include <imgui.h>

#include "ui/panels/group_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

namespace {

void selection_controls(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    const Mesh& mesh = view.editor.rest();
    ImGui::Text("Selection: %d vertices", static_cast<int>(doc.selection.size()));
    if (ImGui::RadioButton("Select (V)", ui.tools.tool == Tool::Region))
        ui.tools.tool = Tool::Region;
    item_tooltip("The Region tool: select vertices, to make groups of them");
    const char* shapes[] = {"Box", "Lasso", "Brush"};
    for (int k = 0; k < 3; ++k) {
        same_line_if_fits(radio_button_width(shapes[k]));
        if (ImGui::RadioButton(shapes[k], static_cast<int>(ui.tools.select_shape) == k)) {
            ui.tools.select_shape = static_cast<SelectShape>(k);
            ui.tools.tool = Tool::Region;
        }
    }
    ImGui::Checkbox("Through the mesh", &ui.tools.through);
    item_tooltip("Box, lasso and brushes take hidden vertices too");
    if (ui.tools.select_shape == SelectShape::Brush) {
        ImGui::PushID("select_brush");
        brush_radius_settings(ui.tools.select_brush);
        ImGui::PopID();
    }
    struct Action {
        const char* label;
        SelectionAction action;
        const char* tip;
    };
    static const Action actions[] = {
        {"All", SelectionAction::All, "Ctrl+A"},       {"None", SelectionAction::None, "Alt+A"},
        {"Invert", SelectionAction::Invert, "Ctrl+I"}, {"Grow", SelectionAction::Grow, "Ctrl+="},
        {"Shrink", SelectionAction::Shrink, "Ctrl+-"},
    };
    for (const Action& a : actions) {
        if (&a != actions)
            ImGui::SameLine();
        if (ImGui::SmallButton(a.label))
            out.emit_if(select_command(doc, apply_selection_action(mesh, doc, a.action)));
        item_tooltip(a.tip);
    }
    const int conflict = selection_conflict(doc);
    ImGui::BeginDisabled(doc.selection.empty() || conflict >= 0);
    if (ImGui::Button("Selection -> handle group (Ctrl+G)")) {
        ui.active_group = doc.next_group_id;
        out.emit_if(group_from_selection_command(doc, AnchorKind::Handle));
    }
    if (ImGui::Button("Selection -> fixed group (Ctrl+Shift+G)")) {
        ui.active_group = doc.next_group_id;
        out.emit_if(group_from_selection_command(doc, AnchorKind::Fixed));
    }
    ImGui::EndDisabled();
    // Always one line, so the group rows below never move with the selection.
    if (conflict >= 0) {
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "vertex %d is anchored or grouped",
                           conflict);
    } else {
        ImGui::TextDisabled("a group takes only free vertices");
    }
}

//! `text` cut to fit `width` with "..." at the end (whole when it fits).
std::string fit_text(std::string text, float width) {
    if (ImGui::CalcTextSize(text.c_str()).x <= width)
        return text;
    while (!text.empty() && ImGui::CalcTextSize((text + "...").c_str()).x > width)
        text.pop_back();
    return text + "...";
}

void group_row(const EditorView& view, UiState& ui, UiActions& out, const Group& g) {
    ImGui::PushID(g.id);
    bool shown = g.shown;
    if (ImGui::Checkbox("##shown", &shown))
        out.emit(SetGroupCommand{.group = g.id, .shown = shown});
    item_tooltip("Shown");
    const float gap = ImGui::GetStyle().ItemInnerSpacing.x;
    ImGui::SameLine(0.0f, gap);
    float colour[3] = {g.colour.x(), g.colour.y(), g.colour.z()};
    ImGui::ColorEdit3("##colour", colour, ImGuiColorEditFlags_NoInputs);
    if (ImGui::IsItemDeactivatedAfterEdit())
        out.emit(SetGroupCommand{.group = g.id,
                                 .colour = to_point(Vector3d(colour[0], colour[1], colour[2]))});
    ImGui::SameLine(0.0f, gap);
    // The name takes what the three buttons leave; a name too long for it ends in "..." (the
    // tooltip has it whole).
    const char* kind_button = g.kind == AnchorKind::Handle ? "fix" : "free";
    const float buttons = small_button_width(kind_button) + small_button_width("sel") +
                          small_button_width("x") + 3.0f * gap;
    const float width = std::max(40.0f, ImGui::GetContentRegionAvail().x - buttons);
    const char* kind = g.kind == AnchorKind::Handle ? "handle" : "fixed";
    char full[200];
    std::snprintf(full, sizeof full, "%s (%s, %d)", g.name.c_str(), kind,
                  static_cast<int>(g.vertices.size()));
    const std::string label = fit_text(full, width - ImGui::GetStyle().FramePadding.x) + "##name";
    if (ImGui::Selectable(label.c_str(), ui.active_group == g.id, 0, ImVec2(width, 0)))
        ui.active_group = g.id;
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("group %d: %s, %s, %d vertices", g.id, g.name.c_str(), kind,
                          static_cast<int>(g.vertices.size()));
    }
    ImGui::SameLine(0.0f, gap);
    if (ImGui::SmallButton(kind_button))
        out.emit(SetGroupCommand{
            .group = g.id,
            .kind = g.kind == AnchorKind::Handle ? AnchorKind::Fixed : AnchorKind::Handle});
    item_tooltip("Switch between handle and fixed");
    ImGui::SameLine(0.0f, gap);
    if (ImGui::SmallButton("sel"))
        out.emit_if(select_command(view.doc(), g.vertices));
    item_tooltip("Select its vertices");
    ImGui::SameLine(0.0f, gap);
    if (ImGui::SmallButton("x")) {
        out.emit(remove_group_command(g.id));
        if (ui.active_group == g.id)
            ui.active_group = -1;
    }
    item_tooltip("Delete");
    ImGui::PopID();
}

//! The active group's name and transform fields (about its rest centroid).
void active_group_fields(const EditorView& view, UiState& ui, UiActions& out, const Group& g) {
    ImGui::PushID("active");
    char name[128];
    std::snprintf(name, sizeof name, "%s", g.name.c_str());
    ImGui::InputText("Name", name, sizeof name);
    if (ImGui::IsItemDeactivatedAfterEdit() && g.name != name)
        out.emit(SetGroupCommand{.group = g.id, .name = std::string(name)});

    const Vector3d pivot = group_rest_centroid(g, view.editor.rest().positions());
    AffineParts parts = decompose_affine(g.affine, pivot);
    bool edited = false;
    ImGui::InputScalarN("Translate", ImGuiDataType_Double, parts.translate.data(), 3, nullptr,
                        nullptr, "%.4g");
    edited |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::InputScalarN("Axis", ImGuiDataType_Double, parts.axis.data(), 3, nullptr, nullptr,
                        "%.3g");
    edited |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::InputDouble("Degrees", &parts.degrees, 0, 0, "%.3f");
    edited |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::InputScalarN("Scale", ImGuiDataType_Double, parts.scale.data(), 3, nullptr, nullptr,
                        "%.4g");
    edited |= ImGui::IsItemDeactivatedAfterEdit();
    item_tooltip("Scale, then rotate, about the rest centroid, then translate");
    const bool valid = parts.axis.norm() > 1e-12 && (parts.scale.array() != 0).all() &&
                       parts.translate.allFinite() && std::isfinite(parts.degrees);
    if (edited && valid)
        out.emit(transform_group_command(g.id, parts, pivot));
    if (ImGui::SmallButton("Reset transform"))
        out.emit(transform_group_command(g.id, Affine34d::Identity()));
    ImGui::SameLine();
    ImGui::TextDisabled("G / R / S in the view");

    // The gizmo: what a drag on its axes does, its axes, and where its pivot sits.
    const char* kinds[] = {"Move", "Rotate", "Scale"};
    ImGui::TextUnformatted("Gizmo drag:");
    for (int k = 0; k < 3; ++k) {
        ImGui::SameLine();
        const GizmoMode mode = static_cast<GizmoMode>(k + 1);
        if (ImGui::RadioButton(kinds[k], ui.tools.gizmo_kind == mode))
            ui.tools.gizmo_kind = mode;
    }
    ImGui::Checkbox("Local axes", &ui.tools.gizmo_local);
    item_tooltip("The group's own axes (its rotation) instead of the world's");
    ImGui::InputScalarN("Pivot offset", ImGuiDataType_Double, ui.tools.pivot_offset.data(), 3,
                        nullptr, nullptr, "%.4g");
    item_tooltip("Added to the group's centroid: where the gizmo rotates and scales about");
    if (!ui.tools.pivot_offset.allFinite())
        ui.tools.pivot_offset.setZero();
    ImGui::PopID();
}

}  // namespace

void groups_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    selection_controls(view, ui, out);
    ImGui::Separator();
    if (doc.groups.empty()) {
        ImGui::TextDisabled("No groups: select vertices, then Ctrl+G");
        return;
    }
    if (doc.find_group(ui.active_group) < 0)
        ui.active_group = -1;
    for (const Group& g : doc.groups)
        group_row(view, ui, out, g);
    if (ui.active_group >= 0) {
        ImGui::Separator();
        active_group_fields(view, ui, out, doc.groups[doc.find_group(ui.active_group)]);
    }
}

}  // namespace lapedit::ui
