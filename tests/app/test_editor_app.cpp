// The editor application, headless: frames, the window == offscreen scene, the frame loop
// during a long factorization, sessions with undo history, recovery after an editor went away.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>

#include <gtest/gtest.h>
#include <imgui_internal.h>

#include "engine/edit/persistence/recovery.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/app/headless_editor.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using test::HeadlessEditor;

AppOptions options_for(const std::string& mesh, const std::string& state_dir) {
    AppOptions o;
    o.mesh_path = mesh;
    o.state_dir = state_dir;
    return o;
}

CommandJson cmd(const std::string& json) {
    return nlohmann::json::parse(json);
}

double max_abs_diff(const MatrixXd& a, const MatrixXd& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

TEST(EditorApp, the_window_shows_the_offscreen_scene_and_the_panels) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(3);
    const Image window = h.window_image();
    const Image scene = h.app().read_viewport();
    ASSERT_FALSE(scene.empty());
    // The viewport sits right of the side panel, below the menu bar, blitted 1:1.
    const auto& cam = h.app().ui().camera;
    ASSERT_EQ(scene.width, cam.width());
    ASSERT_EQ(scene.height, cam.height());
    const int x0 = window.width - scene.width;
    int y0 = -1;
    for (int y = 0; y + scene.height <= window.height && y0 < 0; ++y) {
        if (std::equal(scene.pixel(0, 0), scene.pixel(0, 0) + 4 * scene.width,
                       window.pixel(x0, y))) {
            y0 = y;
        }
    }
    ASSERT_GE(y0, 0) << "the scene's first row is not in the window";
    int differing = 0, mesh_pixels = 0;
    for (int y = 0; y < scene.height; ++y) {
        for (int x = 0; x < scene.width; ++x) {
            differing +=
                !std::equal(scene.pixel(x, y), scene.pixel(x, y) + 4, window.pixel(x0 + x, y0 + y));
            mesh_pixels += scene.pixel(x, y)[0] < 250;  // the background is white
        }
    }
    EXPECT_EQ(differing, 0);
    EXPECT_GT(mesh_pixels, scene.width * scene.height / 20) << "the bar should fill the view";
    // Left of the viewport: the dark side panel (text aside), not the white scene.
    int dark = 0;
    for (int y = 0; y < window.height; ++y)
        dark += window.pixel(x0 / 2, y)[0] < 80;
    EXPECT_GT(dark, window.height * 3 / 4);
}

TEST(EditorApp, the_frame_loop_runs_while_a_long_factorization_runs) {
    const std::string dir = test::temp_dir();
    const std::string mesh_path = dir + "/big.off";
    write_mesh(icosphere(6), mesh_path);  // 40962 vertices: the whole-mesh bi-Laplacian is slow
    HeadlessEditor h(options_for(mesh_path, dir + "/state"), 640, 480);
    h.frames(2);
    Editor& editor = h.app().editor();
    editor.execute(cmd(R"({"type": "set_method", "method": "bilaplacian"})"));
    editor.execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
    editor.execute(cmd(R"({"type": "add_anchor", "vertex": 5, "kind": "handle"})"));
    const auto start = std::chrono::steady_clock::now();
    int frames_while_preparing = 0;
    double worst_ms = 0;
    while (editor.busy()) {
        const bool preparing = editor.solve_status().phase == SolveStatus::Phase::Preparing;
        h.frame();
        if (preparing) {
            ++frames_while_preparing;
            worst_ms = std::max(worst_ms, h.app().last_frame_ms());
        }
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::minutes(5));
    }
    const double total_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::cout << frames_while_preparing << " frames while preparing, worst " << worst_ms
              << " ms, preparation and solve " << total_ms << " ms\n";
    EXPECT_GE(frames_while_preparing, 3) << "preparation took " << total_ms << " ms";
    // A frame that waited for the factorization would take about as long as it.
    EXPECT_LT(worst_ms, 0.5 * total_ms) << frames_while_preparing << " frames";
    EXPECT_TRUE(h.app().status().empty() || h.app().status().find("error") == std::string::npos);
}

