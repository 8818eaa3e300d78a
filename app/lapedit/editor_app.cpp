#include "app/lapedit/editor_app.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <nlohmann/json.hpp>

#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/normals.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/render/image.h"
#include "ui/editor_ui.h"
#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxRecentFiles = 10;
constexpr float kStatusBarHeight = 24.0f;

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

double bounding_box_diagonal(const MatrixXd& V) {
    if (V.rows() == 0)
        return 1.0;
    const double d = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    return d > 0 ? d : 1.0;
}

}  // namespace

//! A mesh and its editor, built completely before anything the person has is replaced.
struct EditorApp::Opened {
    std::unique_ptr<Editor> editor;
    std::string sha256;
    MatrixXd vertex_colors;  //!< the file's (PLY), #V by 3; 0 rows: none
};

EditorApp::EditorApp(AppOptions options)
    : options_(std::move(options)),
      state_dir_(options_.state_dir.empty() ? default_recovery_dir() : options_.state_dir) {
    renderer_ = std::make_unique<Renderer>();
    load_recent();
    load_preferences();
    if (!options_.session_path.empty()) {
        if (!open_session(options_.session_path, options_.force))
            throw InvalidInputException(ui_.status);
    } else {
        std::string path = options_.mesh_path;
        if (path.empty()) {
#ifdef LAPEDIT_ASSET_DIR
            path = std::string(LAPEDIT_ASSET_DIR) + "/meshes/bar.off";
            if (!fs::exists(path))
                path.clear();
#endif
        }
        if (path.empty()) {
            // No file at all: a generated bar, so the editor always starts on something.
            auto opened = std::make_unique<Opened>();
            opened->editor = std::make_unique<Editor>(bar(24), options_.settings);
            install(std::move(opened), "", "", UnsavedEdits::Keep);
        } else if (!open_mesh(path)) {
            throw InvalidInputException(ui_.status);
        }
    }
    for (const Command& c : options_.initial_commands)
        execute(c);
    saved_revision_ = revision();
    if (!options_.save_as.empty())
        session_path_ = options_.save_as;
    if (options_.autosave) {
        offer_recovery();
        recovery_ = std::make_unique<RecoveryStore>(state_dir_);
    }
}

EditorApp::~EditorApp() {
    // A clean exit without unsaved edits needs no recovery file; with unsaved edits it stays
    // (written once more now), so the next start offers them back and nothing is lost --
    // unless the person chose Discard when quitting: then the edits go for good.
    if (!recovery_)
        return;
    if (unsaved() && !discard_on_exit_) {
        recovery_->note_change(revision());
        save_recovery(RecoveryStore::Clock::now());
    } else {
        recovery_->discard();
    }
}

void EditorApp::offer_recovery() {
    std::string error;
    for (RecoveryCandidate& c : find_recoverable(state_dir_, &error)) {
        if (c.damaged()) {
            ui_.status = "recovery file " + c.session_file.string() + " is damaged: " + c.error;
        } else {
            recovery_offers_.push_back(std::move(c));
        }
    }
}

std::string EditorApp::recovery_offer() const {
    if (recovery_offers_.empty())
        return "";
    const RecoveryCandidate& c = recovery_offers_.front();
    return "Unsaved edits from an editor that did not close: " + std::to_string(c.command_count) +
           " commands on " + c.mesh_path +
           (c.document_path.empty() ? "" : " (session " + c.document_path + ")");
}

void EditorApp::restore_recovery(bool accept) {
    if (recovery_offers_.empty())
        return;
    const RecoveryCandidate c = recovery_offers_.front();
    if (accept) {
        // Not forced: the recovery file holds the mesh's SHA-256, and edits restored onto a
        // mesh file that changed since would not be the edits that were made.
        if (!open_session(c.session_file.string(), false))
            return;  // the offer stays, with the reason in the status line
        // The restored edits are unsaved until the person saves them.
        session_path_ = c.document_path;
        saved_revision_ = ~0ull;
        // The recovery file is internal (install leaves it out of Recent files); the session
        // the person was editing is what they would open again.
        if (!c.document_path.empty())
            add_recent(c.document_path);
        ui_.status = "restored " + std::to_string(c.command_count) + " commands";
        if (recovery_) {
            // Written under this editor's name before the old file goes: a crash now loses
            // nothing.
            recovery_->note_change(revision());
            save_recovery(RecoveryStore::Clock::now());
        }
    }
    if (const std::string error = remove_candidate(c); !error.empty())
        ui_.status = error;
    recovery_offers_.erase(recovery_offers_.begin());
}

