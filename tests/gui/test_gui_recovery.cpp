// Crash recovery for real: the editor window under Xvfb gets unsaved edits by X input, is killed
// with SIGKILL (no destructor, no atexit: what a crash or the OOM killer does), and is started
// again on the same state folder. The test clicks Restore in the recovery dialog, saves, quits,
// and checks that the restored document is the one that was killed: the same commands, bit for
// bit, as the autosave held at the kill, those commands the ones the input implies, and the
// restored mesh equal to a headless replay of that autosave.

#include <csignal>
#include <filesystem>
#include <iostream>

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
using nlohmann::json;
using test::EditorWindow;
using test::GuiTestError;
using test::Millis;
using test::View;

//! The session of the one recovery file in `state` (`recovery-<pid>-<token>.json`), or null
//! while there is none or it cannot be parsed yet.
json recovery_session(const std::string& state, std::string* path = nullptr) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(state, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("recovery-", 0) != 0 || e.path().extension() != ".json" ||
            name.find(".meta.") != std::string::npos)
            continue;
        try {
            json j = json::parse(test::read_text(e.path().string()));
            if (path)
                *path = e.path().string();
            return j;
        } catch (const std::exception&) {
            return nullptr;
        }
    }
    return nullptr;
}

std::vector<std::string> command_types(const json& session) {
    std::vector<std::string> types;
    if (session.is_object() && session.contains("commands"))
        for (const json& c : session.at("commands"))
            types.push_back(c.at("type").get<std::string>());
    return types;
}

//! ImGui's dark style draws a button blue over the dark popup; the title bar is blue too but
//! spans the whole dialog, so buttons are told apart by their width.
bool is_button_blue(const std::uint8_t* p) {
    return p[2] >= 90 && p[2] >= p[0] + 50 && p[1] > p[0];
}

//! The centre of the left one of two side-by-side buttons `button_width` wide (the recovery
//! dialog's Restore and Discard), searched right of the side panel; nothing if none is drawn.
std::optional<Eigen::Vector2i> find_left_of_two_buttons(const Image& window, int button_width) {
    int rows = 0;
    long sum_x = 0, sum_y = 0;
    for (int y = 0; y < window.height; ++y) {
        std::vector<std::pair<int, int>> runs;  // [begin, end) of button-blue runs
        int begin = -1;
        for (int x = test::WindowLayout::kLeft; x <= window.width; ++x) {
            const bool blue = x < window.width && is_button_blue(window.pixel(x, y));
            if (blue && begin < 0)
                begin = x;
            if (!blue && begin >= 0) {
                if (std::abs((x - begin) - button_width) <= 6)
                    runs.emplace_back(begin, x);
                begin = -1;
            }
        }
        for (size_t i = 0; i + 1 < runs.size(); ++i) {
            const int gap = runs[i + 1].first - runs[i].second;
            if (gap > 0 && gap <= 24) {
                ++rows;
                sum_x += (runs[i].first + runs[i].second) / 2;
                sum_y += y;
                break;
            }
        }
    }
    if (rows < 3)
        return std::nullopt;
    return Eigen::Vector2i(int(sum_x / rows), int(sum_y / rows));
}