TEST(EditorApp, a_saved_session_reopens_with_its_undo_history) {
    const std::string dir = test::temp_dir();
    const std::string session = dir + "/edit.json";
    MatrixXd saved_positions;
    std::vector<CommandJson> saved_commands;
    {
        HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/s1"));
        h.frames(2);
        Editor& e = h.app().editor();
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
        e.execute(cmd(R"({"type": "move_anchor", "vertex": 201, "position": [0.5, 0.2, 3.9]})"));
        h.settle();
        EXPECT_TRUE(h.app().unsaved());
        ASSERT_TRUE(h.app().save_session(session)) << h.app().status();
        EXPECT_FALSE(h.app().unsaved());
        saved_positions = e.display_positions();
        saved_commands = e.commands();
    }
    HeadlessEditor h(options_for("", dir + "/s2"));
    ASSERT_TRUE(h.app().open_session(session)) << h.app().status();
    h.settle();
    Editor& e = h.app().editor();
    // The camera the window showed was recorded before saving.
    ASSERT_EQ(e.commands().size(), saved_commands.size());
    EXPECT_EQ(e.commands(), saved_commands);
    EXPECT_LE(max_abs_diff(e.display_positions(), saved_positions), 1e-12);
    EXPECT_FALSE(h.app().unsaved());
    // Undo walks back through the session's own commands.
    ASSERT_TRUE(e.undo());  // the camera
    ASSERT_TRUE(e.undo());  // the move
    h.settle();
    EXPECT_GT(max_abs_diff(e.display_positions(), saved_positions), 0.1);
    ASSERT_TRUE(e.redo());
    h.settle();
    EXPECT_LE(max_abs_diff(e.display_positions(), saved_positions), 1e-12);
}

TEST(EditorApp, a_failed_save_changes_nothing_and_says_why) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(1);
    h.app().editor().execute(cmd(R"({"type": "add_anchor", "vertex": 3, "kind": "fixed"})"));
    EXPECT_FALSE(h.app().save_session(dir + "/no/such/folder/edit.json"));
    EXPECT_NE(h.app().status().find("could not save session"), std::string::npos);
    EXPECT_TRUE(h.app().unsaved());
    // A mesh that cannot be read leaves the current one open.
    EXPECT_FALSE(h.app().open_mesh(dir + "/missing.off"));
    EXPECT_EQ(h.app().editor().document().anchors.size(), 1u);
    EXPECT_NE(h.app().status().find("missing.off"), std::string::npos);
}

TEST(EditorApp, unsaved_edits_are_offered_back_by_the_next_editor) {
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    MatrixXd positions;
    {
        HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
        h.frames(1);
        Editor& e = h.app().editor();
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
        e.execute(cmd(R"({"type": "move_anchor", "vertex": 201, "position": [1, 0, 3.5]})"));
        h.settle();
        positions = e.display_positions();
        // The editor goes away with unsaved edits (as after a crash, the file stays).
    }
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
    h.frames(1);
    ASSERT_NE(h.app().recovery_offer(), "");
    EXPECT_NE(h.app().recovery_offer().find("3 commands"), std::string::npos)
        << h.app().recovery_offer();
    h.app().restore_recovery(true);
    h.settle();
    EXPECT_EQ(h.app().recovery_offer(), "");
    EXPECT_EQ(h.app().editor().commands().size(), 3u);
    EXPECT_LE(max_abs_diff(h.app().editor().display_positions(), positions), 1e-12);
    EXPECT_TRUE(h.app().unsaved());
}

TEST(EditorApp, recent_files_never_list_a_recovery_file_and_drop_what_is_gone) {
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    const std::string mesh = dir + "/bar.off";
    fs::copy_file(test::source_path("assets/meshes/bar.off"), mesh);
    {
        HeadlessEditor h(options_for(mesh, state));
        h.frames(1);
        h.app().editor().execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
        h.settle();
    }  // unsaved: the recovery file stays, as after a crash
    HeadlessEditor h(options_for(mesh, state));
    h.frames(1);
    ASSERT_NE(h.app().recovery_offer(), "");
    h.app().restore_recovery(true);
    h.settle();
    ASSERT_EQ(h.app().editor().commands().size(), 1u) << h.app().status();
    const std::vector<std::string>& recent = h.app().ui().recent_files;
    ASSERT_FALSE(recent.empty());
    for (const std::string& path : recent)
        EXPECT_FALSE(is_recovery_file(path)) << path;
    EXPECT_EQ(recent.front(), fs::absolute(mesh).lexically_normal().string());

    // A listed file that is gone: the failed open drops it from the list.
    const std::string gone = dir + "/gone.off";
    fs::copy_file(test::source_path("assets/meshes/bar.off"), gone);
    ASSERT_TRUE(h.app().open_mesh(gone, UnsavedEdits::Discard)) << h.app().status();
    ASSERT_EQ(h.app().ui().recent_files.front(), fs::absolute(gone).lexically_normal().string());
    fs::remove(gone);
    EXPECT_FALSE(h.app().open_mesh(gone));
    for (const std::string& path : h.app().ui().recent_files)
        EXPECT_NE(path, fs::absolute(gone).lexically_normal().string());
}