void EditorApp::autosave() {
    if (!recovery_ || mesh_path_.empty())
        return;
    recovery_->note_change(revision());
    const auto now = RecoveryStore::Clock::now();
    if (unsaved() && recovery_->due(now)) {
        if (const std::string error = save_recovery(now); !error.empty()) {
            ui_.status = "autosave failed: " + error;
        }
    }
}

std::string EditorApp::save_recovery(RecoveryStore::Clock::time_point now) {
    // The session file this document belongs to goes with every write, so that a restored
    // document saves back to it (also when it was opened, not saved, in this editor).
    std::error_code ec;
    recovery_->set_document_path(session_path_.empty() ? ""
                                                       : fs::absolute(session_path_, ec).string());
    return recovery_->save(record_session(*editor_, mesh_reference("")), now);
}

MeshReference EditorApp::mesh_reference(const std::string& session_path) const {
    MeshReference ref;
    std::error_code ec;
    ref.path = mesh_path_.empty() ? "" : fs::absolute(mesh_path_, ec).string();
    if (!mesh_path_.empty() && !session_path.empty()) {
        // Relative to the session's folder, so a project folder can move as a whole.
        const fs::path rel =
            fs::relative(fs::absolute(mesh_path_), fs::absolute(session_path).parent_path(), ec);
        if (!ec && !rel.empty())
            ref.path = rel.string();
    }
    ref.vertices = editor_->rest().num_vertices();
    ref.faces = editor_->rest().num_faces();
    ref.sha256 = mesh_sha256_;
    return ref;
}

std::string EditorApp::install(std::unique_ptr<Opened> opened, const std::string& mesh_path,
                               const std::string& session_path, UnsavedEdits edits) {
    // Whatever can fail comes before anything is replaced: a failed open leaves the document,
    // its unsaved edits and their recovery file as they were.
    Picker picker(opened->editor->rest());
    const double diagonal = bounding_box_diagonal(opened->editor->rest().positions());
    std::unique_ptr<RecoveryStore> next_store;
    if (recovery_ && unsaved() && edits == UnsavedEdits::Keep && !mesh_path_.empty()) {
        // Edits replaced without a Discard (a caller of this API, a restore) stay on disk for
        // the next start, as after a crash; a store of its own serves the new document.
        next_store = std::make_unique<RecoveryStore>(state_dir_);
        recovery_->note_change(revision());
        if (const std::string error = save_recovery(RecoveryStore::Clock::now()); !error.empty())
            throw IOException("the unsaved edits could not be kept: " + error);
    }
    std::unique_ptr<DocumentScene> scene;
    try {
        scene = std::make_unique<DocumentScene>(*opened->editor, *renderer_);
    } catch (...) {
        // The renderer may be bound to the new mesh already: bind it back.
        if (editor_)
            scene_ = std::make_unique<DocumentScene>(*editor_, *renderer_);
        throw;
    }

    // Nothing below throws.
    std::string problem;
    if (next_store) {
        recovery_ = std::move(next_store);  // the old store releases its lock, keeps its file
    } else if (recovery_) {
        // Nothing unsaved, or the person discarded it: no offer of the old document is left.
        problem = recovery_->discard();
    }
    // The old scene refers to the old editor: it goes first.
    scene_ = std::move(scene);
    editor_ = std::move(opened->editor);
    mesh_sha256_ = opened->sha256;
    vertex_colors_ = std::move(opened->vertex_colors);
    if (vertex_colors_.rows() == editor_->rest().num_vertices() && vertex_colors_.rows() > 0)
        renderer_->set_vertex_colors(vertex_colors_);
    mesh_path_ = mesh_path;
    session_path_ = session_path;
    picker_ = std::move(picker);
    picker_positions_.reset();
    picker_fresh_ = true;
    bbox_diagonal_ = diagonal;
    ui_.camera_initialized = false;
    ui_.uv_camera_initialized = false;
    ui_.selected_vertex = -1;
    ui_.tools.drag = {};
    ++generation_;
    saved_revision_ = revision();
    status_is_error_ = false;  // an open that went through: an earlier failure is old
    if (!mesh_path.empty())
        add_recent(session_path.empty() ? mesh_path : session_path);
    return problem;
}

