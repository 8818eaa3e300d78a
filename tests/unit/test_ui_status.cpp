// The status bar's messages (shown once, for a while), Recent files (only what the person
// opened or saved), the undo history in words and the undo and redo messages.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "engine/edit/command_names.h"
#include "engine/edit/editor.h"
#include "engine/edit/persistence/recovery.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/imgui_support.h"
#include "tests/unit/support.h"
#include "ui/editor_view.h"
#include "ui/file_browser.h"
#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"
#include "ui/ui_state.h"

namespace lapedit::ui {
namespace {

namespace fs = std::filesystem;
using UiStatusClock = std::chrono::steady_clock;

std::chrono::steady_clock::duration seconds(double s) {
    return std::chrono::duration_cast<UiStatusClock::duration>(std::chrono::duration<double>(s));
}

struct UiStatusFixture {
    Editor editor{grid(4, 4)};
    EditorView view() const {
        EditorView v{editor};
        v.mesh_path = "/meshes/grid.off";
        return v;
    }
};

// ---- the Deformation panel's ROI line ----

// The text one headless frame of the Deformation panel shows (ImGui's text log).
std::string deformation_panel_text(const Editor& editor) {
    test::create_headless_imgui(1280, 900);
    EditorView view(editor);
    view.bbox_diagonal = 2.0;
    UiState ui;
    UiActions out;
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(330, 880));
    ImGui::Begin("Panels");
    ImGui::LogToBuffer();
    deformation_panel(view, ui, out);
    const std::string text = GImGui->LogBuffer.c_str();
    ImGui::LogFinish();
    ImGui::End();
    ImGui::Render();
    ImGui::DestroyContext();
    return text;
}

TEST(RoiLine, a_group_outside_the_region_is_counted_as_the_solve_counts_it) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    std::vector<int> group, roi;
    for (int v = 100; v < 106; ++v)
        group.push_back(v);
    for (int v = 0; v < 50; ++v)
        roi.push_back(v);
    editor.execute({{"type", "add_group"}, {"vertices", group}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", roi}});
    editor.finish();
    const std::string text = deformation_panel_text(editor);
    EXPECT_NE(text.find("6 of 6 anchors outside it"), std::string::npos) << text;
    EXPECT_EQ(text.find("every anchor inside it"), std::string::npos) << text;
    // The status bar's problem counts the same.
    EXPECT_NE(editor.problem().find("(6 of 6 anchors are)"), std::string::npos) << editor.problem();
}

// ---- status messages ----

TEST(StatusMessages, a_message_shows_for_a_while_then_the_bar_is_quiet) {
    UiStatusFixture f;
    const EditorView view = f.view();
    UiState ui;
    const UiStatusClock::time_point t0 = UiStatusClock::now();
    post_status(ui, "saved session /s/x.json");
    EXPECT_EQ(status_line(view, ui, t0).status, "saved session /s/x.json");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(kStatusMessageSeconds - 0.1)).status,
              "saved session /s/x.json");
    EXPECT_NEAR(status_seconds_left(ui.status_clock, t0 + seconds(kStatusMessageSeconds - 1)), 1.0,
                1e-6);
    EXPECT_EQ(status_line(view, ui, t0 + seconds(kStatusMessageSeconds)).status, "");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(100)).status, "");
    EXPECT_EQ(status_seconds_left(ui.status_clock, t0 + seconds(100)),
              std::numeric_limits<double>::infinity());
    // The same text posted again shows again; a direct assignment of a new text too.
    post_status(ui, "saved session /s/x.json");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(101)).status, "saved session /s/x.json");
    ui.status = "wrote /s/x.ply";
    EXPECT_EQ(status_line(view, ui, t0 + seconds(102)).status, "wrote /s/x.ply");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(102 + kStatusMessageSeconds)).status, "");
}

TEST(StatusMessages, an_old_message_does_not_come_back_when_a_problem_clears) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    EditorView view{editor};
    UiState ui;
    const UiStatusClock::time_point t0 = UiStatusClock::now();
    post_status(ui, "opened session /s/a.json (3 commands)");
    EXPECT_EQ(status_line(view, ui, t0).status, "opened session /s/a.json (3 commands)");
    // A failed solve (the anchor outside the ROI) becomes the problem a second later.
    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", {5, 6, 7}}});
    editor.finish();
    ASSERT_NE(editor.problem(), "");
    StatusLine line = status_line(view, ui, t0 + seconds(1));
    EXPECT_EQ(line.status, editor.problem());
    // The problem clears two seconds later, well within the message's time: the bar is quiet.
    editor.execute({{"type", "clear_roi"}});
    editor.finish();
    ASSERT_EQ(editor.problem(), "");
    line = status_line(view, ui, t0 + seconds(2));
    EXPECT_EQ(line.status, "");
    EXPECT_EQ(line.problem, "");
}

