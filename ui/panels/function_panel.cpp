#include <cmath>

#include <imgui.h>

#include "ui/panels/panel_commands.h"
#include "ui/panels/panels.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

void function_panel(const EditorView& view, UiState& ui, UiActions& out) {
    const Document& doc = view.doc();
    tool_selector(ui.tools);

    BrushSettings& brush = ui.tools.function_brush;
    ImGui::PushID("function_brush");
    // The brush value is a tool setting, not a command: it lands in the paint_function
    // command of each stroke.
    ImGui::InputDouble("Value", &brush.value, 0.1, 1.0, "%.4g");
    if (!std::isfinite(brush.value))
        brush.value = 0;
    brush_radius_settings(brush);
    ImGui::PopID();
    // Every line is always there (only its text or state changes), so nothing below moves
    // under the cursor when the tool or the shown field changes.
    ImGui::TextDisabled(ui.tools.tool == Tool::FunctionBrush ? "painting (left button)"
                                                             : "choose Function brush to paint");

    int painted = 0;
    if (doc.function_values) {
        for (const double v : *doc.function_values)
            painted += std::isfinite(v);
    }
    ImGui::Text("%d vertices painted", painted);

    const bool shown = doc.field.kind == FieldKind::Function;
    FieldSettings f = doc.field;
    f.kind = FieldKind::Function;
    bool raw = !doc.field.interpolate;
    if (ImGui::Checkbox("Show raw values (no interpolation)", &raw)) {
        f.interpolate = !raw;
        out.emit(show_field_command(f));
    }
    ImGui::TextDisabled("unpainted: magenta (in no colormap)");
    ImGui::BeginDisabled(shown);
    if (ImGui::Button(raw ? "Show painted values" : "Show interpolated function"))
        out.emit(show_field_command(f));
    ImGui::EndDisabled();
    ImGui::BeginDisabled(!doc.function_values);
    if (ImGui::Button("Clear function"))
        out.emit(clear_function_command());
    ImGui::EndDisabled();
}

}  // namespace lapedit::ui
