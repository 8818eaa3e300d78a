// End to end: the real editor window under Xvfb, driven by X input (xdotool, XTEST) the way a
// person would: a fixed anchor (shift-click), a handle placed by CTRL-drag, SPACE, a live drag
// of the handle, undo, redo, Ctrl+S, Ctrl+Q. Then the saved session is replayed headlessly
// (DISPLAY unset) and must reproduce the mesh and the picture the window showed at exit
// (--dump-on-exit).
//
// Where to click comes from the same camera code the editor starts with (document_camera on
// the rest pose) and the window layout (side panel, menu bar, status bar); where the handle
// must end up is computed here from the cursor positions (a ray onto the screen-parallel plane
// through the dragged point), not taken from the editor.

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/recovery.h"
#include "engine/geometry/io/io.h"
#include "engine/render/camera.h"
#include "engine/render/image_diff.h"
#include "engine/render/picking.h"
#include "engine/scene/document_scene.h"
#include "tests/gui/editor_window.h"
#include "tests/gui/gui_driver.h"
#include "tests/gui/gui_layout.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using test::aim_at;
using test::BarScene;
using test::EditorWindow;
using test::GuiTestError;
using test::json_point;
using test::kHeight;
using test::kRepeatableKeyHold;
using test::kWidth;
using test::Millis;
using test::on_view_plane;
using test::seconds_since;
using test::str;
using test::View;
using test::WindowLayout;

void write_failure_images(const std::string& dir, const std::string& name,
                          const std::string& expected, const Image& actual,
                          const ImageDiffResult& diff) {
    const std::string a = dir + "/" + name + ".actual.png", d = dir + "/" + name + ".diff.png";
    write_png(a, actual);
    if (!diff.diff.empty())
        write_png(d, diff.diff);
    std::cout << "  " << name << ": " << diff.summary() << "\n    expected: " << expected
              << "\n    actual: " << a << "\n    diff:   " << d << "\n";
}