TEST(GuiRecovery, edits_killed_with_sigkill_are_restored_after_a_restart) {
    const std::string dir = test::temp_dir();
    const std::string state = dir + "/state";
    const test::BarScene bar;
    const auto& [mesh_path, rest, diag, view, picker] = bar;
    const test::AimedEnds ends = test::aimed_ends(bar);
    const int a = ends.right, b = ends.left;
    const Eigen::Vector2i at_a = ends.at_right, at_b = ends.at_left;
    ASSERT_GE(a, 0) << "no vertex can be aimed at";
    const Eigen::Vector2i corner(view.layout.viewport_x() + 15, view.layout.viewport_y() + 15);
    const Eigen::Vector2i release = at_a + Eigen::Vector2i(-10, -110);
    const Vector3d target = test::on_view_plane(view.camera, rest.positions().row(a).transpose(),
                                                view.to_viewport(release));
    const std::vector<std::string> edits = {"add_anchor", "add_anchor", "update"};

    // --- The first editor: unsaved edits, autosaved, then SIGKILL.
    json killed;  // the recovery file as it was at the kill
    const std::string killed_copy = dir + "/killed.json";
    {
        EditorWindow s(dir, mesh_path, {}, "first");
        try {
            s.open();
            s.move_to(corner);
            s.move_to(at_b);  // shift-click: a fixed anchor
            s.hold("shift");
            s.press();
            s.release();
            s.let_go("shift");
            s.move_to(at_a);  // CTRL-drag: a handle where the button is released
            s.hold("ctrl");
            s.press();
            s.move_to(release, 6);
            s.release();
            s.let_go("ctrl");
            s.tap("space");  // update
            // The autosave writes the first change at once and then at most every 3 s: wait
            // until it holds all three edits.
            s.require(s.wait_until([&] { return command_types(recovery_session(state)) == edits; },
                                   Millis(60000)),
                      "the autosave never held the three edits; it holds: " +
                          recovery_session(state).dump());
            s.require(s.unsaved(),
                      "the edits are not unsaved (window title \"" + s.title() + "\")");
        } catch (const std::exception& e) {
            FAIL() << e.what() << "\n" << s.app().describe();
        }
        std::string killed_path;
        killed = recovery_session(state, &killed_path);
        fs::copy_file(killed_path, killed_copy);
        ASSERT_EQ(::kill(s.app().pid(), SIGKILL), 0);
        const std::optional<int> rc = s.app().wait_for_exit(Millis(30000));
        ASSERT_TRUE(rc) << "SIGKILL did not end the editor";
        ASSERT_EQ(*rc, 128 + SIGKILL) << s.app().describe();
    }
    // What was killed holds exactly the edits the input made.
    ASSERT_EQ(command_types(killed), edits) << killed.dump(1);
    const json& cmds = killed.at("commands");
    EXPECT_EQ(cmds[0].at("vertex"), b);
    EXPECT_EQ(cmds[0].at("kind"), "fixed");
    EXPECT_EQ(cmds[1].at("vertex"), a);
    EXPECT_EQ(cmds[1].at("kind"), "handle");
    EXPECT_LE((test::json_point(cmds[1].at("position")) - target).norm(), 1e-9 * diag)
        << "placed at " << cmds[1].at("position") << ", the cursor implies " << test::str(target);
    ASSERT_FALSE(fs::exists(dir + "/e2e.json")) << "the first editor saved: nothing to recover";
    // The killed editor's file is offered, as the next start will see it.
    const std::vector<RecoveryCandidate> offers = find_recoverable(state);
    ASSERT_EQ(offers.size(), 1u);
    EXPECT_EQ(offers[0].command_count, edits.size());

    // --- The second editor: the recovery dialog, Restore, save, quit.
    EditorWindow s(dir, mesh_path, {}, "second");
    std::string shot_path;
    try {
        s.open();
        s.require(!s.unsaved(), "the second editor starts with unsaved edits before Restore");
        // The dialog is a modal in the middle of the window: wait until its two buttons are
        // drawn and click the left one, Restore.
        std::optional<Eigen::Vector2i> restore;
        s.require(s.wait_until(
                      [&] {
                          restore = find_left_of_two_buttons(s.window_shot(), 150);
                          return restore.has_value();
                      },
                      Millis(60000)),
                  "no recovery dialog with two buttons appeared (see the lapedit-window-*.png "
                  "shots in " +
                      dir + ")");
        s.move_to(*restore);
        s.press();
        s.release();
        // Restore replays the commands and marks the document unsaved; the killed editor's
        // files go once they are written again under this editor's name.
        s.require(s.wait_until([&] { return s.unsaved(); }, Millis(60000)),
                  "clicking Restore at window (" + std::to_string(restore->x()) + ", " +
                      std::to_string(restore->y()) + ") restored nothing");
        s.require(s.wait_until([&] { return find_recoverable(state).empty(); }, Millis(60000)),
                  "the killed editor's recovery file is still offered after Restore");
        s.move_to(corner);
        s.save(dir + "/e2e.json");
        s.quit();
    } catch (const std::exception& e) {
        FAIL() << e.what() << "\n" << s.app().describe();
    }
    const std::optional<int> rc = s.app().wait_for_exit(Millis(60000));
    ASSERT_TRUE(rc) << "Ctrl+Q did not close the editor\n" << s.app().describe();
    ASSERT_EQ(*rc, 0) << s.app().describe();
    EXPECT_EQ(s.app().stderr_text(), "") << "the editor reported errors";

    // The saved session is the killed one: the same commands bit for bit (doubles compare
    // exactly), then the camera command a save records.
    const json saved = json::parse(test::read_text(dir + "/e2e.json"));
    const json& saved_cmds = saved.at("commands");
    ASSERT_GE(saved_cmds.size(), cmds.size()) << saved_cmds.dump(1);
    for (size_t i = 0; i < cmds.size(); ++i)
        EXPECT_EQ(saved_cmds[i], cmds[i]) << "command " << i;
    for (size_t i = cmds.size(); i < saved_cmds.size(); ++i)
        EXPECT_EQ(saved_cmds[i].at("type"), "camera") << saved_cmds.dump(1);
    EXPECT_EQ(saved.at("mesh").at("sha256"), killed.at("mesh").at("sha256"));
    EXPECT_TRUE(find_recoverable(state).empty()) << "a save and a clean exit leave nothing";

    // The restored mesh is what replaying the killed autosave gives, bit for bit, with the
    // anchors on their targets.
    const std::string out = dir + "/replay";
    const test::RunResult r = test::run_command(
        {test::lapedit_binary(), "replay", killed_copy, "--out", out, "--screenshots", "none"},
        {"DISPLAY", "WAYLAND_DISPLAY"}, dir + "/replay", Millis(120000));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    const Mesh replayed = read_mesh(out + "/final.off");
    const Mesh restored = read_mesh(dir + "/dump/final.off");
    ASSERT_EQ(restored.num_vertices(), replayed.num_vertices());
    EXPECT_TRUE(restored.positions() == replayed.positions())
        << "max |difference| "
        << (restored.positions() - replayed.positions()).cwiseAbs().maxCoeff();
    EXPECT_LE((restored.positions().row(b) - rest.positions().row(b)).norm(), 1e-9 * diag);
    EXPECT_LE((restored.positions().row(a).transpose() - target).norm(), 1e-9 * diag);
    EXPECT_GT((target - rest.positions().row(a).transpose()).norm(), 0.05 * diag);
}

}  // namespace
}  // namespace lapedit
