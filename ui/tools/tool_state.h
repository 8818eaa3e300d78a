#pragma once

//! \file What the viewport tools remember between frames (part of UiState).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/edit/selection.h"
#include "engine/geometry/core/types.h"
#include "engine/render/camera.h"

namespace lapedit::ui {

enum class Tool {
    Select,         //!< click: handle; shift-click: fixed anchor; drag a handle: live edit
    RoiBrush,       //!< paint (erase with the right button) the region of interest
    FunctionBrush,  //!< paint function values, then interpolate harmonically
    Region,         //!< select vertices: click, box, lasso or brush (the groups' selection)
};

//! What a left-drag does in the Region tool.
enum class SelectShape { Box, Lasso, Brush };

//! A press in the Region tool: a click until the cursor leaves the slop, then a box or lasso.
struct SelectionDrag {
    bool active = false;
    bool dragging = false;        //!< left the click slop: a box or lasso, not a click
    SelectOp op = SelectOp::Set;  //!< set; add with shift; remove with ctrl
    int button = 0;
    //! Viewport pixels: the press, then (lasso) every cursor position; a box uses the first
    //! and the last.
    std::vector<Eigen::Vector2d> path;
};

struct BrushSettings {
    //! Screen-space radius in window units (what the person sees; ×pixel_scale on HiDPI).
    float radius_pixels = 25.0f;
    bool geodesic = false;          //!< radius along the surface instead of on the screen
    double radius_geodesic = 0.05;  //!< in units of the bounding-box diagonal
    double value = 1.0;             //!< function brush: the value painted
};

//! A drag on a handle (or a CTRL-drag placing a new anchor), in the plane through the handle
//! parallel to the screen.
struct DragState {
    bool active = false;
    bool placing = false;  //!< CTRL-drag: the anchor is added at the release point
    int vertex = -1;
    Vector3d start = Vector3d::Zero();   //!< the target when the drag began
    Vector3d target = Vector3d::Zero();  //!< where the handle is now
    double grab_x = 0, grab_y = 0;       //!< cursor (framebuffer pixels) at the start
    double last_x = 0, last_y = 0;       //!< cursor at the last frame (previews only on motion)
    //! The cursor went farther than the click slop: on release this is a move, not a click.
    bool moved = false;
    //! The other selected anchors, dragged along by the same offset, and their targets at the
    //! start (empty unless the grabbed anchor is selected with others).
    std::vector<int> others;
    std::vector<Vector3d> others_start;
};

//! A camera drag (orbit, pan) in progress.
struct CameraDrag {
    enum class Mode { None, Orbit, Pan } mode = Mode::None;
    double last_x = 0, last_y = 0;  //!< viewport framebuffer pixels
    int button = 0;                 //!< the mouse button that holds it
};

//! A left press that is a click until the cursor leaves the click slop (then it orbits).
struct PendingClick {
    bool active = false;
    bool shift = false;
    int vertex = -1;  //!< picked at the press; -1 on empty space
    double x = 0, y = 0;
};

//! A brush stroke in progress: one command on release. The per-vertex caches are valid for
//! one camera pose and one set of displayed positions; they are rebuilt when either changes.
struct BrushStroke {
    bool active = false;
    Tool tool = Tool::RoiBrush;  //!< the tool that began it (a key may switch tools meanwhile)
    bool erase = false;
    int button = 0;
    double last_x = 0, last_y = 0;  //!< viewport framebuffer pixels
    //! Per vertex: 0 not yet tested, 1 collected, 2 tested hidden (screen mode only).
    std::vector<std::uint8_t> state;
    //! Screen mode: x, y of every vertex's projection (viewport pixels), NaN off the depth range.
    std::vector<double> projected;
    // What the projection cache was computed for.
    CameraPose pose;
    int width = 0, height = 0;
    //! Held for the stroke, so a newer array can never reuse its address.
    std::shared_ptr<const MatrixXd> positions;
    const void* positions_key = nullptr;
    //! Geodesic mode: the surface point of the last disk (disks are stamped half a radius apart).
    bool has_stamp = false;
    Vector3d last_stamp = Vector3d::Zero();
};

//! What a gizmo transform does: move, rotate or scale.
enum class GizmoMode { None, Translate, Rotate, Scale };

//! A group transform in progress, from the keys (G, R, S: the cursor drives it until a click or
//! Enter) or from a drag on the gizmo's handles. The result is start·delta, delta a world-space
//! map about `pivot` (ui/tools/gizmo.h).
struct GizmoDrag {
    GizmoMode mode = GizmoMode::None;
    int group = -1;          //!< the group's id
    bool from_keys = false;  //!< modal (keys): no button is held
    int axis = -1;           //!< -1: free (screen / view axis / uniform), 0..2 locked
    bool plane = false;      //!< translate or scale in the plane normal to `axis` (Shift+axis)
    bool local = false;      //!< the group's own axes (its map's rotation) instead of world ones
    bool trackball = false;  //!< rotate freely (R twice) instead of about the view axis
    Eigen::Matrix<double, 3, 4> start = Eigen::Matrix<double, 3, 4>::Identity();
    Vector3d pivot = Vector3d::Zero();                       //!< world
    Eigen::Vector2d start_cursor = Eigen::Vector2d::Zero();  //!< viewport pixels
    Eigen::Vector2d cursor = Eigen::Vector2d::Zero();        //!< the last one seen
    std::string typed;                                       //!< digits typed for an exact value
    int button = 0;                                          //!< the button of a mouse drag
};

//! A wheel zoom still being played out: the rest of its factor (its logarithm), applied about
//! a fixed world point over a few frames so the view glides instead of jumping.
struct WheelZoom {
    double remaining_log = 0;  //!< log of the factor still to apply; 0: none
    Vector3d point = Vector3d::Zero();
    bool uv = false;  //!< the uv view's camera instead of the 3D one
    bool active() const { return remaining_log != 0; }
};

struct ToolState {
    Tool tool = Tool::Select;
    BrushSettings roi_brush;
    BrushSettings function_brush;
    BrushSettings select_brush;
    SelectShape select_shape = SelectShape::Box;
    //! Box, lasso and brushes take hidden vertices too (select through the mesh).
    bool through = false;
    SelectionDrag select_drag;
    //! ROI brush: left-drag erases instead of painting (a panel checkbox); right-drag always
    //! erases.
    bool brush_erase = false;
    //! Vertices touched by the current brush stroke (one command per stroke, on release).
    std::vector<int> stroke;
    BrushStroke brush;
    int hovered_vertex = -1;
    //! The surface point under the cursor this frame (the geodesic brush's circle is sized there).
    bool hover_hit = false;
    Vector3d hover_point = Vector3d::Zero();
    DragState drag;
    GizmoDrag gizmo;
    //! What a drag on the gizmo's handles does, and whether its axes are the group's own.
    GizmoMode gizmo_kind = GizmoMode::Translate;
    bool gizmo_local = false;
    //! Added to the pivot (the group's centroid where it is now): the gizmo's pivot is movable.
    Vector3d pivot_offset = Vector3d::Zero();
    CameraDrag camera_drag;
    WheelZoom wheel_zoom;
    PendingClick click;
    bool trackball = false;  //!< trackball orbit instead of turntable
};

}  // namespace lapedit::ui
