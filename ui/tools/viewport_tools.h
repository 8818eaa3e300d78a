#pragma once

//! \file Mouse and keyboard in the 3D view: camera (orbit, pan, zoom to cursor), picking,
//! handle drags, anchor placement, brushes, and the key bindings. Reads ImGui's IO (so the
//! GLFW backend and headless tests drive it the same way) and stays out of the way when ImGui
//! wants the mouse or keyboard.
//!
//! Mouse (Select tool): left-drag on empty space, or anywhere with Alt: orbit; right- or
//! middle-drag: pan; wheel: zoom about the surface point under the cursor. Click a vertex:
//! select it and add a handle there (select the anchor if it has one); shift-click: a fixed
//! anchor; drag a handle: live edit in the plane through it parallel to the screen; CTRL-drag
//! a vertex: place a handle at the release point. Brush tools: left-drag paints, right-drag
//! erases (ROI brush), middle-drag pans.

#include <vector>

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! Handles this frame's input over the viewport. Call between ImGui::NewFrame and Render,
//! after the panels (so io.WantCaptureMouse is up to date).
void viewport_tools(const EditorView& view, UiState& ui, UiActions& out);

//! Region tool (V): click a vertex to select it, shift-click adds, ctrl-click removes, a click
//! on empty space selects nothing; left-drag draws a box or a lasso (shift adds, ctrl removes);
//! as a brush, left-drag adds and right-drag (or ctrl) removes. Hidden vertices are left out
//! unless ToolState::through.
//!
//! The keys of the key table (ui/tools/key_bindings.h) for this frame: none while a text field
//! has focus or a dialog is open; while a menu is open only the chords (Ctrl+...); while a
//! group transform runs only its own keys.
void key_bindings(const EditorView& view, UiState& ui, UiActions& out);

//! Preset view `preset` (keys 1-6, View > Preset views), target and distance kept. Front looks
//! at the side the document opened on, squared to the nearest horizontal axis: a bare mesh opens
//! on a three-quarter view of its +Z side (the OpenGL / MeshLab convention, +Y up), so front
//! looks down -Z at it; a session's camera gives its own front.
void preset_view(UiState& ui, ViewPreset preset);

//! Applies what is left of a gliding wheel zoom at once (before the camera is recorded).
void finish_wheel_zoom(UiState& ui);

//! Home and View > Reset view: the 3D camera back to the one the document opened with (not the
//! last fit); in the uv view, the whole chart again. The one place that decides what "reset"
//! means, for every binding that resets.
void reset_view(const EditorView& view, UiState& ui);

//! Screen-space overlays of the tools (brush circle, brushed vertices, hovered vertex, the
//! CTRL-drag line) via ImGui's background draw list (panels stay on top).
void tool_overlays(const EditorView& view, const UiState& ui);

// ---- the geometry behind the tools (pure; tested on their own) ------------------------------

//! Mouse slop (window units): a press and release closer than this is a click.
inline constexpr double kClickSlop = 3.0;
//! A press this close (window units) to a handle marker grabs the handle.
inline constexpr double kHandleGrabRadius = 10.0;
//! Zoom factor per wheel notch (< 1: wheel up moves closer): 12 %, spread over a few frames.
inline constexpr double kWheelZoom = 0.88;

//! The point under viewport pixel (x, y) on the plane through `through` parallel to the view
//! plane: it projects to (x, y) and keeps the depth of `through`.
Vector3d point_on_view_plane(const Camera& camera, const Vector3d& through, double x, double y);

//! The vertex of the anchor of `kind` whose marker (drawn at its target) projects nearest to
//! `cursor` (viewport pixels) and within `radius` pixels, or -1. Markers off the depth range
//! do not count.
int handle_near_cursor(const Document& doc, const Camera& camera, const Eigen::Vector2d& cursor,
                       double radius, AnchorKind kind = AnchorKind::Handle);

//! Whether displayed vertex `v` is seen through its own pixel: the pick there misses, or hits a
//! face around `v`, or hits no nearer than `v` less a depth tolerance of 1e-4 bounding-box
//! diagonals (round-off of the projection and of the ray; far below a feature size).
bool vertex_visible(const EditorView& view, const Camera& camera, int v);

//! The screen-space brush: the visible vertices whose projection lies within `radius` pixels of
//! the segment from `from` to `to` (viewport pixels; from == to is a single stamp), ascending.
//! The vertices whose projection lies in the rectangle with corners `a` and `b` (viewport
//! pixels), visible unless `through`, ascending.
std::vector<int> box_select_vertices(const EditorView& view, const Camera& camera,
                                     const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                     bool through);

//! The vertices whose projection lies inside `polygon` (viewport pixels, closed, even-odd),
//! visible unless `through`, ascending.
std::vector<int> lasso_select_vertices(const EditorView& view, const Camera& camera,
                                       const std::vector<Eigen::Vector2d>& polygon, bool through);

std::vector<int> screen_brush_vertices(const EditorView& view, const Camera& camera,
                                       const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                       double radius);

}  // namespace lapedit::ui