TEST(GuiEndToEnd, edits_by_x_input_replay_to_the_same_mesh_and_picture) {
    const auto start = Clock::now();
    const std::string dir = test::temp_dir();
    const BarScene bar;
    const auto& [mesh_path, rest, diag, view, picker] = bar;

    // B, a fixed anchor, at the far left of the picture; A, the handle, at the far right.
    const test::AimedEnds ends = test::aimed_ends(bar);
    const int a = ends.right, b = ends.left;
    const Eigen::Vector2i at_a = ends.at_right, at_b = ends.at_left;
    ASSERT_GE(a, 0) << "no vertex can be aimed at";
    ASSERT_GT(at_a.x() - at_b.x(), view.layout.viewport_width() / 4) << "A and B too close";
    // Empty background: a click there selects nothing (and the cursor there hovers nothing).
    const Eigen::Vector2i corner(view.layout.viewport_x() + 15, view.layout.viewport_y() + 15);
    ASSERT_FALSE(picker.pick(view.camera.ray_through_pixel(15, 15)));

    // Where the handle goes: CTRL-drag from A to 110 px above it, then the live drag moves the
    // handle 120 px to the right (the mid-drag picture is taken halfway).
    const Eigen::Vector2i release1 = at_a + Eigen::Vector2i(-10, -110);
    const Vector3d p1 =
        on_view_plane(view.camera, rest.positions().row(a).transpose(), view.to_viewport(release1));
    const Eigen::Vector2i grab2 = view.to_window(p1);
    const Eigen::Vector2i middle2 = grab2 + Eigen::Vector2i(60, 0);
    const Eigen::Vector2i release2 = grab2 + Eigen::Vector2i(120, 0);
    const Vector3d p2 = on_view_plane(view.camera, p1, view.to_viewport(release2));
    std::cout << "  A = vertex " << a << " at window (" << at_a.transpose() << "), B = vertex " << b
              << " at (" << at_b.transpose() << ")\n";

    EditorWindow s(dir, mesh_path);
    std::vector<Image> shots;  // the viewports of the F12 window shots
    try {
        s.open();
        std::cout << "  window up after " << seconds_since(start) << " s\n";
        s.move_to(corner);

        // Shift-click B: a fixed anchor.
        s.move_to(at_b);
        s.hold("shift");
        s.press();
        s.release();
        s.let_go("shift");
        s.require(s.wait_until([&] { return s.unsaved(); }, Millis(10000)),
                  "shift-click on B did not change the document (window title \"" + s.title() +
                      "\" has no '*'): are the viewport tools (ui/tools) in this build?");

        // CTRL-drag from A: a handle placed where the button is released.
        s.move_to(at_a);
        s.hold("ctrl");
        s.press();
        s.move_to(release1, 6);
        s.release();
        s.let_go("ctrl");

        s.tap("space");  // update

        s.move_to(corner);
        shots.push_back(viewport_of(s.window_shot(), view.layout));  // 0: before the drag

        // The live drag of the handle's marker.
        s.move_to(grab2);
        s.press();
        s.move_to(middle2, 4);
        test::pause_step(2);
        shots.push_back(viewport_of(s.window_shot(), view.layout));  // 1: mid-drag
        s.move_to(release2, 4);
        s.release();

        s.move_to(corner);
        shots.push_back(viewport_of(s.window_shot(), view.layout));  // 2: after the drag

        s.hold("ctrl");
        s.tap("z", kRepeatableKeyHold);
        s.let_go("ctrl");
        shots.push_back(viewport_of(s.window_shot(), view.layout));  // 3: undone

        s.hold("ctrl");
        s.hold("shift");
        s.tap("z", kRepeatableKeyHold);
        s.let_go("shift");
        s.let_go("ctrl");
        shots.push_back(viewport_of(s.window_shot(), view.layout));  // 4: redone

        // A click on the background deselects (the replay draws no selection).
        s.press();
        s.release();

        s.save(dir + "/e2e.json");
        s.quit();
    } catch (const std::exception& e) {
        FAIL() << e.what() << "\n" << s.app().describe();
    }
    const std::optional<int> rc = s.app().wait_for_exit(Millis(30000));
    ASSERT_TRUE(rc) << "Ctrl+Q did not close the editor within 30 s\n" << s.app().describe();
    ASSERT_EQ(*rc, 0) << s.app().describe();
    EXPECT_EQ(s.app().stderr_text(), "") << "the editor reported errors";
    const double interactive_s = seconds_since(start);
    std::cout << "  editor closed after " << interactive_s << " s\n";

    // --- The saved session: the commands in the order they were made, with the targets the
    // cursor positions imply.
    const json session = json::parse(test::read_text(dir + "/e2e.json"));
    const json& cmds = session.at("commands");
    std::vector<std::string> types;
    for (const json& c : cmds)
        types.push_back(c.at("type").get<std::string>());
    const std::vector<std::string> expected_types = {"add_anchor", "add_anchor", "update",
                                                     "move_anchor", "camera"};
    ASSERT_EQ(types, expected_types) << cmds.dump(1);
    EXPECT_EQ(cmds[0].at("vertex"), b);
    EXPECT_EQ(cmds[0].at("kind"), "fixed");
    EXPECT_EQ(cmds[1].at("vertex"), a);
    EXPECT_EQ(cmds[1].at("kind"), "handle");
    const double tol = 1e-9 * diag;
    EXPECT_LE((json_point(cmds[1].at("position")) - p1).norm(), tol)
        << "placed at " << cmds[1].at("position") << ", the cursor implies " << str(p1);
    EXPECT_EQ(cmds[3].at("vertex"), a);
    EXPECT_LE((json_point(cmds[3].at("position")) - p2).norm(), tol)
        << "moved to " << cmds[3].at("position") << ", the cursor implies " << str(p2);
    const CameraState cam = camera_state_from(view.camera);
    EXPECT_LE((json_point(cmds[4].at("target")) - cam.target).norm(), tol);
    EXPECT_NEAR(cmds[4].at("distance").get<double>(), cam.distance, tol);
    EXPECT_NEAR(cmds[4].at("yaw").get<double>(), cam.yaw, 1e-9);
    EXPECT_NEAR(cmds[4].at("pitch").get<double>(), cam.pitch, 1e-9);

    // A save followed by a clean exit leaves nothing to recover.
    EXPECT_TRUE(find_recoverable(dir + "/state").empty());

    // --- What the window showed at exit.
    const std::string dump = dir + "/dump";
    ASSERT_TRUE(fs::exists(dump + "/final.off")) << s.app().describe();
    const Mesh shown = read_mesh(dump + "/final.off");
    ASSERT_EQ(shown.num_vertices(), rest.num_vertices());
    // The anchors sit on their targets (soft anchors are restored after the solve), and the
    // bar bent: the handle moved by much more than the tolerance.
    EXPECT_LE((shown.positions().row(b) - rest.positions().row(b)).norm(), tol);
    EXPECT_LE((shown.positions().row(a).transpose() - p2).norm(), tol);
    EXPECT_GT((p2 - rest.positions().row(a).transpose()).norm(), 0.1 * diag);
    const Image scene = read_image(dump + "/scene.png");
    const Image window = read_image(dump + "/window.png");
    ASSERT_EQ(scene.width, view.layout.viewport_width());
    ASSERT_EQ(scene.height, view.layout.viewport_height());
    ASSERT_EQ(window.width, kWidth);
    ASSERT_EQ(window.height, kHeight);
    // The viewport is where the layout says: the scene sits in the window 1:1 there.
    const ImageDiffResult placed =
        compare_images(scene, viewport_of(window, view.layout),
                       {.channel_threshold = 0, .max_differing_fraction = 0.001});
    EXPECT_TRUE(placed.match) << "the scene is not at the layout's viewport: " << placed.summary();

    // --- The pictures along the way (viewport parts of the F12 shots).
    ASSERT_EQ(shots.size(), 5u);
    const ImageDiffOptions same_state{.channel_threshold = 8, .max_differing_fraction = 0.002};
    const ImageDiffResult undone = compare_images(shots[0], shots[3], same_state);
    EXPECT_TRUE(undone.match) << "after Ctrl+Z the view should be as before the drag: "
                              << undone.summary();
    if (!undone.match)
        write_failure_images(dir, "undone", dir + "/lapedit-window-1.png (viewport)", shots[3],
                             undone);
    const ImageDiffResult redone = compare_images(shots[2], shots[4], same_state);
    EXPECT_TRUE(redone.match) << "after Ctrl+Shift+Z the view should be as after the drag: "
                              << redone.summary();
    if (!redone.match)
        write_failure_images(dir, "redone", dir + "/lapedit-window-3.png (viewport)", shots[4],
                             redone);
    EXPECT_FALSE(compare_images(shots[0], shots[2], same_state).match)
        << "the drag changed nothing";
    // Live: halfway through the drag the bar already reaches the cursor (A is the rightmost
    // vertex and sits on its target), and before the drag it did not.
    const int mid_x = middle2.x() - view.layout.viewport_x();
    const int end_x = release2.x() - view.layout.viewport_x();
    const test::Coverage before = test::coverage(shots[0]), during = test::coverage(shots[1]),
                         after = test::coverage(shots[2]);
    EXPECT_LT(before.x1, mid_x - 30);
    EXPECT_GE(during.x1, mid_x - 4) << "the mid-drag picture does not show the live edit";
    EXPECT_LT(during.x1, end_x - 30);
    EXPECT_GE(after.x1, end_x - 2);
    std::cout << "  right edge of the bar: " << before.x1 << " before, " << during.x1
              << " mid-drag (cursor " << mid_x << "), " << after.x1 << " after (cursor " << end_x
              << ")\n";

    // --- The replay, headless: the same mesh and the same picture.
    const auto replay_start = Clock::now();
    const std::string out = dir + "/replay";
    const std::string size = std::to_string(scene.width) + "x" + std::to_string(scene.height);
    const test::RunResult r = test::run_command(
        {test::lapedit_binary(), "replay", dir + "/e2e.json", "--out", out, "--size", size},
        {"DISPLAY", "WAYLAND_DISPLAY"}, dir + "/replay");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    std::cout << "  replay took " << seconds_since(replay_start) << " s\n";
    const Mesh replayed = read_mesh(out + "/final.off");
    ASSERT_EQ(replayed.num_vertices(), shown.num_vertices());
    const double mesh_error = (replayed.positions() - shown.positions()).cwiseAbs().maxCoeff();
    EXPECT_LE(mesh_error, 1e-12 * diag) << "the replayed mesh differs from the window's";
    std::cout << "  replayed mesh vs window: max |difference| = " << mesh_error << " ("
              << mesh_error / diag << " of the diagonal)\n";

    const Image final_image = read_image(out + "/final.png");
    const ImageDiffResult d = compare_images(scene, final_image, same_state);
    EXPECT_TRUE(d.match) << "the replay's final.png differs from the window's view: "
                         << d.summary();
    if (!d.match)
        write_failure_images(dir, "replay_final", dump + "/scene.png", final_image, d);
    std::cout << "  replay final.png vs window: " << d.summary() << "\n";
    std::cout << "  total " << seconds_since(start) << " s\n";
}