bool EditorApp::open_mesh(const std::string& path, UnsavedEdits edits) {
    try {
        auto opened = std::make_unique<Opened>();
        ReadAttributes attributes;
        Mesh mesh = read_mesh(path, attributes);
        opened->sha256 = sha256_file(path);
        opened->vertex_colors = std::move(attributes.colors);
        opened->editor = std::make_unique<Editor>(std::move(mesh), options_.settings);
        const int nv = opened->editor->rest().num_vertices();
        const std::string problem = install(std::move(opened), path, "", edits);
        std::string note;
        for (const std::string& n : mesh_notes(editor_->rest()))
            note += (note.empty() ? "" : "; ") + n;
        ui_.status = "opened " + path + " (" + std::to_string(nv) + " vertices" +
                     (note.empty() ? "" : "; " + note) + ")" +
                     (problem.empty() ? "" : "; " + problem);
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not open mesh: ") + e.what();
        status_is_error_ = true;  // the next command that goes through clears it
        forget_recent_if_gone(path);
        return false;
    }
}

bool EditorApp::open_session(const std::string& path, bool force, UnsavedEdits edits) {
    try {
        const Session session = load_session(path);
        const std::string mesh_path = resolve_mesh_path(session, path);
        ReadAttributes attributes;
        Mesh mesh = read_mesh(mesh_path, attributes);
        check_session_mesh(session, mesh, mesh_path, force);
        validate_session_commands(session, mesh);
        auto opened = std::make_unique<Opened>();
        opened->sha256 = sha256_file(mesh_path);
        opened->vertex_colors = std::move(attributes.colors);
        std::optional<CameraState> camera;
        if (session.has_camera)
            camera = session.camera;
        opened->editor = std::make_unique<Editor>(std::move(mesh), session.settings, camera);
        // As `lapedit replay` does: each command runs to completion, so iterative methods
        // start where the recording did, and every command is an undo step.
        for (size_t i = 0; i < session.commands.size(); ++i) {
            opened->editor->execute(session.commands[i]);
            opened->editor->finish();
            if (const std::string error = opened->editor->take_error(); !error.empty()) {
                throw SolverException("command " + std::to_string(i) + ": " + error);
            }
        }
        opened->editor->take_screenshot_requests();  // the session's marks are not re-shot
        const std::string problem = install(std::move(opened), mesh_path, path, edits);
        ui_.status = "opened session " + path + " (" + std::to_string(session.commands.size()) +
                     " commands)" + (problem.empty() ? "" : "; " + problem);
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not open session: ") + e.what();
        status_is_error_ = true;
        forget_recent_if_gone(path);
        return false;
    }
}

void EditorApp::record_camera() {
    ui::finish_wheel_zoom(ui_);  // the view the zoom is heading for
    if (editor_->document().view.uv_view)
        return;  // the uv view has its own camera
    const CameraState now = camera_state_from(ui_.camera);
    const CameraState& doc = editor_->document().camera;
    const bool same = doc.fitted && (doc.target - now.target).norm() <= 1e-12 * bbox_diagonal_ &&
                      std::abs(doc.distance - now.distance) <= 1e-12 * bbox_diagonal_ &&
                      std::abs(doc.yaw - now.yaw) < 1e-9 &&
                      std::abs(doc.pitch - now.pitch) < 1e-9 &&
                      std::abs(doc.roll - now.roll) < 1e-9 && std::abs(doc.fov - now.fov) < 1e-9;
    if (same)
        return;
    execute(camera_command(now));
}

bool EditorApp::save_session(const std::string& path) {
    try {
        if (mesh_path_.empty())
            throw InvalidInputException("the generated mesh has no file: save the mesh first");
        record_camera();
        lapedit::save_session(record_session(*editor_, mesh_reference(path)), path);
        session_path_ = path;
        saved_revision_ = revision();
        if (recovery_) {
            recovery_->set_document_path(fs::absolute(path).string());
            recovery_->mark_saved(revision());
        }
        add_recent(path);
        ui_.status = "saved session " + path;
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not save session: ") + e.what();
        return false;
    }
}

