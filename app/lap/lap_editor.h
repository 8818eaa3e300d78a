#pragma once

//! \file `lap mesh [options]` without -batch: the same options as the first document's
//! program, as the editor's starting settings and commands (anchors, weights, method, ROI,
//! membrane, parameterization, fields and display options).

#include <vector>

#include "app/lap/lap_options.h"
#include "engine/edit/commands.h"

namespace lapedit::lap {

//! The deformation settings the options ask for (-umbrella, -anchor_weight, -method, ...).
DeformSettings editor_settings(const LapOptions& options);

//! The commands that put the editor where the options ask: anchors at their positions, the
//! ROI, then membrane / parameterization / function / curvature display. The mesh is needed to
//! resolve -roi and -input_function.
//! \throw InvalidInputException / IOException naming the option at fault.
std::vector<Command> editor_commands(const LapOptions& options, const Mesh& mesh);

}  // namespace lapedit::lap