// Input that arrives faster than frames: a 300 ms frame (LAPEDIT_TEST_FRAME_DELAY_MS, what a
// 104K mesh costs on llvmpipe) and events 10-30 ms apart, each burst one xdotool run. ImGui
// 1.86 samples the input once per frame; the window queues the events and hands them over one
// transition per frame (ui/input_queue.h), so nothing merges or gets lost:
//  - shift-click B: a fixed anchor (Shift is still down in the frame of the press);
//  - click A, then press again 30 ms later and drag: a handle, then a drag of it (not an orbit);
//  - Ctrl+S, Ctrl+Z twice, Ctrl+S, Ctrl+Q, each with 12 ms between its events.
TEST(GuiEndToEnd, fast_input_across_slow_frames_loses_nothing) {
    const std::string dir = test::temp_dir();
    const BarScene bar;
    const auto& [mesh_path, rest, diag, view, picker] = bar;
    const test::AimedEnds ends = test::aimed_ends(bar);
    const int a = ends.right, b = ends.left;
    const Eigen::Vector2i at_a = ends.at_right, at_b = ends.at_left;
    ASSERT_GE(a, 0);
    const Eigen::Vector2i release = at_a + Eigen::Vector2i(-20, -90);
    const Vector3d target =
        on_view_plane(view.camera, rest.positions().row(a).transpose(), view.to_viewport(release));
    const auto pos = [](const Eigen::Vector2i& w) {
        return std::vector<std::string>{"mousemove", std::to_string(w.x()), std::to_string(w.y())};
    };
    const auto session_types = [&] {
        std::vector<std::string> types;
        try {
            // Kept in a local: a range-for over a member of a temporary would dangle.
            const json session = json::parse(test::read_text(dir + "/e2e.json"));
            for (const json& c : session.at("commands"))
                types.push_back(c.at("type").get<std::string>());
        } catch (const std::exception&) {
            types = {"(unreadable)"};
        }
        return types;
    };
    const std::vector<std::vector<std::string>> ctrl_s = {
        {"keydown", "ctrl"}, {"sleep", "0.012"}, {"keydown", "s"}, {"sleep", "0.012"},
        {"keyup", "s"},      {"sleep", "0.012"}, {"keyup", "ctrl"}};

    EditorWindow s(dir, mesh_path, {"LAPEDIT_TEST_FRAME_DELAY_MS=300"});
    json first;
    try {
        s.open();
        s.burst({pos(at_b),
                 {"keydown", "shift"},
                 {"sleep", "0.01"},
                 {"mousedown", "1"},
                 {"sleep", "0.01"},
                 {"mouseup", "1"},
                 {"sleep", "0.01"},
                 {"keyup", "shift"}});
        const Eigen::Vector2i mid = (at_a + release) / 2;
        s.burst({pos(at_a),
                 {"mousedown", "1"},
                 {"sleep", "0.01"},
                 {"mouseup", "1"},
                 {"sleep", "0.03"},
                 {"mousedown", "1"},
                 {"sleep", "0.02"},
                 pos(mid),
                 {"sleep", "0.02"},
                 pos(release),
                 {"sleep", "0.02"},
                 {"mouseup", "1"}});
        s.burst(ctrl_s);
        s.require(s.wait_until([&] { return fs::exists(dir + "/e2e.json") && !s.unsaved(); },
                               Millis(60000)),
                  "Ctrl+S (12 ms apart) did not save");
        first = json::parse(test::read_text(dir + "/e2e.json"));
        std::cout << "  first save: " << first.at("commands").size() << " commands\n";
        // Two undos: the camera command the save recorded, then the drag.
        s.burst({{"keydown", "ctrl"},
                 {"sleep", "0.012"},
                 {"keydown", "z"},
                 {"sleep", "0.012"},
                 {"keyup", "z"},
                 {"sleep", "0.012"},
                 {"keydown", "z"},
                 {"sleep", "0.012"},
                 {"keyup", "z"},
                 {"sleep", "0.012"},
                 {"keyup", "ctrl"}});
        s.require(s.wait_until([&] { return s.unsaved(); }, Millis(60000)),
                  "Ctrl+Z (12 ms apart) changed nothing");
        s.burst(ctrl_s);
        s.require(s.wait_until(
                      [&] {
                          return !s.unsaved() &&
                                 session_types() != std::vector<std::string>{"(unreadable)"} &&
                                 session_types().size() == 3;
                      },
                      Millis(60000)),
                  "the second Ctrl+S did not save the undone session");
        s.burst({{"keydown", "ctrl"},
                 {"sleep", "0.012"},
                 {"keydown", "q"},
                 {"sleep", "0.012"},
                 {"keyup", "q"},
                 {"sleep", "0.012"},
                 {"keyup", "ctrl"}});
    } catch (const std::exception& e) {
        FAIL() << e.what() << "\n" << s.app().describe();
    }
    const std::optional<int> rc = s.app().wait_for_exit(Millis(60000));
    ASSERT_TRUE(rc) << "Ctrl+Q (12 ms apart) did not close the editor\n" << s.app().describe();
    EXPECT_EQ(*rc, 0) << s.app().describe();

    const json& cmds = first.at("commands");
    std::vector<std::string> types;
    for (const json& c : cmds)
        types.push_back(c.at("type").get<std::string>());
    ASSERT_EQ(types,
              (std::vector<std::string>{"add_anchor", "add_anchor", "move_anchor", "camera"}))
        << cmds.dump(1);
    EXPECT_EQ(cmds[0].at("vertex"), b);
    EXPECT_EQ(cmds[0].at("kind"), "fixed") << "the shift-click lost its Shift";
    EXPECT_EQ(cmds[1].at("vertex"), a);
    EXPECT_EQ(cmds[1].at("kind"), "handle");
    EXPECT_EQ(cmds[2].at("vertex"), a);
    EXPECT_LE((json_point(cmds[2].at("position")) - target).norm(), 1e-9 * diag)
        << "dragged to " << cmds[2].at("position") << ", the cursor implies " << str(target);
    // The camera did not orbit: the click and the press stayed apart.
    const CameraState cam = camera_state_from(view.camera);
    EXPECT_NEAR(cmds[3].at("yaw").get<double>(), cam.yaw, 1e-9);
    EXPECT_NEAR(cmds[3].at("pitch").get<double>(), cam.pitch, 1e-9);
    // Both undos happened: the drag is gone, the camera recorded again.
    EXPECT_EQ(session_types(), (std::vector<std::string>{"add_anchor", "add_anchor", "camera"}));
}

