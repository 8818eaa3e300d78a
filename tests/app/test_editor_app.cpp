// The editor application, headless: frames, the window == offscreen scene, the frame loop
// during a long factorization, sessions with undo history, recovery after an editor went away.

#include <chrono>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "engine/geometry/io.h"
#include "engine/geometry/shapes.h"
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

Command cmd(const std::string& json) {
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
    std::vector<Command> saved_commands;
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

TEST(EditorApp, a_session_saved_after_a_failed_solve_reopens_and_restores) {
    // Issue 13.1: bi-Laplacian, a handle and a fixed anchor, an ROI containing neither. The
    // solve fails; the editor goes on; the saved session and the recovery file must reopen.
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
