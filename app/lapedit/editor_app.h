#pragma once

//! \file The interactive editor, independent of the window system: one Editor (the document,
//! undo and background work), the Renderer and its DocumentScene, the UI state, and the frame
//! function that builds the ImGui interface, executes what it asked for and draws. The GLFW
//! main loop (gui_main.cpp) and the headless tests drive the same object.

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/recovery.h"
#include "engine/edit/persistence/session.h"
#include "engine/render/picking.h"
#include "engine/render/render_target.h"
#include "engine/render/renderer.h"
#include "engine/scene/document_scene.h"
#include "ui/actions.h"
#include "ui/panels/file_menu.h"
#include "ui/ui_state.h"

namespace lapedit {

struct AppOptions {
    std::string mesh_path;     //!< empty: the default scene (assets' bar, else a generated one)
    std::string session_path;  //!< a session to open instead of a mesh
    bool force = false;        //!< open a session whose mesh hash differs
    DeformSettings settings;   //!< the settings a new mesh starts with
    //! Executed after the mesh is open (e.g. `lap`'s anchors and display options).
    std::vector<Command> initial_commands;
    //! Recent files, preferences, recovery files. Empty: default_recovery_dir()
    //! (engine/edit/persistence/recovery.h).
    std::filesystem::path state_dir;
    bool autosave = true;
    //! While dragging, draw at half resolution without multisampling (llvmpipe needs it).
    bool interactive_downscale = true;
    //! Write a PNG of the whole window (panels included) once the editor is idle, then quit
    //! (README screenshots, GUI smoke tests).
    std::string window_shot;
    //! Window size in window units.
    int window_width = 1280, window_height = 800;
    //! Where File → Save session (Ctrl+S) writes before the person chose a file.
    std::string save_as;
    //! On exit, write DIR/final.off (the displayed positions), DIR/scene.png (the 3D view, no
    //! panels) and DIR/window.png (the whole window): what the window showed, for end-to-end
    //! tests that compare it with a headless replay.
    std::string dump_on_exit;
};

//! Sizes of one frame: the window in window units, its framebuffer in pixels.
struct FrameSize {
    int window_width = 1, window_height = 1;
    int framebuffer_width = 1, framebuffer_height = 1;
    //! Where the frame goes: 0 is the window's framebuffer; headless runs pass a
    //! RenderTarget's framebuffer_id().
    unsigned int framebuffer = 0;
};

//! What becomes of unsaved edits when another document replaces theirs.
enum class UnsavedEdits {
    //! They stay in a recovery file that the next start offers back (as after a crash).
    Keep,
    //! They go with their recovery file (the person answered Discard).
    Discard,
};

class EditorApp {
public:
    //! Needs a current GL context and an ImGui context with its OpenGL3 backend initialized.
    //! \throw Exception if the initial mesh or session cannot be opened.
    explicit EditorApp(AppOptions options);
    ~EditorApp();
    EditorApp(const EditorApp&) = delete;
    EditorApp& operator=(const EditorApp&) = delete;

    //! One frame: ImGui::NewFrame (after the platform backend's NewFrame), the interface,
    //! the actions it produced, the editor's finished results, the scene and ImGui drawn into
    //! the default framebuffer. The caller presents.
    void frame(const FrameSize& size);

    //! Replaces the mesh (a new session) without asking (the UI's doors ask first: see
    //! ui::ask_before_replacing); on failure nothing changes, the document's unsaved edits and
    //! their recovery file included, and the error is the status line. Returns whether it
    //! opened.
    bool open_mesh(const std::string& path, UnsavedEdits edits = UnsavedEdits::Keep);
    //! Opens a session: validated completely, then replayed command by command (waiting for
    //! each, as `lapedit replay` does) so the undo history is the session's. Replaces the
    //! document as open_mesh does.
    bool open_session(const std::string& path, bool force = false,
                      UnsavedEdits edits = UnsavedEdits::Keep);
    //! Records the camera and writes the session atomically.
    bool save_session(const std::string& path);
    //! File > Save mesh as: the displayed positions, by extension (OFF, OBJ with normals, PLY
    //! with normals and the shown field's colours, binary STL). Returns whether it wrote.
    bool save_mesh(const std::string& path);
    //! Writes a PNG of the scene at the viewport's size and marks it in the session.
    bool screenshot(const std::string& path);

    //! A mesh or session dropped on the window (opened at the next frame; with unsaved edits
    //! after the replace question).
    void request_open(const std::string& path) {
        dropped_.push_back(path);
        redraw_frames_ = kSettleFrames;
    }
    //! The window's close button: the same question as File > Quit and Ctrl+Q
    //! (ui::request_quit): quit at once without unsaved edits, else ask Save / Discard / Cancel.
    void request_quit();
    //! The answer to the quit question, as its buttons give it (tests call it directly).
    void answer_quit(ui::QuitAnswer answer);
    bool quit_requested() const { return quit_; }
    //! The answer to the replace question (an open asked with unsaved edits), as its buttons
    //! give it (tests call it directly).
    void answer_replace(ui::UnsavedAnswer answer);
    //! Something is moving (a drag, background work): keep drawing frames.
    bool animating() const;

