#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <imgui.h>

#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

namespace {

// Eigenvectors the index slider offers (the editor computes max(index + 1, 10) of them).
constexpr int kMaxEigenIndex = 49;

// Emits `f` if show_field would accept it, else says why in the status line.
void apply(const FieldSettings& f, UiState& ui, UiActions& out) {
    if (valid_field_settings(f))
        out.emit(show_field_command(f));
    else
        ui.status = "Fields: the range needs min < max";
}

void field_choice(const Document& doc, UiState& ui, UiActions& out) {
    struct Choice {
        const char* label;
        FieldKind kind;
    };
    static const Choice choices[] = {
        {"None", FieldKind::None},
        {"Mean curvature (cotangent)", FieldKind::MeanCurvature},
        {"Signed mean curvature", FieldKind::SignedMeanCurvature},
        {"Mean curvature (naive)", FieldKind::NaiveCurvature},
        {"Painted function", FieldKind::Function},
        {"Laplacian eigenvector", FieldKind::Eigenvector},
        {"Parameterization distortion", FieldKind::Distortion},
    };
    const char* current = "?";
    for (const Choice& c : choices) {
        if (c.kind == doc.field.kind)
            current = c.label;
    }
    if (ImGui::BeginCombo("Field", current)) {
        for (const Choice& c : choices) {
            if (ImGui::Selectable(c.label, c.kind == doc.field.kind) && c.kind != doc.field.kind) {
                apply(with_field_kind(doc.field, c.kind), ui, out);
            }
        }
        ImGui::EndCombo();
    }
}

void eigen_controls(const Document& doc, UiState& ui, UiActions& out) {
    FieldSettings f = doc.field;
    if (slider_int_on_release("Index", ui.panels.eigen_index, f.eigen_index, 0, kMaxEigenIndex)) {
        f.eigen_index = static_cast<int>(ui.panels.eigen_index.value);
        apply(f, ui, out);
    }
    // The spectrum's box and its two lines are drawn before the eigen-solve finishes too, so
    // the controls below keep their place when it does.
    const ImVec2 size(ImGui::GetContentRegionAvail().x, 90);
    if (!doc.eigenvalues) {
        series_plot("spectrum", {}, -1, size);
        ImGui::TextDisabled("spectrum: computed with the eigenvector");
        ImGui::TextUnformatted("");
        return;
    }
    const VectorXd& lambda = *doc.eigenvalues;
    const std::vector<double> values(lambda.data(), lambda.data() + lambda.size());
    const int clicked = series_plot("spectrum", values, f.eigen_index, size);
    if (clicked >= 0 && clicked != f.eigen_index) {
        f.eigen_index = clicked;
        apply(f, ui, out);
    }
    if (f.eigen_index < lambda.size())
        ImGui::Text("lambda[%d] = %.6g", f.eigen_index, lambda[f.eigen_index]);
    else
        ImGui::TextDisabled("lambda[%d]: computed when shown", f.eigen_index);
    ImGui::TextDisabled("%d eigenvalues; click one to show it", static_cast<int>(lambda.size()));
}

void colormap_choice(const Document& doc, UiState& ui, UiActions& out) {
    if (ImGui::BeginCombo("Colormap", colormap_name(doc.field.colormap).data())) {
        for (const auto& [map, name] : colormap_names()) {
            if (ImGui::Selectable(name, map == doc.field.colormap) && map != doc.field.colormap) {
                FieldSettings f = doc.field;
                f.colormap = map;
                apply(f, ui, out);
            }
        }
        ImGui::EndCombo();
    }
}

void range_controls(const Document& doc, UiState& ui, UiActions& out) {
    const FieldSettings& cur = doc.field;
    struct Choice {
        const char* label;
        RangeMode mode;
    };
    static const Choice choices[] = {
        {"Auto", RangeMode::Auto},
        {"Percentile", RangeMode::Percentile},
        {"Manual", RangeMode::Manual},
    };
    ImGui::TextUnformatted("Range:");
    for (const Choice& c : choices) {
        ImGui::SameLine();
        if (ImGui::RadioButton(c.label, cur.range == c.mode) && cur.range != c.mode) {
            FieldSettings f = cur;
            f.range = c.mode;
            // Manual starts from the range on screen, so switching does not change colours.
            if (c.mode == RangeMode::Manual && doc.field_values) {
                update_field_range(ui.panels.field_range, doc.field_values, cur);
                std::tie(f.min, f.max) = ui.panels.field_range.shown;
            }
            apply(f, ui, out);
        }
    }
    PanelState& p = ui.panels;
    if (cur.range == RangeMode::Percentile) {
        const bool commit = slider_on_release("Clip %", p.percentile, cur.percentile, 0.0, 49.0,
                                              "%.1f", ImGuiSliderFlags_AlwaysClamp);
        item_tooltip("Percent of the values left out at each end (robust to a few spikes)");
        if (commit) {
            FieldSettings f = cur;
            f.percentile = p.percentile.value;
            apply(f, ui, out);
        }
    }
    if (cur.range == RangeMode::Manual) {
        if (input_on_release("Min", p.range_min, cur.min)) {
            FieldSettings f = cur;
            f.min = p.range_min.value;
            apply(f, ui, out);
        }
        if (input_on_release("Max", p.range_max, cur.max)) {
            FieldSettings f = cur;
            f.max = p.range_max.value;
            apply(f, ui, out);
        }
    }
}

void range_display(const EditorView& view, FieldRangeCache& cache) {
    const Document& doc = view.doc();
    if (doc.field.kind == FieldKind::None)
        return;
    if (!doc.field_values) {
        if (view.editor.busy())
            ImGui::TextDisabled("computing the field ...");
        else if (doc.field.kind == FieldKind::Function)
            ImGui::TextDisabled("no values: paint some first");
        else if (doc.field.kind == FieldKind::Distortion)
            ImGui::TextDisabled("no values: parameterize first");
        else
            ImGui::TextDisabled("no values");
        return;
    }
    update_field_range(cache, doc.field_values, doc.field);
    // The numbers the renderer maps to the colormap's ends.
    ImGui::Text("Colours span [%.4g, %.4g]", cache.shown.first, cache.shown.second);
    const int n = static_cast<int>(doc.field_values->size());
    if (cache.finite > 0)
        ImGui::TextDisabled("values in [%.4g, %.4g]", cache.lo, cache.hi);
    if (cache.finite < n)
        ImGui::TextDisabled("%d vertices without a value", n - cache.finite);
}

}  // namespace

void fields_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    field_choice(doc, ui, out);
    if (doc.field.kind == FieldKind::Eigenvector)
        eigen_controls(doc, ui, out);
    colormap_choice(doc, ui, out);
    range_controls(doc, ui, out);
    range_display(view, ui.panels.field_range);
}

}  // namespace lapedit::ui
