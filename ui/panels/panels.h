#pragma once

//! \file The editor's panels: each draws its widgets (inside a collapsing section of the side
//! window that draw_editor_ui makes) from an EditorView and the UiState, and emits what the
//! person asked for into UiActions. None calls a solver or GL.

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! Main menu bar: File (open/save mesh and session, recent files, screenshot, quit), Edit
//! (undo/redo), View (panels, help, camera presets).
void main_menu(const EditorView& view, UiState& ui, UiActions& out);
//! The file browser popup (opened by the menu) and the recovery offer.
void file_dialogs(const EditorView& view, UiState& ui, UiActions& out);
//! The selection (tools, all / none / invert / grow / shrink) and the groups made from it: list,
//! rename, delete, select, recolour, show, switch kind, and the active group's transform.
void groups_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Umbrella / cotangent, anchor weight.
void weights_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Method, iterations, constraints, ROI (brush, Dijkstra), live or SPACE, figures, ARAP energy.
void deformation_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Membrane over the anchors, random points, or a geodesic disk.
void membrane_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Method, cut, checker and 2D uv view, flipped triangles, distortion histogram.
void parameterization_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Function brush, values, interpolate or raw.
void function_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Mean curvature, eigenvectors (index, spectrum), colormap, range.
void fields_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Mesh statistics and the solver's state.
void info_panel(const EditorView& view, UiState& ui, UiActions& out);
//! Controls reference (mouse, keys).
void help_window(const EditorView& view, UiState& ui);
//! Edit -> Undo History: the steps in words, the present marked; a click walks to that step.
void undo_history_window(const EditorView& view, UiState& ui, UiActions& out);
//! Solver progress with elapsed time and a Cancel button for the work in flight, status line,
//! errors.
void status_bar(const EditorView& view, UiState& ui, UiActions& out);

}  // namespace lapedit::ui