bool EditorApp::save_mesh(const std::string& path) {
    try {
        Mesh m = editor_->rest();
        m.set_positions(editor_->display_positions());
        // What the view shows, as far as the format holds it: OBJ and PLY get the shading
        // normals, PLY the shown field's colours (STL and OFF only the surface).
        const auto shown_normals = editor_->display_normals_shared();
        const MatrixXd normals = shown_normals ? *shown_normals : vertex_normals(m);
        // The shown field's colours, else the colours the mesh file came with (kept on export).
        const MatrixXd colors = shown_field_colors(editor_->document());
        MeshAttributes attributes{.normals = &normals};
        if (colors.rows() == m.num_vertices())
            attributes.colors = &colors;
        else if (vertex_colors_.rows() == m.num_vertices())
            attributes.colors = &vertex_colors_;
        write_mesh(m, path, attributes);
        ui_.status = "wrote " + path;
        if (const std::string note = write_mesh_note(m, path); !note.empty())
            ui_.status += " (" + note + ")";
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not save mesh: ") + e.what();
        return false;
    }
}

bool EditorApp::screenshot(const std::string& path) {
    try {
        const std::string name = fs::path(path).filename().string();
        record_camera();
        const int w = std::max(16, ui_.camera.width()), h = std::max(16, ui_.camera.height());
        execute(ScreenshotCommand{.name = name, .width = w, .height = h});
        editor_->take_screenshot_requests();
        write_png(path, render_scene(w, h));
        ui_.status = "wrote " + path;
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("screenshot failed: ") + e.what();
        return false;
    }
}

Image EditorApp::render_scene(int width, int height) {
    // Full resolution, multisampled: what an idle frame and a replay draw.
    scene_->sync();
    SceneOverlay overlay;
    overlay.selected_vertex = ui_.selected_vertex;
    const Camera camera =
        editor_->document().view.uv_view ? scene_->camera(width, height) : ui_.camera;
    return renderer_->render_image(with_vertex_colors(scene_->view_state(overlay)), camera, width,
                                   height);
}

ViewState EditorApp::with_vertex_colors(ViewState view) const {
    // The file's colours where the surface would be one colour: a field or texture wins.
    if (ui_.show_vertex_colors && view.color_source == SurfaceColor::Uniform &&
        vertex_colors_.rows() == editor_->rest().num_vertices() && vertex_colors_.rows() > 0)
        view.color_source = SurfaceColor::VertexColors;
    return view;
}

void EditorApp::execute(const Command& command) {
    try {
        editor_->execute(command);
        // An error refused an earlier command; this one went through: the error is old.
        if (status_is_error_)
            ui_.status.clear();
        status_is_error_ = false;
    } catch (const std::exception& e) {
        ui::post_status(ui_, e.what());  // the same refusal again shows again
        status_is_error_ = true;
    }
}

void EditorApp::apply(ui::UiActions& a) {
    for (const Command& c : a.commands)
        execute(c);
    if (a.preview && a.preview->others.empty()) {
        editor_->preview_move(a.preview->vertex, a.preview->target);
    } else if (a.preview) {
        std::vector<int> vertices = a.preview->others;
        std::vector<Vector3d> targets = a.preview->other_targets;
        vertices.push_back(a.preview->vertex);
        targets.push_back(a.preview->target);
        editor_->preview_moves(vertices, targets);
    }
    if (a.preview_group)
        editor_->preview_group(a.preview_group->group, a.preview_group->affine);
    if (a.cancel_preview)
        editor_->cancel_preview();
    if (a.cancel_work)
        editor_->cancel_work();
    if (a.undo)
        undo_steps(-1);
    if (a.redo)
        undo_steps(1);
    if (a.history_steps != 0)
        undo_steps(a.history_steps);
    // Every door that replaces the document comes through here: with unsaved edits the open
    // waits for the replace question's answer.
    if (ui::ask_before_replacing(document_view(), ui_, a))
        redraw_frames_ = kSettleFrames;
    // "Save and quit" and "save and open" stay when the save fails: the person sees why.
    const bool saved = !a.save_session || save_session(*a.save_session);
    const UnsavedEdits edits = a.discard_edits ? UnsavedEdits::Discard : UnsavedEdits::Keep;
    if (a.open_mesh && saved)
        open_mesh(*a.open_mesh, edits);
    if (a.open_session && saved)
        open_session(*a.open_session, false, edits);
    if (a.save_mesh)
        save_mesh(*a.save_mesh);
    if (a.screenshot)
        screenshot(*a.screenshot);
    if (a.restore_recovery)
        restore_recovery(true);
    if (a.discard_recovery)
        restore_recovery(false);
    if (a.quit && saved) {
        quit_ = true;
        discard_on_exit_ = a.discard_edits;
    }
}