TEST(StatusMessages, a_message_newer_than_the_problem_shows_over_it_then_the_problem_again) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    EditorView view{editor};
    UiState ui;
    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "handle"}});
    editor.execute({{"type", "roi_set"}, {"vertices", {5, 6, 7}}});
    editor.finish();
    const UiStatusClock::time_point t0 = UiStatusClock::now();
    EXPECT_EQ(status_line(view, ui, t0).status, editor.problem());
    post_status(ui, "saved session /s/b.json");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(1)).status, "saved session /s/b.json");
    EXPECT_EQ(status_line(view, ui, t0 + seconds(1 + kStatusMessageSeconds)).status,
              editor.problem());
}

// ---- Recent files ----

TEST(RecentFiles, recovery_files_are_never_listed) {
    EXPECT_TRUE(is_recovery_file("/state/lapedit/recovery-31189-1a40be4d.json"));
    EXPECT_TRUE(is_recovery_file("recovery-31189-1a40be4d.meta.json"));
    EXPECT_FALSE(is_recovery_file("/home/me/recovery-notes.json"));
    EXPECT_FALSE(is_recovery_file("/home/me/armadillo.json"));
    std::vector<std::string> recent = {"/m/a.off"};
    add_recent_file(recent, "/state/lapedit/recovery-31189-1a40be4d.json");
    EXPECT_EQ(recent, std::vector<std::string>{"/m/a.off"});
    add_recent_file(recent, "/m/b.json");
    EXPECT_EQ(recent, (std::vector<std::string>{"/m/b.json", "/m/a.off"}));
}

TEST(RecentFiles, entries_that_are_gone_or_internal_are_dropped) {
    const fs::path dir = test::temp_dir();
    const std::string kept = (dir / "kept.off").string();
    const std::string recovery = (dir / "recovery-42-deadbeef.json").string();
    std::ofstream(kept) << "OFF\n0 0 0\n";
    std::ofstream(recovery) << "{}\n";
    std::vector<std::string> recent = {(dir / "gone.off").string(), recovery, kept};
    prune_recent_files(recent);
    EXPECT_EQ(recent, std::vector<std::string>{kept});
}

// ---- the undo history and its messages ----

TEST(UndoHistory, the_list_names_every_command_and_marks_the_present) {
    UiStatusFixture f;
    Editor& e = f.editor;
    e.execute({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    e.execute({{"type", "add_group"}, {"vertices", {10, 11, 12}}, {"kind", "handle"}});
    e.execute({{"type", "move_anchor"}, {"vertex", 3}, {"position", {0.1, 0.2, 0.3}}});
    e.execute({{"type", "show_field"}, {"field", "signed_mean_curvature"}});
    e.finish();
    std::vector<std::string> lines = e.history();
    const std::vector<std::string> expected = {
        "Initial state", "Add fixed anchor on vertex 3", "Add handle group (3 vertices)",
        "Move anchor on vertex 3", "Show field: signed_mean_curvature"};
    EXPECT_EQ(lines, expected);
    EXPECT_EQ(e.history_position(), 4u);
    EXPECT_EQ(e.undo_name(), "Show field: signed_mean_curvature");
    EXPECT_EQ(e.redo_name(), "");
    ASSERT_TRUE(e.undo());
    ASSERT_TRUE(e.undo());
    EXPECT_EQ(e.history(), expected);  // the redo steps stay listed, after the present
    EXPECT_EQ(e.history_position(), 2u);
    EXPECT_EQ(e.undo_name(), "Add handle group (3 vertices)");
    EXPECT_EQ(e.redo_name(), "Move anchor on vertex 3");
    EXPECT_EQ(undo_message(true, e.redo_name()), "Undo: Move anchor on vertex 3");
    EXPECT_EQ(undo_message(false, "Membrane", 3), "Redo 3 steps, the last: Membrane");
    // A new command drops the redo steps from the list.
    e.execute({{"type", "clear_anchors"}});
    lines = e.history();
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines.back(), "Clear anchors");
}

TEST(UndoHistory, every_command_type_has_its_own_words_and_failures_say_so) {
    Command c = command_from_json({{"type", "roi_paint"}, {"vertices", {1, 2}}, {"erase", true}});
    EXPECT_EQ(describe_command(c), "Erase region of interest (2 vertices)");
    c = command_from_json(
        {{"type", "roi_set"}, {"vertices", {1}}, {"failed", "prepare_editing: outside"}});
    EXPECT_EQ(describe_command(c), "Set region of interest (1 vertex) (failed)");
    EXPECT_EQ(describe_command(command_from_json({{"type", "apply_shape_as_rest"}})),
              "Apply shape as rest");
}

}  // namespace
}  // namespace lapedit::ui
