#pragma once

//! \file The commands the panels emit, built from panel inputs by pure functions (no ImGui),
//! so what a button sends is tested without a window. Each returns a command that
//! apply_command accepts for any valid input; docs/session-format.md documents them.

#include <string>
#include <vector>

#include "engine/edit/commands.h"
#include "ui/panels/panel_state.h"

namespace lapedit::ui {

// The settings commands are option_command's (engine/edit/command_types.h), one per option row.
Command update_command();
Command reset_command();
Command clear_anchors_command();
//! `apply_shape_as_rest`: the current shape becomes the rest pose.
Command apply_shape_as_rest_command();
//! `roi_set`: exactly these vertices.
Command roi_set_command(const std::vector<int>& vertices);
Command clear_roi_command();
Command clear_function_command();

//! A radius given in units of the bounding-box diagonal, in world units.
double world_radius(double relative, double bbox_diagonal);

//! The vertex `preferred` if it is a vertex of a #V-vertex mesh, else `selected` if it is
//! one, else `fallback` (-1: none).
int pick_vertex(int preferred, int selected, int num_vertices, int fallback = -1);

//! `set_anchor`: the anchor on `vertex` becomes a handle or a fixed anchor.
Command set_anchor_kind_command(int vertex, AnchorKind kind);

//! `membrane` as the membrane panel (and the `m` key) asks for it: over the anchors when there
//! are any (the Editor fixes them), else over `panels.membrane_count` random vertices drawn
//! with `panels.membrane_seed`.
MembraneCommand membrane_command(const PanelState& panels, bool has_anchors);
//! `membrane` inside the geodesic disk of `radius` (world units) around `center`.
MembraneCommand membrane_region_command(int center, double radius);

//! `parameterize` with `panels.parameterize_method` cut at `vertex`; harmonic maps add the
//! boundary shape.
Command parameterize_command(const PanelState& panels, int vertex);

//! `set_view` with the 3D / uv mode and the checker texture.
Command set_view_command(bool uv_view, bool checker);

//! `show_field` for every setting of `field` that matters to its kind and range mode: the
//! index for an eigenvector, `interpolate` for the painted function, `percentile` or `min` and
//! `max` for those range modes. Applying it makes the document's FieldSettings equal `field` in
//! those settings.
Command show_field_command(const FieldSettings& field);
//! Whether show_field_command(field) would be accepted (percentile in [0, 50), a manual range
//! with min < max, a non-negative index); a panel offers to apply only then.
bool valid_field_settings(const FieldSettings& field);

}  // namespace lapedit::ui