void EditorApp::undo_steps(int steps) {
    // The message names what was undone or redone (the last of several, with their count).
    const bool back = steps < 0;
    std::string what;
    int done = 0;
    for (int i = 0; i < std::abs(steps); ++i) {
        const std::string name = back ? editor_->undo_name() : editor_->redo_name();
        if (!(back ? editor_->undo() : editor_->redo()))
            break;
        what = name;
        ++done;
    }
    if (done == 0)
        ui::post_status(ui_, back ? "nothing to undo" : "nothing to redo");
    else
        ui::post_status(ui_, ui::undo_message(back, what, done));
}

void EditorApp::request_quit() {
    ui::UiActions actions;
    ui::request_quit(document_view(), ui_, actions);
    apply(actions);
    redraw_frames_ = kSettleFrames;
}

void EditorApp::answer_quit(ui::QuitAnswer answer) {
    ui::UiActions actions;
    ui::answer_quit(answer, document_view(), ui_, actions);
    apply(actions);
    redraw_frames_ = kSettleFrames;
}

void EditorApp::answer_replace(ui::UnsavedAnswer answer) {
    ui::UiActions actions;
    ui::answer_replace(answer, document_view(), ui_, actions);
    apply(actions);
    redraw_frames_ = kSettleFrames;
}

ui::EditorView EditorApp::document_view() const {
    ui::EditorView view(*editor_);
    view.mesh_path = mesh_path_;
    view.session_path = session_path_;
    view.unsaved = unsaved();
    return view;
}

bool EditorApp::frame_needed() const {
    if (redraw_frames_ > 0 || !dropped_.empty() || quit_)
        return true;
    // A drag held still needs no frame: its motion is input, its previews are poll() results.
    // Changed outside a frame (a command executed by a test or a drop, a status line).
    if (revision() != shown_revision_ || ui_.status != shown_status_ ||
        ui_.status_serial != shown_status_serial_)
        return true;
    // A message whose time is up is still on the bar until a frame draws it gone.
    if (!ui_.status_clock.ended &&
        ui::status_seconds_left(ui_.status_clock, std::chrono::steady_clock::now()) <= 0)
        return true;
    if (working()) {
        const double since =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame_end_)
                .count();
        return since >= kBusyFrameInterval;
    }
    return false;
}

double EditorApp::idle_timeout() const {
    if (frame_needed())
        return 0.0;
    if (working())
        return kBusyFrameInterval;
    // A status message ends while idle: a frame then clears it from the bar.
    double timeout =
        ui::status_seconds_left(ui_.status_clock, std::chrono::steady_clock::now()) + 0.05;
    if (recovery_ && unsaved() && recovery_->dirty() && !mesh_path_.empty())
        timeout = std::min(timeout, 1.0);  // edits not yet in the recovery file: autosave soon
    return timeout;
}

void EditorApp::idle() {
    take_results();
    autosave();
}

void EditorApp::take_results() {
    if (editor_->poll())
        redraw_frames_ = kSettleFrames;
    // Failed background work shows as the editor's problem (status bar, Info, Deformation)
    // for as long as it holds, so the error itself is not copied into the status line.
    editor_->take_error();
    if (const std::string message = editor_->take_message(); !message.empty()) {
        ui_.status = message;
        redraw_frames_ = kSettleFrames;
    }
}

bool EditorApp::working() const {
    return editor_->busy() || editor_->previewing() ||
           editor_->solve_status().phase != SolveStatus::Phase::Idle;
}

std::optional<PickHit> EditorApp::pick(double x, double y) {
    if (editor_->document().view.uv_view)
        return std::nullopt;
    auto positions = editor_->display_positions_shared();
    if (!picker_fresh_ || positions != picker_positions_) {
        // Refit, not rebuild: the topology never changes while editing.
        picker_.refit(editor_->display_positions());
        picker_positions_ = positions;
        picker_fresh_ = true;
    }
    return picker_.pick(ui_.camera.ray_through_pixel(x, y));
}

bool EditorApp::animating() const {
    return editor_->busy() || editor_->previewing() || ui_.tools.drag.active ||
           ui_.tools.wheel_zoom.active() || ui_.tools.gizmo.mode != ui::GizmoMode::None ||
           ui_.tools.camera_drag.mode != ui::CameraDrag::Mode::None ||
           editor_->solve_status().phase != SolveStatus::Phase::Idle;
}

