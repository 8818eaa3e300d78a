#pragma once

//! \file What the viewport tools remember between frames (part of UiState).

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/geometry/types.h"
#include "engine/render/camera.h"

namespace lapedit::ui {

enum class Tool {
    Select,         //!< click: handle; shift-click: fixed anchor; drag a handle: live edit
    RoiBrush,       //!< paint (erase with the right button) the region of interest
    FunctionBrush,  //!< paint function values, then interpolate harmonically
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

struct ToolState {
    Tool tool = Tool::Select;
    BrushSettings roi_brush;
    BrushSettings function_brush;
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
    CameraDrag camera_drag;
    PendingClick click;
    bool trackball = false;  //!< trackball orbit instead of turntable
};

}  // namespace lapedit::ui