//! Viewport-pixel bounds of the projections of `ids`, widened by `margin` and then until no
//! vertex of the mesh projects within 1.5 px of an edge, so the editor's box and this test agree
//! on every vertex whatever the rounding.
struct Box {
    Eigen::Vector2d lo, hi;
};
Box box_around(const View& view, const Mesh& mesh, const std::vector<int>& ids, double margin) {
    Box b{Eigen::Vector2d::Constant(1e300), Eigen::Vector2d::Constant(-1e300)};
    for (const int v : ids) {
        const Vector3d q = view.camera.project(mesh.positions().row(v).transpose());
        b.lo = b.lo.cwiseMin(q.head<2>());
        b.hi = b.hi.cwiseMax(q.head<2>());
    }
    b.lo = (b.lo.array() - margin).floor();
    b.hi = (b.hi.array() + margin).ceil();
    for (bool moved = true; moved;) {
        moved = false;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const Vector3d q = view.camera.project(mesh.positions().row(v).transpose());
            for (int k = 0; k < 2; ++k) {
                if (std::abs(q[k] - b.lo[k]) < 1.5) {
                    b.lo[k] -= 2;
                    moved = true;
                }
                if (std::abs(q[k] - b.hi[k]) < 1.5) {
                    b.hi[k] += 2;
                    moved = true;
                }
            }
        }
    }
    return b;
}