    // ---- when to draw (the window draws only when something changed) ----------------------
    //! Input reached ImGui for the coming frame: draw it and a few more while ImGui settles.
    void note_input() { redraw_frames_ = kSettleFrames; }
    //! Whether a frame must be drawn now: a change since the last frame (input, a command, a
    //! new result, a status line, a dropped file) and the few frames after it in which ImGui
    //! settles (popups open, windows size themselves), or a progress line
    //! to refresh while background work runs (at most every kBusyFrameInterval).
    bool frame_needed() const;
    //! How long the window may sleep waiting for input before the next idle() call: 0 when a
    //! frame is needed, the busy interval while background work runs, the autosave interval
    //! while edits wait for their recovery file, infinity otherwise.
    double idle_timeout() const;
    //! What runs between frames and draws nothing: takes finished background results (a frame
    //! is then needed) and autosaves.
    void idle();
    //! Frames drawn so far (the idle test counts them).
    uint64_t frames_drawn() const { return frames_drawn_; }

    const Editor& editor() const { return *editor_; }
    Editor& editor() { return *editor_; }
    ui::UiState& ui() { return ui_; }
    const std::string& status() const { return ui_.status; }
    const std::string& mesh_path() const { return mesh_path_; }
    //! The session file the document belongs to ("" = never saved): where Save writes.
    const std::string& session_path() const { return session_path_; }
    bool unsaved() const { return revision() != saved_revision_; }
    //! The recovery file offered at start ("" when none): what the restore dialog describes.
    std::string recovery_offer() const;
    //! Restores (replays) the offered recovery file, or declines it; either way it is removed.
    void restore_recovery(bool accept);
    //! Duration of the last frame() call (for the frame-loop test and the status bar).
    double last_frame_ms() const { return last_frame_ms_; }
    //! The viewport's last drawn scene (no panels), read back from the render target.
    Image read_viewport() const;
    //! Writes what --dump-on-exit asks for (final.off, scene.png) into `dir`, after waiting for
    //! pending work; the window image is the caller's (it owns the framebuffer). Returns an
    //! error message or "".
    std::string dump(const std::string& dir);

private:
    struct Opened;
    //! The document the options name (a session, a mesh, else the assets' bar, else a
    //! generated one). \throw InvalidInputException with the status line when it cannot open.
    void open_first_document();
    //! Frames drawn after any change: ImGui needs a couple to open a popup and size a window.
    static constexpr int kSettleFrames = 3;
    //! While background work runs and nothing else changes, the status line's clock is
    //! redrawn this often (seconds).
    static constexpr double kBusyFrameInterval = 0.1;

    //! The view the quit and replace questions need (outside a frame: the close button).
    ui::EditorView document_view() const;
    //! Background work whose result or progress line is still to be shown.
    bool working() const;
    //! Takes the editor's finished results and messages (asks for a frame when any came).
    void take_results();
    //! Puts an opened document in place of the current one; `edits` says what becomes of
    //! the current one's unsaved edits. Throws (changing nothing) only before the swap.
    //! Returns "" or a problem for the status line (a recovery file that could not be removed).
    std::string install(std::unique_ptr<Opened> opened, const std::string& mesh_path,
                        const std::string& session_path, UnsavedEdits edits);
    void apply(ui::UiActions& actions);
    void execute(const Command& command);
    void record_camera();
    //! The scene (no panels) at width × height with the window's camera.
    Image render_scene(int width, int height);
    void draw_scene(int x, int y, int width, int height, unsigned int framebuffer);
    //! `view` drawing the mesh file's vertex colours when shown and nothing else colours it.
    ViewState with_vertex_colors(ViewState view) const;
    void add_recent(const std::string& path);
    MeshReference mesh_reference(const std::string& session_path) const;
    //! Writes the recovery file with the document's session path. Returns "" or the error.
    std::string save_recovery(RecoveryStore::Clock::time_point now);
    uint64_t revision() const { return (generation_ << 32) + editor_->revision(); }
    void autosave();
    void offer_recovery();
    void load_recent();
    //! The layout the person chose (the side panel's width), in state_dir/preferences.json.
    void load_preferences();
    void save_preferences();
    //! Undoes (steps < 0) or redoes that many steps and says what in the status line.
    void undo_steps(int steps);
    //! Drops `path` from Recent files when it is gone (a failed open of it).
    void forget_recent_if_gone(const std::string& path);
    void write_recent();
    std::optional<PickHit> pick(double x, double y);

    AppOptions options_;
    std::filesystem::path state_dir_;
    std::unique_ptr<Editor> editor_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<DocumentScene> scene_;
    std::unique_ptr<RenderTarget> full_target_, fast_target_;
    RenderTarget* last_target_ = nullptr;
    Picker picker_;
    std::shared_ptr<const MatrixXd> picker_positions_;
    bool picker_fresh_ = false;
    ui::UiState ui_;
    std::string mesh_path_, mesh_sha256_, session_path_;
    uint64_t saved_revision_ = 0;
    double bbox_diagonal_ = 1;
    std::vector<std::string> dropped_;
    float saved_panel_width_ = ui::kSidePanelWidth;
    //! Counts opened meshes/sessions, so the app revision changes when the editor does.
    uint64_t generation_ = 0;
    std::unique_ptr<RecoveryStore> recovery_;
    std::vector<RecoveryCandidate> recovery_offers_;
    bool quit_ = false;
    //! The person chose Discard: the exit removes the recovery file instead of writing it.
    bool discard_on_exit_ = false;
    bool status_is_error_ = false;  //!< ui_.status is a refused command's error
    double last_frame_ms_ = 0;
    // When to draw (frame_needed): what the last frame showed, and the frames still owed.
    int redraw_frames_ = kSettleFrames;
    uint64_t shown_revision_ = ~0ull;
    std::string shown_status_;
    MatrixXd vertex_colors_;  //!< the open mesh file's vertex colours (PLY); 0 rows: none
    uint64_t shown_status_serial_ = 0;
    std::chrono::steady_clock::time_point last_frame_end_;
    uint64_t frames_drawn_ = 0;
};

}  // namespace lapedit