// ---- quitting: one path (File > Quit, Ctrl+Q, the close button), Save / Discard / Cancel ----

//! Whether the quit question is on screen (the popup stack of the last frame).
bool quit_question_open() {
    for (const ImGuiPopupData& p : GImGui->OpenPopupStack) {
        if (p.Window && std::string(p.Window->Name).starts_with("Quit with unsaved edits?"))
            return true;
    }
    return false;
}

void add_three_edits(Editor& e) {
    e.execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
    e.execute(cmd(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
    e.execute(cmd(R"({"type": "move_anchor", "vertex": 201, "position": [1, 0, 3.5]})"));
}

TEST(EditorAppQuit, without_unsaved_edits_the_close_button_quits_at_once) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(2);
    h.app().request_quit();
    EXPECT_TRUE(h.app().quit_requested());
}

TEST(EditorAppQuit, cancel_stays_and_keeps_the_edits) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(1);
    add_three_edits(h.app().editor());
    h.settle();
    h.app().request_quit();  // the close button
    EXPECT_FALSE(h.app().quit_requested());
    EXPECT_TRUE(h.app().ui().file_browser.quit_requested);  // the question is asked
    h.frames(3);
    EXPECT_TRUE(quit_question_open());
    h.app().answer_quit(ui::QuitAnswer::Cancel);
    h.frames(2);
    EXPECT_FALSE(h.app().quit_requested());
    EXPECT_FALSE(quit_question_open());
    EXPECT_TRUE(h.app().unsaved());
    EXPECT_EQ(h.app().editor().commands().size(), 3u);
}

TEST(EditorAppQuit, ctrl_q_asks_the_same_question) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(1);
    add_three_edits(h.app().editor());
    h.settle();
    ImGuiIO& io = h.io();
    io.KeyCtrl = true;
    io.KeysDown['Q'] = true;
    h.frame();
    io.KeysDown['Q'] = false;
    io.KeyCtrl = false;
    h.frames(3);
    EXPECT_FALSE(h.app().quit_requested());
    EXPECT_TRUE(quit_question_open());
}

TEST(EditorAppQuit, discard_quits_and_the_next_start_offers_nothing_back) {
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    {
        HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
        h.frames(1);
        add_three_edits(h.app().editor());
        h.settle();
        h.app().idle();  // autosave: the recovery file is written now
        h.app().request_quit();
        h.app().answer_quit(ui::QuitAnswer::Discard);
        EXPECT_TRUE(h.app().quit_requested());
    }
    EXPECT_TRUE(find_recoverable(state).empty());
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
    h.frames(1);
    EXPECT_EQ(h.app().recovery_offer(), "");
}

TEST(EditorAppQuit, a_quit_that_is_not_answered_keeps_the_edits_recoverable) {
    // Not a discard: an editor that goes away with the question open (killed, or the session
    // ended) leaves its edits to the next start, as before.
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    {
        HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
        h.frames(1);
        add_three_edits(h.app().editor());
        h.settle();
        h.app().request_quit();
    }
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
    h.frames(1);
    EXPECT_NE(h.app().recovery_offer().find("3 commands"), std::string::npos);
}

TEST(EditorAppQuit, save_writes_the_session_then_quits_and_leaves_nothing_to_recover) {
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    AppOptions o = options_for(test::source_path("assets/meshes/bar.off"), state);
    o.save_as = dir + "/quit.json";
    {
        HeadlessEditor h(o);
        h.frames(1);
        add_three_edits(h.app().editor());
        h.settle();
        h.app().request_quit();
        h.app().answer_quit(ui::QuitAnswer::Save);
        EXPECT_TRUE(h.app().quit_requested());
        EXPECT_FALSE(h.app().unsaved());
    }
    EXPECT_TRUE(find_recoverable(state).empty());
    HeadlessEditor h(options_for("", dir + "/state2"));
    ASSERT_TRUE(h.app().open_session(dir + "/quit.json")) << h.app().status();
    EXPECT_EQ(h.app().editor().commands().size(), 4u);  // the three and the camera
}