void EditorApp::frame(const FrameSize& size) {
    const auto start = std::chrono::steady_clock::now();
    if (!dropped_.empty()) {
        ui::UiActions drop;
        if (ui::open_dropped_files(std::exchange(dropped_, {}), drop, ui_.status))
            apply(drop);
    }
    take_results();
    const uint64_t revision_before = revision();
    const std::string status_before = ui_.status;

    ImGui::NewFrame();
    const float scale =
        size.window_width > 0 ? float(size.framebuffer_width) / size.window_width : 1.0f;
    const float top = ImGui::GetFrameHeight();  // the main menu bar
    const float left = ui_.show_panels ? ui_.panel_width : 0.0f;
    const float width = std::max(1.0f, size.window_width - left);
    const float height = std::max(1.0f, size.window_height - top - kStatusBarHeight);
    const int vw = std::max(1, int(width * scale)), vh = std::max(1, int(height * scale));
    ui_.camera.set_viewport(vw, vh);
    if (!ui_.camera_initialized) {
        ui_.camera = document_camera(editor_->document(), editor_->rest().positions(), vw, vh);
        ui_.opening_camera = ui_.camera;
        ui_.camera_initialized = true;
    }
    // The uv view's camera: framed on the chart when the view is entered, then the person's.
    if (!editor_->document().view.uv_view) {
        ui_.uv_camera_initialized = false;
    } else if (!ui_.uv_camera_initialized) {
        ui_.uv_camera = scene_->camera(vw, vh);
        ui_.uv_camera_initialized = true;
    }
    ui_.uv_camera.set_viewport(vw, vh);

    ui::EditorView view(*editor_);
    view.mesh_path = mesh_path_;
    view.session_path = session_path_;
    view.unsaved = unsaved();
    view.has_vertex_colors = vertex_colors_.rows() == editor_->rest().num_vertices();
    view.recovery_offer = recovery_offer();
    view.frame_ms = last_frame_ms_;
    view.viewport_x = left;
    view.viewport_y = top;
    view.viewport_width = vw;
    view.viewport_height = vh;
    view.pixel_scale = scale;
    view.bbox_diagonal = bbox_diagonal_;
    view.pick = [this](double x, double y) { return pick(x, y); };
    view.geodesic_disk = [this](int vertex, double radius) {
        return vertices_within(editor_->rest(), vertex, radius);
    };
    ui::UiActions actions;
    ui::draw_editor_ui(view, ui_, actions);
    ImGui::Render();
    // The panel's width is remembered once a drag of its edge has ended.
    if (ui_.panel_width != saved_panel_width_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left))
        save_preferences();
    const bool acted = !actions.commands.empty() || actions.preview || actions.undo ||
                       actions.redo || actions.history_steps != 0 || actions.open_mesh ||
                       actions.open_session || actions.save_session || actions.save_mesh ||
                       actions.screenshot || actions.restore_recovery || actions.discard_recovery ||
                       actions.quit || actions.cancel_work;
    apply(actions);

    scene_->sync();
    clear_default_framebuffer(size.framebuffer_width, size.framebuffer_height, 0.18f, 0.19f, 0.21f,
                              size.framebuffer);
    const int x = int(left * scale);
    const int y_top = int(top * scale);
    draw_scene(x, size.framebuffer_height - y_top - vh, vw, vh, size.framebuffer);
    // ImGui's backend draws into whatever framebuffer is bound.
    bind_window_framebuffer(size.framebuffer, size.framebuffer_width, size.framebuffer_height);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    autosave();
    // What this frame showed; anything else that changes asks for the next frame. ImGui's own
    // state (a popup opening, a menu, a camera moved by a key) changes only with input or with
    // the frame's actions, after which a few more frames are drawn.
    // A wheel zoom still gliding needs the frames that play it out.
    if (acted || revision() != revision_before || ui_.status != status_before ||
        ui_.tools.wheel_zoom.active())
        redraw_frames_ = kSettleFrames;
    else if (redraw_frames_ > 0)
        --redraw_frames_;
    shown_revision_ = revision();
    shown_status_ = ui_.status;
    shown_status_serial_ = ui_.status_serial;
    ++frames_drawn_;
    last_frame_end_ = std::chrono::steady_clock::now();
    last_frame_ms_ = ms_since(start);
}