//! What a box over `b` must select, by brute force: inside the box and visible (the first hit
//! of the ray through the vertex's pixel is not clearly in front of it). `unsure` gets the
//! vertices too close to call either way.
std::set<int> visible_in_box(const View& view, const Picker& picker, const Mesh& mesh, const Box& b,
                             double diag, std::set<int>& unsure) {
    std::set<int> ids;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const Vector3d p = mesh.positions().row(v).transpose();
        const Vector3d q = view.camera.project(p);
        if (q.x() < b.lo.x() || q.x() > b.hi.x() || q.y() < b.lo.y() || q.y() > b.hi.y())
            continue;
        const Ray ray = view.camera.ray_through_pixel(q.x(), q.y());
        const auto hit = picker.pick(ray);
        const double t_vertex = (p - ray.origin).dot(ray.direction);
        const double t_hit = hit ? (hit->point - ray.origin).dot(ray.direction) : 1e300;
        if (t_hit >= t_vertex - 1e-6 * diag)
            ids.insert(v);
        else if (t_hit >= t_vertex - 1e-2 * diag)
            unsure.insert(v);
    }
    return ids;
}

// Region handles in the window: box-select the bar's near end and make it a fixed group
// (Ctrl+Shift+G), box-select the far end and make it a handle group (Ctrl+G), then R, Z, 4, 5,
// Enter turns it 45 degrees about world z through its centroid. The saved session must
// hold the visible vertices of each box and that rotation, and its headless replay must give
// the mesh the window showed.
TEST(GuiEndToEnd, box_selected_group_rotated_by_keys_replays_to_the_same_mesh) {
    const std::string dir = test::temp_dir();
    const BarScene bar;
    const auto& [mesh_path, rest, diag, view, picker] = bar;
    // The bar runs along z: its two ends, a little more than one ring of the 24 each.
    const double z0 = rest.positions().col(2).minCoeff(), z1 = rest.positions().col(2).maxCoeff();
    std::vector<int> near_end, far_end;
    for (int v = 0; v < rest.num_vertices(); ++v) {
        if (rest.positions()(v, 2) <= z0 + 0.1 * (z1 - z0))
            near_end.push_back(v);
        if (rest.positions()(v, 2) >= z1 - 0.1 * (z1 - z0))
            far_end.push_back(v);
    }
    const Box fixed_box = box_around(view, rest, near_end, 4);
    const Box handle_box = box_around(view, rest, far_end, 4);
    std::set<int> unsure;
    const std::set<int> want_fixed = visible_in_box(view, picker, rest, fixed_box, diag, unsure);
    const std::set<int> want_handle = visible_in_box(view, picker, rest, handle_box, diag, unsure);
    ASSERT_GE(want_fixed.size(), 4u);
    ASSERT_GE(want_handle.size(), 4u);
    for (const int v : want_fixed)
        ASSERT_FALSE(want_handle.count(v)) << "the boxes overlap at vertex " << v;
    const auto window_at = [&](const Eigen::Vector2d& q) {
        return Eigen::Vector2i(int(q.x()) + view.layout.viewport_x(),
                               int(q.y()) + view.layout.viewport_y());
    };
    const Eigen::Vector2i corner(view.layout.viewport_x() + 15, view.layout.viewport_y() + 15);

    EditorWindow s(dir, mesh_path);
    try {
        s.open();
        s.move_to(corner);
        s.tap("v");  // the Region tool
        const auto box_select = [&](const Box& b) {
            s.move_to(window_at(b.lo));
            s.press();
            s.move_to(window_at(b.hi), 6);
            s.release();
        };
        box_select(fixed_box);
        s.require(s.wait_until([&] { return s.unsaved(); }, Millis(10000)),
                  "the box selected nothing");
        s.hold("ctrl");
        s.hold("shift");
        s.tap("g");
        s.let_go("shift");
        s.let_go("ctrl");
        box_select(handle_box);
        s.hold("ctrl");
        s.tap("g");
        s.let_go("ctrl");
        // The cursor stays put from R to Enter: the typed angle decides.
        s.tap("r");
        s.tap("z");
        s.tap("4");
        s.tap("5");
        s.tap("Return");
        s.save(dir + "/e2e.json");
        s.quit();
    } catch (const std::exception& e) {
        FAIL() << e.what() << "\n" << s.app().describe();
    }
    const std::optional<int> rc = s.app().wait_for_exit(Millis(30000));
    ASSERT_TRUE(rc) << "Ctrl+Q did not close the editor\n" << s.app().describe();
    ASSERT_EQ(*rc, 0) << s.app().describe();

    // --- The session: two groups of the boxes' visible vertices, then the rotation.
    const json session = json::parse(test::read_text(dir + "/e2e.json"));
    std::vector<json> groups, transforms;
    for (const json& c : session.at("commands")) {
        if (c.at("type") == "add_group")
            groups.push_back(c);
        if (c.at("type") == "transform_group")
            transforms.push_back(c);
    }
    ASSERT_EQ(groups.size(), 2u) << session.dump(1);
    ASSERT_EQ(transforms.size(), 1u) << session.dump(1);
    const auto expect_selected = [&](const json& group, const std::set<int>& want,
                                     const char* which) {
        const std::set<int> got = group.at("vertices").get<std::set<int>>();
        for (const int v : want)
            EXPECT_TRUE(got.count(v)) << which << ": visible vertex " << v << " not selected";
        for (const int v : got) {
            EXPECT_TRUE(want.count(v) || unsure.count(v))
                << which << ": vertex " << v << " is hidden or outside the box";
        }
    };
    EXPECT_EQ(groups[0].at("kind"), "fixed");
    expect_selected(groups[0], want_fixed, "fixed group");
    EXPECT_EQ(groups[1].at("kind"), "handle");
    expect_selected(groups[1], want_handle, "handle group");
    EXPECT_EQ(transforms[0].at("group"), 1);

    // The map is a 45-degree turn about z through the handle's centroid: A p + c with A the
    // rotation and the centroid fixed.
    const std::vector<int> handle = groups[1].at("vertices").get<std::vector<int>>();
    Vector3d pivot = Vector3d::Zero();
    for (const int v : handle)
        pivot += rest.positions().row(v).transpose() / double(handle.size());
    const json& m = transforms[0].at("matrix");
    Eigen::Matrix3d A;
    Vector3d c;
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k)
            A(r, k) = m.at(r).at(k).get<double>();
        c[r] = m.at(r).at(3).get<double>();
    }
    const double h = std::sqrt(0.5);
    Eigen::Matrix3d turn;
    turn << h, -h, 0, h, h, 0, 0, 0, 1;
    Eigen::Matrix3d back = turn.transpose();  // the other sense, if the view axis points away
    EXPECT_TRUE((A - turn).norm() < 1e-9 || (A - back).norm() < 1e-9) << m.dump();
    EXPECT_LE((A * pivot + c - pivot).norm(), 1e-9 * diag) << "the pivot moved";

    // --- The window's mesh and the replay's: the same, and the handle on its targets.
    const Mesh shown = read_mesh(dir + "/dump/final.off");
    const std::string out = dir + "/replay";
    const test::RunResult r =
        test::run_command({test::lapedit_binary(), "replay", dir + "/e2e.json", "--out", out,
                           "--screenshots", "none"},
                          {"DISPLAY", "WAYLAND_DISPLAY"}, dir + "/replay");
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const Mesh replayed = read_mesh(out + "/final.off");
    ASSERT_EQ(replayed.num_vertices(), shown.num_vertices());
    EXPECT_LE((replayed.positions() - shown.positions()).cwiseAbs().maxCoeff(), 1e-12 * diag)
        << "the replayed mesh differs from the window's";
    double off_target = 0, moved = 0;
    for (const int v : handle) {
        const Vector3d p = rest.positions().row(v).transpose();
        off_target =
            std::max(off_target, (shown.positions().row(v).transpose() - (A * p + c)).norm());
        moved = std::max(moved, (A * p + c - p).norm());
    }
    EXPECT_LE(off_target, 1e-9 * diag) << "the handle group is not on its targets";
    EXPECT_GT(moved, 0.05 * diag) << "the rotation moved nothing";
    std::cout << "  groups of " << groups[0]["vertices"].size() << " (fixed) and " << handle.size()
              << " (handle) vertices, " << unsure.size() << " too close to call; turned "
              << ((A - turn).norm() < 1e-9 ? "+45" : "-45") << " degrees, the handle moved up to "
              << moved / diag << " of the diagonal, " << off_target / diag << " off its targets\n";
    for (const int v : groups[0].at("vertices").get<std::vector<int>>())
        EXPECT_LE((shown.positions().row(v) - rest.positions().row(v)).norm(), 1e-9 * diag);
}