TEST(EditorAppQuit, save_that_fails_stays_open_with_the_reason) {
    const std::string dir = test::temp_dir();
    AppOptions o = options_for(test::source_path("assets/meshes/bar.off"), dir + "/state");
    o.save_as = dir + "/no/such/folder/quit.json";
    HeadlessEditor h(o);
    h.frames(1);
    add_three_edits(h.app().editor());
    h.settle();
    h.app().request_quit();
    h.app().answer_quit(ui::QuitAnswer::Save);
    EXPECT_FALSE(h.app().quit_requested());
    EXPECT_NE(h.app().status().find("could not save session"), std::string::npos);
    EXPECT_TRUE(h.app().unsaved());
}

// ---- Save mesh as ----------------------------------------------------------------------------

TEST(EditorAppSaveMesh, stl_ply_and_obj_hold_the_shown_mesh_and_read_back) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    h.frames(1);
    add_three_edits(h.app().editor());
    h.app().editor().execute(cmd(R"({"type": "show_field", "field": "mean_curvature"})"));
    h.settle();
    const MatrixXd shown = h.app().editor().display_positions();
    for (const char* name : {"x.stl", "x.ply", "x.obj", "x.off"}) {
        SCOPED_TRACE(name);
        const std::string path = dir + "/" + name;
        ASSERT_TRUE(h.app().save_mesh(path)) << h.app().status();
        EXPECT_FALSE(fs::exists(path + ".off"));
        const Mesh back = read_mesh(path);
        ASSERT_EQ(back.num_faces(), h.app().editor().rest().num_faces());
        if (std::string(name) == "x.stl") {
            // Single precision, vertices renumbered by first appearance: compare as a set.
            ASSERT_EQ(back.num_vertices(), shown.rows());
            double worst = 0;
            for (int v = 0; v < back.num_vertices(); ++v) {
                double nearest = 1e300;
                for (int w = 0; w < shown.rows(); ++w)
                    nearest = std::min(nearest, (back.positions().row(v) - shown.row(w)).norm());
                worst = std::max(worst, nearest);
            }
            EXPECT_LE(worst, 1e-6);
        } else {
            EXPECT_EQ(max_abs_diff(back.positions(), shown), 0.0);
        }
    }
    std::ifstream ply(dir + "/x.ply");
    const std::string text((std::istreambuf_iterator<char>(ply)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("property uchar red"), std::string::npos) << "the field as colours";
    std::ifstream obj(dir + "/x.obj");
    const std::string otext((std::istreambuf_iterator<char>(obj)),
                            std::istreambuf_iterator<char>());
    EXPECT_NE(otext.find("\nvn "), std::string::npos) << "normals";
}

TEST(EditorAppSaveMesh, a_ply_files_vertex_colours_are_shown_and_kept_on_export) {
    const std::string dir = test::temp_dir();
    const Mesh bar = read_mesh(test::source_path("assets/meshes/bar.off"));
    MatrixXd red = MatrixXd::Zero(bar.num_vertices(), 3);
    red.col(0).setOnes();
    MeshAttributes attributes;
    attributes.colors = &red;
    const std::string path = dir + "/red_bar.ply";
    write_mesh(bar, path, attributes);
    HeadlessEditor h(options_for(path, dir + "/state"));
    h.frames(3);
    const auto red_pixels = [&h] {
        const Image scene = h.app().read_viewport();
        int n = 0;
        for (int y = 0; y < scene.height; ++y) {
            for (int x = 0; x < scene.width; ++x) {
                const std::uint8_t* p = scene.pixel(x, y);
                n += p[0] > 120 && p[1] < 60 && p[2] < 60;
            }
        }
        return n;
    };
    const int shown = red_pixels();
    EXPECT_GT(shown, 1000) << "the file's colours on the surface";
    h.app().ui().show_vertex_colors = false;  // View -> Vertex colours off
    h.app().note_input();
    h.frames(3);
    EXPECT_LT(red_pixels(), shown / 100);
    // Written back with the mesh.
    ASSERT_TRUE(h.app().save_mesh(dir + "/out.ply")) << h.app().status();
    ReadAttributes back;
    read_mesh(dir + "/out.ply", back);
    EXPECT_EQ(back.colors, red);
}

