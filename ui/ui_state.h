#pragma once

//! \file Everything the UI remembers between frames that is not part of the document: the
//! camera, the selection, the tools' and panels' state, the file browser. One plain struct
//! owned by the app (no `static` locals anywhere in ui/).

#include <memory>
#include <string>
#include <vector>

#include "engine/render/camera.h"
#include "ui/file_browser.h"
#include "ui/panels/panel_state.h"
#include "ui/tools/tool_state.h"

namespace lapedit::ui {

class MeshStatisticsCache;  // ui/panels/info_stats.h

//! Default width of the side panel in window units (the viewport is the rest of the window).
inline constexpr float kSidePanelWidth = 330.0f;
//! The narrowest and widest the person can drag it.
inline constexpr float kSidePanelMinWidth = 260.0f, kSidePanelMaxWidth = 900.0f;

struct UiState {
    //! The window's camera, its viewport the 3D view in framebuffer pixels. The document's
    //! camera is written from it (a `camera` command) before a screenshot and when saving, so
    //! a replay sees what the window showed.
    Camera camera;
    bool camera_initialized = false;
    //! The camera the document opened with (R returns to it, not to the last fit).
    Camera opening_camera;
    //! The 2D uv view's own camera (orthographic, zoomed and panned with the mouse), set from
    //! the document's uv framing when the view is entered.
    Camera uv_camera;
    bool uv_camera_initialized = false;
    //! The selected anchor's vertex, or the last picked vertex (`p` parameterizes from it).
    int selected_vertex = -1;
    //! The group (its id) the Groups panel and the gizmo act on, or -1.
    int active_group = -1;

    ToolState tools;
    PanelState panels;
    FileBrowserState file_browser;
    std::vector<std::string> recent_files;  //!< most recent first (the app persists them)
    //! The Info panel's full statistics (linear in the mesh), computed once per mesh.
    std::shared_ptr<MeshStatisticsCache> info_stats;

    //! Esc closed a menu this frame: the key bindings do not also act on it.
    bool escape_closed_menu = false;

    bool show_help = false;
    bool show_panels = true;
    //! The side panel's width (window units): dragged by its right edge, remembered by the app.
    float panel_width = kSidePanelWidth;
    std::string status;  //!< one line shown in the status bar
};

}  // namespace lapedit::ui