//! ImGui's dark style draws a button blue over the dark popup; the title bar is blue too but
//! spans the whole dialog, so buttons are told apart by their width.
bool is_button_blue(const std::uint8_t* p) {
    return p[2] >= 90 && p[2] >= p[0] + 50 && p[1] > p[0];
}

//! The centres of the three side-by-side buttons `button_width` wide of a Save / Discard /
//! Cancel question, searched right of the side panel; empty if no such row is drawn.
std::vector<Eigen::Vector2i> find_three_buttons(const Image& window, int button_width) {
    int rows = 0;
    std::array<long, 3> sum_x{};
    long sum_y = 0;
    for (int y = 0; y < window.height; ++y) {
        std::vector<std::pair<int, int>> runs;  // [begin, end) of button-blue runs
        int begin = -1;
        for (int x = WindowLayout::kLeft; x <= window.width; ++x) {
            const bool blue = x < window.width && is_button_blue(window.pixel(x, y));
            if (blue && begin < 0)
                begin = x;
            if (!blue && begin >= 0) {
                if (std::abs((x - begin) - button_width) <= 6)
                    runs.emplace_back(begin, x);
                begin = -1;
            }
        }
        if (runs.size() != 3 || runs[1].first - runs[0].second > 24 ||
            runs[2].first - runs[1].second > 24)
            continue;
        ++rows;
        for (int i = 0; i < 3; ++i)
            sum_x[i] += (runs[i].first + runs[i].second) / 2;
        sum_y += y;
    }
    if (rows < 3)
        return {};
    std::vector<Eigen::Vector2i> centres;
    for (int i = 0; i < 3; ++i)
        centres.emplace_back(int(sum_x[i] / rows), int(sum_y / rows));
    return centres;
}