// ---- drawing only on change ------------------------------------------------------------------

//! A window loop over `steps` wake-ups with no input: idle() always, a frame only when the app
//! asks for one. Returns the frames drawn.
int idle_loop(HeadlessEditor& h, int steps) {
    int frames = 0;
    for (int i = 0; i < steps; ++i) {
        h.app().idle();
        if (h.app().frame_needed()) {
            h.frame();
            ++frames;
        }
    }
    return frames;
}

//! The status bar's message, if one shows, reaches its end (its start moved back by its time,
//! no sleep): the window wakes for it no later than then, draws one frame that clears it,
//! and has nothing to wake for after.
void end_status_message(HeadlessEditor& h) {
    ui::StatusClock& clock = h.app().ui().status_clock;
    if (clock.ended)
        return;
    EXPECT_LE(h.app().idle_timeout(), ui::kStatusMessageSeconds + 0.1);
    EXPECT_FALSE(h.app().frame_needed());
    clock.since -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(ui::kStatusMessageSeconds));
    EXPECT_TRUE(h.app().frame_needed());
    EXPECT_EQ(idle_loop(h, 1), 1);
    EXPECT_TRUE(clock.ended);
    EXPECT_EQ(idle_loop(h, 300), 0);
}

TEST(EditorAppIdle, an_idle_editor_draws_no_frame) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    // Opening settles within a few frames, then nothing is drawn: 5 s of 60 Hz wake-ups.
    const int opening = idle_loop(h, 20);
    EXPECT_GT(opening, 0);
    EXPECT_LE(opening, 10);
    EXPECT_FALSE(h.app().frame_needed());
    EXPECT_EQ(idle_loop(h, 300), 0);
    // The "opened ..." message ends on its own: one wake-up then, no frame before.
    end_status_message(h);
    EXPECT_EQ(h.app().idle_timeout(), std::numeric_limits<double>::infinity());
}

TEST(EditorAppIdle, an_edit_a_result_and_input_each_draw_then_it_is_idle_again) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"));
    idle_loop(h, 20);
    ASSERT_FALSE(h.app().frame_needed());

    // A command from outside a frame (a test, a drop): frames until its solve is shown.
    add_three_edits(h.app().editor());
    EXPECT_TRUE(h.app().frame_needed());
    const MatrixXd before = h.app().editor().display_positions();
    int frames = 0;
    for (int i = 0; i < 20000 && (h.app().frame_needed() || h.app().editor().busy()); ++i) {
        h.app().idle();
        if (h.app().frame_needed()) {
            h.frame();
            ++frames;
        }
    }
    EXPECT_GT(frames, 0);
    EXPECT_GT(max_abs_diff(h.app().editor().display_positions(), before), 0.1)
        << "the solve's result reached the display";
    EXPECT_FALSE(h.app().editor().busy());
    // Unsaved edits already in the recovery file: nothing to draw and nothing to wake for
    // once the status message has ended.
    EXPECT_EQ(idle_loop(h, 300), 0);
    end_status_message(h);
    EXPECT_EQ(h.app().idle_timeout(), std::numeric_limits<double>::infinity());

    // Input: a frame for it and a few while ImGui settles, then none.
    h.io().MousePos = ImVec2(700, 400);
    h.app().note_input();
    const int after_input = idle_loop(h, 50);
    EXPECT_GE(after_input, 1);
    EXPECT_LE(after_input, 5);
    EXPECT_EQ(idle_loop(h, 300), 0);
}