void EditorApp::draw_scene(int x, int y, int width, int height, unsigned int framebuffer) {
    const bool interactive =
        options_.interactive_downscale &&
        (ui_.tools.drag.active || ui_.tools.camera_drag.mode != ui::CameraDrag::Mode::None);
    // While dragging: half resolution, no multisampling (llvmpipe draws 4x fewer samples).
    const int w = interactive ? std::max(1, width / 2) : width;
    const int h = interactive ? std::max(1, height / 2) : height;
    auto& target = interactive ? fast_target_ : full_target_;
    if (!target) {
        target = std::make_unique<RenderTarget>(w, h, interactive ? 0 : 4);
    } else {
        target->resize(w, h);
    }
    SceneOverlay overlay;
    overlay.selected_vertex = ui_.selected_vertex;
    overlay.pixel_scale =
        float(w) / std::max(1, ui_.camera.width()) * (ImGui::GetIO().DisplayFramebufferScale.x);
    if (ui_.tools.drag.active && !ui_.tools.drag.placing) {
        overlay.dragged_vertex = ui_.tools.drag.vertex;
        overlay.dragged_target = ui_.tools.drag.target;
    }
    Camera camera = editor_->document().view.uv_view ? ui_.uv_camera : ui_.camera;
    camera.set_viewport(w, h);
    renderer_->draw(with_vertex_colors(scene_->view_state(overlay)), camera, *target);
    target->blit_to_framebuffer(framebuffer, x, y, width, height);
    last_target_ = target.get();
}

std::string EditorApp::dump(const std::string& dir) {
    try {
        fs::create_directories(dir);
        // What the window settles on: every pending solve and job finished, the zoom done.
        editor_->finish();
        ui::finish_wheel_zoom(ui_);
        Mesh m = editor_->rest();
        m.set_positions(editor_->display_positions());
        write_mesh(m, (fs::path(dir) / "final.off").string());
        write_png((fs::path(dir) / "scene.png").string(),
                  render_scene(ui_.camera.width(), ui_.camera.height()));
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

Image EditorApp::read_viewport() const {
    return last_target_ ? last_target_->read_pixels() : Image();
}

void EditorApp::load_recent() {
    std::ifstream in(state_dir_ / "recent.json");
    if (!in)
        return;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        for (const auto& p : j.at("files"))
            ui_.recent_files.push_back(p.get<std::string>());
    } catch (const std::exception&) {
        ui_.recent_files.clear();  // a damaged list is not worth an error: start a new one
    }
    ui::prune_recent_files(ui_.recent_files);
}

void EditorApp::add_recent(const std::string& path) {
    std::error_code ec;
    ui::add_recent_file(ui_.recent_files, fs::absolute(path, ec).lexically_normal().string(),
                        kMaxRecentFiles);
    write_recent();
}

void EditorApp::forget_recent_if_gone(const std::string& path) {
    std::error_code ec;
    const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
    if (std::find(ui_.recent_files.begin(), ui_.recent_files.end(), absolute) ==
            ui_.recent_files.end() ||
        fs::is_regular_file(absolute, ec))
        return;
    std::erase(ui_.recent_files, absolute);
    write_recent();
}

void EditorApp::write_recent() {
    try {
        fs::create_directories(state_dir_);
        write_file_atomically((state_dir_ / "recent.json").string(),
                              nlohmann::json{{"files", ui_.recent_files}}.dump(2) + "\n");
    } catch (const std::exception&) {
        // Not being able to remember recent files must not stop the editor.
    }
}

void EditorApp::load_preferences() {
    std::ifstream in(state_dir_ / "preferences.json");
    if (!in)
        return;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        if (j.contains("panel_width") && j["panel_width"].is_number()) {
            const double w = j["panel_width"].get<double>();
            if (std::isfinite(w))
                ui_.panel_width = std::clamp(static_cast<float>(w), ui::kSidePanelMinWidth,
                                             ui::kSidePanelMaxWidth);
        }
    } catch (const std::exception&) {
        // Damaged preferences are not worth an error: the defaults serve.
    }
    saved_panel_width_ = ui_.panel_width;
}

void EditorApp::save_preferences() {
    saved_panel_width_ = ui_.panel_width;
    try {
        fs::create_directories(state_dir_);
        write_file_atomically((state_dir_ / "preferences.json").string(),
                              nlohmann::json{{"panel_width", ui_.panel_width}}.dump(2) + "\n");
    } catch (const std::exception&) {
        // Not being able to remember the layout must not stop the editor.
    }
}

}  // namespace lapedit
