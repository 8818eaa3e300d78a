#pragma once

//! \file What the viewport tools remember between frames (part of UiState).

#include <vector>

#include "engine/geometry/types.h"

namespace lapedit::ui {

enum class Tool {
    Select,         //!< click: handle; shift-click: fixed anchor; drag a handle: live edit
    RoiBrush,       //!< paint (erase with the right button) the region of interest
    FunctionBrush,  //!< paint function values, then interpolate harmonically
};

struct BrushSettings {
    float radius_pixels = 25.0f;    //!< screen-space radius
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
    bool moved = false;
};

//! A camera drag (orbit, pan) in progress.
struct CameraDrag {
    enum class Mode { None, Orbit, Pan } mode = Mode::None;
    double last_x = 0, last_y = 0;
};

struct ToolState {
    Tool tool = Tool::Select;
    BrushSettings roi_brush;
    BrushSettings function_brush;
    bool brush_erase = false;  //!< current stroke erases (right button or the checkbox)
    //! Vertices touched by the current brush stroke (one command per stroke, on release).
    std::vector<int> stroke;
    int hovered_vertex = -1;
    DragState drag;
    CameraDrag camera_drag;
    bool trackball = false;  //!< trackball orbit instead of turntable
};

}  // namespace lapedit::ui