TEST(EditorApp, a_session_saved_after_a_failed_solve_reopens_and_restores) {
    // A failing solve: bi-Laplacian, a handle and a fixed anchor, an ROI containing neither.
    // The solve fails; the editor goes on; the saved session and the recovery file must reopen.
    const std::string dir = test::temp_dir();
    const std::string session = dir + "/failed.json";
    const std::string mesh = test::source_path("assets/meshes/bar.off");
    MatrixXd positions;
    std::string problem;
    {
        HeadlessEditor h(options_for(mesh, dir + "/s1"));
        h.frames(1);
        Editor& e = h.app().editor();
        e.execute(cmd(R"({"type": "set_method", "method": "bilaplacian"})"));
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
        e.execute(cmd(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
        e.execute(cmd(R"({"type": "move_anchor", "vertex": 201, "position": [0.5, 0.2, 3.9]})"));
        e.execute(cmd(R"({"type": "roi_set", "vertices": [90, 91, 92, 93, 94, 95]})"));
        h.settle();
        problem = e.problem();
        ASSERT_NE(problem, "");
        ASSERT_TRUE(h.app().save_session(session)) << h.app().status();
        positions = e.display_positions();
        e.execute(cmd(R"({"type": "camera", "yaw": 12})"));  // unsaved: a recovery file stays
    }
    {
        HeadlessEditor h(options_for("", dir + "/s2"));
        ASSERT_TRUE(h.app().open_session(session)) << h.app().status();
        h.settle();
        EXPECT_EQ(h.app().editor().display_positions(), positions);
        EXPECT_EQ(h.app().editor().problem(), problem);
    }
    HeadlessEditor h(options_for(mesh, dir + "/s1"));
    h.frames(1);
    ASSERT_NE(h.app().recovery_offer(), "");
    h.app().restore_recovery(true);
    h.settle();
    EXPECT_EQ(h.app().recovery_offer(), "") << h.app().status();
    EXPECT_EQ(h.app().editor().commands().size(), 7u);
    EXPECT_EQ(h.app().editor().display_positions(), positions);
}

}  // namespace
}  // namespace lapedit

namespace lapedit {
namespace {

// A document opened from a session, edited, then lost in a crash, comes back bound to its
// session file (Save writes there, no "Save as" needed); and restoring checks the mesh's SHA-256.
TEST(EditorApp, a_restored_document_keeps_its_session_file) {
    const std::string dir = test::temp_dir();
    const std::string mesh = dir + "/bar.off";
    fs::copy_file(test::source_path("assets/meshes/bar.off"), mesh);
    const std::string session = dir + "/edit.json";
    {
        HeadlessEditor h(options_for(mesh, dir + "/s0"));
        h.frames(1);
        h.app().editor().execute(cmd(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
        h.settle();
        ASSERT_TRUE(h.app().save_session(session)) << h.app().status();
    }
    const std::string state = dir + "/state";
    {
        // Opened (not saved) in this editor, then edited and "crashed".
        AppOptions o = options_for("", state);
        o.session_path = session;
        HeadlessEditor h(o);
        h.frames(1);
        h.app().editor().execute(cmd(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
        h.settle();
        h.frames(1);  // the autosave
    }
    {
        HeadlessEditor h(options_for(mesh, state));
        h.frames(1);
        ASSERT_NE(h.app().recovery_offer(), "");
        EXPECT_NE(h.app().recovery_offer().find(fs::absolute(session).string()), std::string::npos)
            << h.app().recovery_offer();
        h.app().restore_recovery(true);
        h.settle();
        const std::vector<CommandJson>& commands = h.app().editor().commands();
        ASSERT_GE(commands.size(), 2u) << h.app().status();
        EXPECT_EQ(commands.back().value("vertex", -1), 201);
        EXPECT_EQ(fs::absolute(h.app().session_path()), fs::absolute(session));
        // Crash again before saving: the new recovery file still names the session.
        h.app().editor().execute(cmd(R"({"type": "add_anchor", "vertex": 100, "kind": "fixed"})"));
        h.settle();
        h.frames(1);
    }
    {
        // The mesh file changed meanwhile: the restore is refused with the reason.
        std::ofstream(mesh, std::ios::app) << "# changed\n";
        HeadlessEditor h(options_for(test::source_path("assets/meshes/bar.off"), state));
        h.frames(1);
        ASSERT_NE(h.app().recovery_offer(), "");
        EXPECT_NE(h.app().recovery_offer().find(fs::absolute(session).string()), std::string::npos)
            << h.app().recovery_offer();
        h.app().restore_recovery(true);
        EXPECT_NE(h.app().status().find("SHA-256"), std::string::npos) << h.app().status();
        EXPECT_NE(h.app().recovery_offer(), "") << "the offer stays";
    }
}

}  // namespace
}  // namespace lapedit
