#pragma once

//! \file Everything the UI remembers between frames that is not part of the document: the
//! active tool, brush sizes, the drag in progress, the camera, panel inputs, the file browser.
//! One plain struct owned by the app (no `static` locals anywhere in ui/).

#include <string>
#include <vector>

#include "engine/edit/editor_state.h"
#include "engine/render/camera.h"
#include "ui/file_browser.h"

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

struct UiState {
    Tool tool = Tool::Select;
    BrushSettings roi_brush;
    BrushSettings function_brush;
    bool brush_erase = false;  //!< current stroke erases (right button or the checkbox)
    //! Vertices touched by the current brush stroke (one command per stroke, on release).
    std::vector<int> stroke;

    int selected_vertex = -1;  //!< the selected anchor's vertex, or the picked vertex
    int hovered_vertex = -1;
    DragState drag;
    CameraDrag camera_drag;
    //! The window's camera. The document's camera is written from it (a `camera` command)
    //! before a screenshot and when saving, so a replay sees what the window showed.
    Camera camera;
    bool camera_initialized = false;
    bool trackball = false;  //!< trackball orbit instead of turntable

    // Panel inputs (kept here between frames, turned into commands on click).
    int dijkstra_center = -1;
    double dijkstra_radius = 0.1;  //!< in units of the bounding-box diagonal
    int membrane_count = 100;
    int membrane_seed = 1;
    int parameterize_method = 0;    //!< 0 seed, 1 harmonic, 2 lscm
    int parameterize_boundary = 0;  //!< 0 square, 1 circle
    int histogram_bins = 30;

    // Windows.
    bool show_help = false;
    bool show_demo_info = true;
    bool show_panels = true;

    FileBrowserState file_browser;
    std::vector<std::string> recent_files;  //!< most recent first (the app persists them)
    std::string status;                     //!< one line shown in the status bar
};

}  // namespace lapedit::ui
