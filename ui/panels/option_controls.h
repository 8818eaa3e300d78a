#pragma once

//! \file The deformation options' widgets, drawn from their rows of deform_options(): a
//! checkbox per flag, a slider per number, radio buttons per choice. A new option's row gives
//! it its widget here, with nothing to write in the panels.

#include "engine/edit/deform_options.h"
#include "ui/actions.h"
#include "ui/panels/panel_state.h"

namespace lapedit::ui {

//! The widgets of `panel`'s options (option_widgets), in the table's order; a change emits
//! option_command. Greyed-out widgets (an option the method does not read) are still drawn,
//! so the lines below them keep their place.
void option_controls(OptionPanel panel, const Document& doc, PanelState& panels, UiActions& out);

}  // namespace lapedit::ui