// Opening a second mesh over unsaved edits: Ctrl+O, its name typed into the browser, Enter. The
// replace question comes instead of the mesh; Esc (Cancel) keeps the bar and its edits, and the
// second time Discard (the middle of the question's three buttons) opens the cube, after which
// Ctrl+Q quits at once and nothing is left to recover.
TEST(GuiEndToEnd, opening_a_second_mesh_over_unsaved_edits_asks_cancel_then_discard) {
    const std::string dir = test::temp_dir();
    const BarScene bar;
    const auto& [mesh_path, rest, diag, view, picker] = bar;
    const test::AimedEnds ends = test::aimed_ends(bar);
    ASSERT_GE(ends.left, 0) << "no vertex can be aimed at";
    const std::string second = dir + "/cube.off";
    fs::copy_file(test::source_path("assets/meshes/cube.off"), second);
    const Eigen::Vector2i corner(view.layout.viewport_x() + 15, view.layout.viewport_y() + 15);

    EditorWindow s(dir, mesh_path);
    const std::string bar_title = "lapedit - " + mesh_path + " *";
    const auto ask_to_open_the_cube = [&] {
        s.hold("ctrl");
        s.tap("o");
        s.let_go("ctrl");
        test::pause_step(3);  // the browser opens with the keyboard in its name field
        s.input().xdotool({"type", "--delay", "60", "cube.off"});
        test::pause_step(2);
        s.tap("Return");
    };
    std::vector<Eigen::Vector2i> buttons;
    const auto question_shown = [&] {
        buttons = find_three_buttons(s.window_shot(), 150);
        return buttons.size() == 3;
    };
    try {
        s.open();
        s.move_to(corner);
        s.move_to(ends.at_left);  // shift-click: a fixed anchor, unsaved
        s.hold("shift");
        s.press();
        s.release();
        s.let_go("shift");
        s.move_to(corner);
        s.require(s.wait_until([&] { return s.unsaved(); }, Millis(10000)),
                  "shift-click on the bar did not change the document");

        ask_to_open_the_cube();
        s.require(s.wait_until(question_shown, Millis(30000)),
                  "no Save / Discard / Cancel question after opening a mesh over unsaved edits "
                  "(see the lapedit-window-*.png shots in " +
                      dir + ")");
        s.require(s.title() == bar_title,
                  "the bar was replaced before the answer: \"" + s.title() + "\"");
        s.tap("Escape");  // Cancel
        s.require(s.wait_until([&] { return !question_shown(); }, Millis(30000)),
                  "Esc did not close the question");
        test::pause_step(3);
        s.require(s.title() == bar_title,
                  "Cancel did not keep the bar and its edits: \"" + s.title() + "\"");

        ask_to_open_the_cube();
        s.require(s.wait_until(question_shown, Millis(30000)), "the question did not come again");
        s.move_to(buttons[1]);  // Discard
        s.press();
        s.release();
        s.move_to(corner);
        s.require(s.wait_until(
                      [&] {
                          const std::string t = s.title();
                          return t.size() > 9 && t.substr(t.size() - 9) == "/cube.off";
                      },
                      Millis(30000)),
                  "Discard did not open the cube: \"" + s.title() + "\"");
        s.quit();  // nothing unsaved: no question
    } catch (const std::exception& e) {
        FAIL() << e.what() << "\n" << s.app().describe();
    }
    const std::optional<int> rc = s.app().wait_for_exit(Millis(30000));
    ASSERT_TRUE(rc) << "Ctrl+Q did not close the editor\n" << s.app().describe();
    ASSERT_EQ(*rc, 0) << s.app().describe();
    EXPECT_EQ(s.app().stderr_text(), "") << "the editor reported errors";
    // The window showed the cube at exit, and the bar's discarded edits are not offered.
    EXPECT_EQ(read_mesh(dir + "/dump/final.off").num_vertices(), read_mesh(second).num_vertices());
    EXPECT_TRUE(find_recoverable(dir + "/state").empty());
    EXPECT_FALSE(fs::exists(dir + "/e2e.json")) << "nothing was to be saved";
}

}  // namespace
}  // namespace lapedit
