#pragma once

//! \file Everything the UI remembers between frames that is not part of the document: the
//! camera, the selection, the tools' and panels' state, the file browser. One plain struct
//! owned by the app (no `static` locals anywhere in ui/).

#include <chrono>
#include <cstdint>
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
//! Height of the status bar at the bottom of the window (the side panel ends above it).
inline constexpr float kStatusBarHeight = 24.0f;
//! The narrowest and widest the person can drag it.
inline constexpr float kSidePanelMinWidth = 260.0f, kSidePanelMaxWidth = 900.0f;

//! The status line after undoing (`undo`) or redoing `count` steps, the last named `what`:
//! "Undo: Move anchor on vertex 12", "Redo 3 steps, the last: Membrane".
std::string undo_message(bool undo, const std::string& what, int count = 1);

//! How long a status message shows, from the first frame that draws it.
inline constexpr double kStatusMessageSeconds = 6.0;

//! What the status bar did with the messages: a message shows from the first frame that draws
//! it for kStatusMessageSeconds and then ends; a problem that appears after it ends it too, so
//! an old message never comes back when the problem clears. Advanced by status_line().
struct StatusClock {
    std::string text;  //!< the message it times
    uint64_t serial = 0;
    std::chrono::steady_clock::time_point since;
    bool ended = true;
    std::string problem;  //!< the problem the bar saw last
};

//! The message to show at `now` ("" when the bar is quiet): `text` (posted with `serial`) until
//! it has shown for kStatusMessageSeconds or a newer `problem` covered it.
std::string advance_status_clock(StatusClock& clock, const std::string& text, uint64_t serial,
                                 const std::string& problem,
                                 std::chrono::steady_clock::time_point now);
//! Seconds until the shown message ends (so an idle window wakes to clear it); infinity when
//! none shows.
double status_seconds_left(const StatusClock& clock, std::chrono::steady_clock::time_point now);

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
    //! Draw the mesh file's vertex colours when no field is shown (View -> Vertex colours).
    bool show_vertex_colors = true;
    bool show_history = false;  //!< the Undo History window (Edit menu)
    bool show_panels = true;
    //! The side panel's width (window units): dragged by its right edge, remembered by the app.
    float panel_width = kSidePanelWidth;
    //! The newest message for the status bar (post_status): it shows once, for a while
    //! (status_line, StatusClock), then the bar is quiet.
    std::string status;
    uint64_t status_serial = 0;  //!< counts posts: the same text posted again shows again
    StatusClock status_clock;
};

//! Posts `text` to the status bar (a direct `status = ...` works too; this also shows a text
//! equal to the last one again).
inline void post_status(UiState& ui, std::string text) {
    ui.status = std::move(text);
    ++ui.status_serial;
}

}  // namespace lapedit::ui
