#include "ui/panels/option_controls.h"

#include <algorithm>
#include <string>
#include <variant>

#include <imgui.h>

#include "engine/edit/editing_methods.h"
#include "ui/panels/plots.h"

namespace lapedit::ui {

namespace {

// The number a slider shows: the setting, or (unset) the default of the method in effect, else
// of the first method that reads it.
double shown_number(const DeformOption& o, const DeformSettings& s, const EditingMethodDef& def) {
    const OptionValue v = o.get(s);
    if (const double* d = std::get_if<double>(&v))
        return *d;
    if (const int* i = std::get_if<int>(&v))
        return *i;
    if (const MethodOption* m = def.option(o.id))
        return m->default_value;
    for (const EditingMethodDef& other : editing_methods()) {
        if (const MethodOption* m = other.option(o.id))
            return m->default_value;
    }
    return 0;
}

}  // namespace

void option_controls(OptionPanel panel, const Document& doc, PanelState& panels, UiActions& out) {
    const DeformSettings& s = doc.deform;
    const EditingMethodDef& def = editing_method(resolve_editing_method(s, !doc.roi.empty()));
    for (const DeformOption* o : option_widgets(panel)) {
        const OptionWidget& w = o->widget;
        const bool grey = w.grey_unless_read && !def.option(o->id);
        DeformSettings next = s;
        bool changed = false;
        ImGui::PushID(o->name);
        ImGui::BeginDisabled(grey);
        switch (o->kind) {
            case OptionKind::Bool: {
                bool value = std::get<bool>(o->get(s));
                if (ImGui::Checkbox(w.label, &value)) {
                    o->set(next, value);
                    changed = true;
                }
                break;
            }
            case OptionKind::Int: {
                SliderDraft& draft = panels.option_drafts[o->id];
                const int most = static_cast<int>(std::min(w.slider_max, o->max));
                if (slider_int_on_release(w.label, draft, std::get<int>(o->get(s)),
                                          static_cast<int>(w.slider_min), most)) {
                    o->set(next, static_cast<int>(draft.value));
                    changed = true;
                }
                break;
            }
            case OptionKind::Double: {
                SliderDraft& draft = panels.option_drafts[o->id];
                const ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp |
                                               (w.logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
                if (slider_on_release(w.label, draft, shown_number(*o, s, def), w.slider_min,
                                      w.slider_max, w.format, flags)) {
                    // Inside the row's range whatever the slider gave (the command is refused
                    // outside it).
                    const double v = std::clamp(draft.value, o->min, o->max);
                    o->set(next, v);
                    changed = !(o->above_min && v <= o->min);
                }
                break;
            }
            case OptionKind::Choice: {
                ImGui::TextUnformatted(w.label);
                const std::vector<std::string> names = o->choices();
                const std::string current = std::get<std::string>(o->get(s));
                for (size_t i = 0; i < names.size() && i < w.choice_labels.size(); ++i) {
                    if (i > 0)
                        ImGui::SameLine();
                    if (ImGui::RadioButton(w.choice_labels[i].c_str(), current == names[i]) &&
                        current != names[i]) {
                        o->set(next, names[i]);
                        changed = true;
                    }
                }
                // The method's radios tell what the method in effect does.
                if (o->id == DeformOptionId::Method && ImGui::IsItemHovered())
                    ImGui::SetTooltip("%s", def.summary);
                break;
            }
        }
        if (w.tooltip)
            item_tooltip(w.tooltip);
        ImGui::EndDisabled();
        ImGui::PopID();
        if (changed && !grey)
            out.emit(option_command(next, o->id));
    }
}

}  // namespace lapedit::ui
