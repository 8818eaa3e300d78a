#pragma once

//! \file The group gizmo: moving, rotating and scaling a group about a pivot with the mouse or
//! the keys (Blender's G, R, S, then X/Y/Z to lock an axis — twice for the group's own axes —
//! Shift+X/Y/Z for the plane normal to it, typed numbers for exact values, Enter or a click to
//! confirm, Esc or the right button to cancel). The maths are pure functions over the camera,
//! tested on their own; gizmo_tool.cpp turns input into GizmoDrag changes, previews and one
//! `transform_group` command.

#include <optional>
#include <string>

#include "engine/edit/groups.h"
#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! On-screen length (window units) of the gizmo's axes.
inline constexpr double kGizmoAxisLength = 80.0;
//! A press this close (window units) to an axis or the centre grabs it.
inline constexpr double kGizmoGrabRadius = 8.0;

//! World direction of axis k (0 x, 1 y, 2 z) of the drag: world, or the rotation of `start`.
Vector3d gizmo_axis(const GizmoDrag& drag, int k);

//! The world-space map (about drag.pivot) the drag gives with the cursor at `cursor` (viewport
//! pixels):
//! - translate free: the pivot follows the cursor in the plane through it parallel to the view;
//!   along an axis: the point of the axis line nearest the cursor's ray; in a plane: where the
//!   cursor's ray meets the plane through the pivot normal to `axis`;
//! - rotate: by the screen angle swept about the pivot's projection, about the view axis (free)
//!   or the locked axis (the sense that follows the cursor); trackball: 180° per viewport height
//!   about the screen axis perpendicular to the motion;
//! - scale: by the ratio of the cursor's distances to the pivot's projection, uniform, along the
//!   axis, or in the plane normal to it.
//! Degenerate input (the cursor on the pivot, an axis seen end on) gives the identity.
Affine34d gizmo_delta(const Camera& camera, const GizmoDrag& drag, const Eigen::Vector2d& cursor);

//! The map for a typed value: a distance along the axis (x when free), degrees about the axis
//! (the view axis when free), or a scale factor (uniform when free).
Affine34d gizmo_typed_delta(const Camera& camera, const GizmoDrag& drag, double value);

//! The typed text as a number ("" or "-" or "." are none).
std::optional<double> parse_typed(const std::string& typed);

//! The group's map the drag gives now: start followed by the typed or the cursor's delta.
Affine34d gizmo_result(const Camera& camera, const GizmoDrag& drag);

//! Where the gizmo of `group` sits: its rest centroid under its current map, plus `offset`.
Vector3d group_pivot(const EditorView& view, const Group& group, const Vector3d& offset);

//! Starts a gizmo transform of the active group in `mode` with the keys (G, R, S) or a drag.
//! Returns false when there is no active group.
bool begin_gizmo(const EditorView& view, UiState& ui, GizmoMode mode, bool from_keys,
                 const Eigen::Vector2d& cursor);

//! begin_gizmo from the keys: the cursor drives it from where it is (the viewport's centre
//! when it is outside).
bool begin_gizmo_from_keys(const EditorView& view, UiState& ui, GizmoMode mode);

// The keys of a transform in progress (the Transform scope of the key table).
//! Previews the transform as it is now.
void gizmo_preview(const UiState& ui, UiActions& out);
//! Ends it with one transform_group.
void gizmo_confirm(UiState& ui, UiActions& out);
//! Ends it with nothing changed.
void gizmo_cancel(UiState& ui, UiActions& out);
//! X/Y/Z: locks axis k (0..2); the same axis again toggles world and local, a third time frees
//! it. `plane`: the plane normal to it instead (Shift; not for rotations).
void gizmo_lock_axis(UiState& ui, int k, bool plane);
//! G, R, S during a transform: another mode; R while rotating toggles the trackball.
void gizmo_switch_mode(UiState& ui, GizmoMode mode);
//! A typed value's character: a digit, '.', '-' (toggles the sign) or '\b' (deletes the last
//! one). Returns whether the value changed.
bool gizmo_type(UiState& ui, char c);

//! Mouse while a gizmo transform is active, or a press on the gizmo's handles. Returns true
//! when the gizmo took the mouse this frame.
bool gizmo_mouse(const EditorView& view, UiState& ui, UiActions& out);

//! Draws the active group's gizmo (axes, centre, the locked axis) on the background list.
void gizmo_overlay(const EditorView& view, const UiState& ui);

}  // namespace lapedit::ui
