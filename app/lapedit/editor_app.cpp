#include "app/lapedit/editor_app.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/render/image.h"
#include "ui/editor_ui.h"
#include "ui/panels/file_menu.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;

constexpr float kStatusBarHeight = 24.0f;

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

EditorApp::EditorApp(AppOptions options)
    : options_(std::move(options)),
      state_dir_(options_.state_dir.empty() ? default_recovery_dir() : options_.state_dir) {
    renderer_ = std::make_unique<Renderer>();
    load_recent();
    load_preferences();
    open_first_document();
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

}  // namespace lapedit
