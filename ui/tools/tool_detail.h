#pragma once

//! \file Internal to ui/tools: this frame's pointer, read once from ImGui's IO, and the pieces
//! viewport_tools() dispatches to (camera drags, the select tool, brushes).

#include <optional>
#include <vector>

#include <imgui.h>

#include "engine/edit/selection.h"
#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui::detail {

//! The mouse this frame, in viewport framebuffer pixels.
struct Pointer {
    Eigen::Vector2d cursor = Eigen::Vector2d::Zero();
    bool valid = false;    //!< ImGui knows where the mouse is
    bool in_view = false;  //!< over the viewport rectangle
    //! Over the viewport and not wanted by ImGui: hover, wheel and new presses act.
    bool free = false;
    bool down[3] = {false, false, false};     //!< left, right, middle
    bool pressed[3] = {false, false, false};  //!< went down this frame
    bool ctrl = false, shift = false, alt = false;
    double wheel = 0;
    double slop = 3;          //!< click slop in framebuffer pixels
    double grab_radius = 10;  //!< handle grab radius in framebuffer pixels
};

Pointer read_pointer(const EditorView& view);

//! `text` at `at` (window units) over a dark box, readable on any background (overlays.cpp).
void backed_text(ImDrawList* draw, ImVec2 at, ImU32 colour, const char* text);

// ---- screen-space collection (brush.cpp) ----------------------------------------------------

//! x, y in viewport pixels of every row of V (NaN outside the clip depth range), as
//! Camera::project computes them, with the matrices formed once.
void project_all(const Camera& camera, const MatrixXd& V, std::vector<double>& xy);
//! Squared distance from q to the segment [a, b].
double segment_distance2(const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b);
//! Whether displayed vertex `v`, projected at `pixel`, is seen there (see vertex_visible).
bool visible_through(const EditorView& view, const Camera& camera, int v,
                     const Eigen::Vector2d& pixel);

// ---- vertex selection (selection_tools.cpp) -------------------------------------------------

//! A `select` command for `ids` combined with the current selection by `op`, unless that
//! changes nothing.
void emit_selection(const EditorView& view, UiActions& out, const std::vector<int>& ids,
                    SelectOp op);
//! A left (or right) press in the Region tool: a click, a box or lasso, or a selection brush.
void begin_region_press(const EditorView& view, UiState& ui, int button, const Pointer& p);
void continue_region_drag(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p);

//! view.pick at viewport pixel `p`, or nothing when the view has no picker.
std::optional<PickHit> pick_at(const EditorView& view, const Eigen::Vector2d& p);

// ---- camera (camera_controls.cpp) ----------------------------------------------------------

void begin_camera_drag(UiState& ui, CameraDrag::Mode mode, int button, const Eigen::Vector2d& from);
//! Follows the cursor while the drag's button is down; ends it on release.
void continue_camera_drag(UiState& ui, const Pointer& p);
//! Zoom about the surface point under the cursor (the target plane when there is none),
//! gliding (start_wheel_zoom).
void wheel_zoom(const EditorView& view, UiState& ui, const Pointer& p);
//! Starts a zoom of `notches` wheel steps about `point` (of the uv camera's view when `uv`),
//! first finishing one still gliding, and takes its first step.
void start_wheel_zoom(UiState& ui, bool uv, const Vector3d& point, double notches);
//! The next step of a gliding zoom, `seconds` after the last one.
void advance_wheel_zoom(UiState& ui, double seconds);

// ---- select tool (handle_drag.cpp) ---------------------------------------------------------

//! A left press in the Select tool (no Alt): a handle drag, a CTRL placement or a pending click.
void begin_select_press(const EditorView& view, UiState& ui, const Pointer& p);
void continue_handle_drag(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p);
//! A pending click: a click on release, an orbit once the cursor leaves the slop.
void continue_click(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p);

// ---- brushes (brush.cpp) -------------------------------------------------------------------

void begin_stroke(const EditorView& view, UiState& ui, int button, bool erase, const Pointer& p);
//! Collects under the brush along the cursor's path; emits the stroke's command on release.
void continue_stroke(const EditorView& view, UiState& ui, UiActions& out, const Pointer& p);
//! The brush settings of a brush tool (the ROI brush's for Select).
BrushSettings& brush_settings(ToolState& tools, Tool tool);
const BrushSettings& brush_settings(const ToolState& tools, Tool tool);

}  // namespace lapedit::ui::detail
