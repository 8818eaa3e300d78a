// The File menu, the ImGui file browser, the recovery, quit and replace dialogs, the help window
// and the status bar: pure helpers on a temporary directory, and the widgets driven through a
// headless ImGui context (no backend, no GL) with simulated mouse and keys.
#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/imgui_support.h"
#include "tests/unit/support.h"
#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"
#include "ui/panels/info_stats.h"
#include "ui/panels/panels.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {
namespace {

namespace fs = std::filesystem;
using Purpose = FileBrowserState::Purpose;

void touch(const fs::path& path, const std::string& contents = "x") {
    std::ofstream(path) << contents;
}

// ---------------------------------------------------------------------------------------------
// Pure helpers

TEST(FileBrowserHelpers, lists_folders_first_then_filtered_files_ignoring_case) {
    const fs::path dir = test::temp_dir();
    fs::create_directory(dir / "Zeta");
    fs::create_directory(dir / "alpha");
    fs::create_directory(dir / ".git");
    touch(dir / "b.OFF", "12345");
    touch(dir / "a.obj", "1");
    touch(dir / "C.ply");
    touch(dir / "notes.txt");
    touch(dir / ".hidden.off");
    touch(dir / ".off");  // a hidden file called ".off", not an OFF mesh

    const DirectoryListing l = list_directory(dir.string(), purpose_extensions(Purpose::OpenMesh));
    EXPECT_EQ(l.error, "");
    std::vector<std::string> names;
    for (const DirectoryEntry& e : l.entries)
        names.push_back(e.name + (e.is_directory ? "/" : ""));
    EXPECT_EQ(names, (std::vector<std::string>{"alpha/", "Zeta/", "a.obj", "b.OFF", "C.ply"}));
    EXPECT_EQ(l.entries[3].size, 5u);

    const DirectoryListing hidden =
        list_directory(dir.string(), purpose_extensions(Purpose::OpenMesh), true);
    names.clear();
    for (const DirectoryEntry& e : hidden.entries)
        names.push_back(e.name);
    EXPECT_EQ(names, (std::vector<std::string>{".git", "alpha", "Zeta", ".hidden.off", "a.obj",
                                               "b.OFF", "C.ply"}));

    const DirectoryListing all = list_directory(dir.string(), {});
    EXPECT_EQ(all.entries.size(), 6u);  // 2 folders + 4 visible files, notes.txt included
}

TEST(FileBrowserHelpers, unreadable_folder_is_an_error_naming_it) {
    const fs::path dir = test::temp_dir();
    const std::string missing = (dir / "no_such_folder").string();
    const DirectoryListing l = list_directory(missing, {});
    EXPECT_TRUE(l.entries.empty());
    EXPECT_NE(l.error.find(missing), std::string::npos) << l.error;

    touch(dir / "file.off");
    const DirectoryListing f = list_directory((dir / "file.off").string(), {});
    EXPECT_TRUE(f.entries.empty());
    EXPECT_FALSE(f.error.empty());
}

TEST(FileBrowserHelpers, directories_are_absolute_and_normal) {
    EXPECT_EQ(absolute_directory(""), fs::current_path().string());
    EXPECT_EQ(absolute_directory("x/../y"), (fs::current_path() / "y").string());
    EXPECT_EQ(absolute_directory("/a/b/"), "/a/b");
    EXPECT_EQ(parent_directory("/a/b"), "/a");
    EXPECT_EQ(parent_directory("/a/b/"), "/a");
    EXPECT_EQ(parent_directory("/a"), "/");
    EXPECT_EQ(parent_directory("/"), "/");
}

TEST(FileBrowserHelpers, save_target_appends_the_extension_and_flags_existing_files) {
    const fs::path dir = test::temp_dir();
    const std::vector<std::string> png = {".png"};

    SaveTarget t = resolve_save_target(dir.string(), "shot", png);
    EXPECT_EQ(t.error, "");
    EXPECT_EQ(t.path, (dir / "shot.png").string());
    EXPECT_FALSE(t.exists);

    touch(dir / "Taken.PNG");
    t = resolve_save_target(dir.string(), "  Taken.PNG ", png);
    EXPECT_EQ(t.path, (dir / "Taken.PNG").string());  // kept: the extension matches
    EXPECT_TRUE(t.exists);

    const std::string absolute = (dir / "abs.png").string();
    EXPECT_EQ(resolve_save_target("/somewhere/else", absolute, png).path, absolute);

    fs::create_directory(dir / "sub");
    EXPECT_EQ(resolve_save_target(dir.string(), "sub/inner", png).path,
              (dir / "sub" / "inner.png").string());
}

TEST(FileBrowserHelpers, save_target_errors) {
    const fs::path dir = test::temp_dir();
    const std::vector<std::string> json = {".json"};
    EXPECT_FALSE(resolve_save_target(dir.string(), "   ", json).error.empty());
    EXPECT_FALSE(resolve_save_target(dir.string(), "folder/", json).error.empty());

    const SaveTarget missing = resolve_save_target(dir.string(), "nope/s.json", json);
    EXPECT_TRUE(missing.path.empty());
    EXPECT_NE(missing.error.find((dir / "nope").string()), std::string::npos) << missing.error;

    fs::create_directory(dir / "d.json");
    const SaveTarget folder = resolve_save_target(dir.string(), "d.json", json);
    EXPECT_TRUE(folder.path.empty());
    EXPECT_NE(folder.error.find("folder"), std::string::npos) << folder.error;
}

TEST(FileBrowserHelpers, open_target_must_be_an_existing_file) {
    const fs::path dir = test::temp_dir();
    touch(dir / "m.off");
    fs::create_directory(dir / "sub");
    EXPECT_EQ(resolve_open_target(dir.string(), "m.off").path, (dir / "m.off").string());
    EXPECT_FALSE(resolve_open_target(dir.string(), "missing.off").error.empty());
    EXPECT_FALSE(resolve_open_target(dir.string(), "sub").error.empty());
    EXPECT_FALSE(resolve_open_target(dir.string(), "").error.empty());
}

TEST(FileBrowserHelpers, first_free_name_counts_up) {
    const fs::path dir = test::temp_dir();
    EXPECT_EQ(first_free_name(dir.string(), "bar", ".png"), "bar.png");
    touch(dir / "bar.png");
    EXPECT_EQ(first_free_name(dir.string(), "bar", ".png"), "bar_2.png");
    touch(dir / "bar_2.png");
    EXPECT_EQ(first_free_name(dir.string(), "bar", ".png"), "bar_3.png");
}

TEST(FileBrowserHelpers, default_names) {
    const fs::path dir = test::temp_dir();
    EXPECT_EQ(default_save_name(Purpose::SaveMesh, "meshes/bar.off", dir.string()),
              "bar_edited.off");
    EXPECT_EQ(default_save_name(Purpose::SaveMesh, "y.PLY", dir.string()), "y_edited.ply");
    // STL is written too (binary).
    EXPECT_EQ(default_save_name(Purpose::SaveMesh, "x.stl", dir.string()), "x_edited.stl");
    EXPECT_EQ(default_save_name(Purpose::SaveSession, "/m/bar.off", dir.string()), "bar.json");
    EXPECT_EQ(default_save_name(Purpose::SaveSession, "", dir.string()), "mesh.json");
    touch(dir / "bar.png");
    EXPECT_EQ(default_save_name(Purpose::Screenshot, "bar.off", dir.string()), "bar_2.png");
}

TEST(FileBrowserHelpers, extensions) {
    EXPECT_TRUE(has_extension("A.OFF", {".off"}));
    EXPECT_FALSE(has_extension(".off", {".off"}));
    EXPECT_FALSE(has_extension("a.off.txt", {".off"}));
    EXPECT_TRUE(has_extension("anything", {}));
    EXPECT_TRUE(is_session_path("/x/s.JSON"));
    EXPECT_FALSE(is_session_path("/x/s.off"));
    EXPECT_TRUE(is_openable_path("a.stl"));
    EXPECT_FALSE(is_openable_path("a.png"));
    EXPECT_TRUE(is_save_purpose(Purpose::Screenshot));
    EXPECT_FALSE(is_save_purpose(Purpose::OpenSession));
    const std::vector<std::string> save = purpose_extensions(Purpose::SaveMesh);
    // Binary STL (docs/editor.md, "Saving the mesh").
    EXPECT_EQ(std::count(save.begin(), save.end(), ".stl"), 1);
}

TEST(FileBrowserHelpers, recent_files_are_most_recent_first_without_duplicates) {
    std::vector<std::string> recent;
    add_recent_file(recent, "a", 3);
    add_recent_file(recent, "b", 3);
    add_recent_file(recent, "a", 3);
    EXPECT_EQ(recent, (std::vector<std::string>{"a", "b"}));
    add_recent_file(recent, "c", 3);
    add_recent_file(recent, "d", 3);
    EXPECT_EQ(recent, (std::vector<std::string>{"d", "c", "a"}));
}

TEST(FileBrowserHelpers, changing_folder_rereads_and_a_bad_folder_keeps_the_old_listing) {
    const fs::path dir = test::temp_dir();
    fs::create_directory(dir / "sub");
    touch(dir / "sub" / "inner.json");
    touch(dir / "top.json");
    FileBrowserState state;
    open_file_browser(state, Purpose::OpenSession);
    set_browser_directory(state, dir.string());
    ASSERT_EQ(state.listing.entries.size(), 2u);  // sub/, top.json
    EXPECT_EQ(state.directory, dir.string());

    set_browser_directory(state, (dir / "sub").string());
    ASSERT_EQ(state.listing.entries.size(), 1u);
    EXPECT_EQ(state.listing.entries[0].name, "inner.json");

    set_browser_directory(state, (dir / "missing").string());
    EXPECT_FALSE(state.error.empty());
    EXPECT_EQ(state.directory, (dir / "sub").string());
    EXPECT_EQ(state.listing.entries.size(), 1u);

    // A new file shows after a refresh (the listing is cached, not reread per frame).
    touch(dir / "sub" / "new.json");
    EXPECT_EQ(state.listing.entries.size(), 1u);
    refresh_file_browser(state);
    EXPECT_EQ(state.listing.entries.size(), 2u);
    EXPECT_EQ(state.error, "");
}

// ---------------------------------------------------------------------------------------------
// Menu logic

struct EditorFixture {
    Editor editor{grid(4, 4)};
    EditorView view() const {
        EditorView v{editor};
        v.mesh_path = "/meshes/grid.off";
        v.pick = [](double, double) { return std::optional<PickHit>(); };
        v.geodesic_disk = [](int, double) { return std::vector<int>(); };
        return v;
    }
};

TEST(FileMenu, opening_chooses_session_or_mesh_by_extension) {
    UiActions out;
    EXPECT_TRUE(request_open("/x/s.json", out));
    EXPECT_EQ(out.open_session, "/x/s.json");
    EXPECT_FALSE(out.open_mesh);
    UiActions out2;
    EXPECT_TRUE(request_open("/x/m.STL", out2));
    EXPECT_EQ(out2.open_mesh, "/x/m.STL");
    UiActions out3;
    EXPECT_FALSE(request_open("/x/picture.png", out3));
    EXPECT_FALSE(out3.open_mesh || out3.open_session);
}

TEST(FileMenu, dropped_files_open_the_first_usable_one) {
    UiActions out;
    std::string status;
    EXPECT_TRUE(open_dropped_files({"/a/readme.txt", "/a/bar.off", "/a/s.json"}, out, status));
    EXPECT_EQ(out.open_mesh, "/a/bar.off");
    EXPECT_FALSE(out.open_session);
    UiActions none;
    EXPECT_FALSE(open_dropped_files({"/a/readme.txt"}, none, status));
    EXPECT_NE(status.find("readme.txt"), std::string::npos);
}

TEST(FileMenu, browser_choices_become_requests) {
    const std::pair<Purpose, std::optional<std::string> UiActions::*> cases[] = {
        {Purpose::OpenMesh, &UiActions::open_mesh},
        {Purpose::SaveMesh, &UiActions::save_mesh},
        {Purpose::OpenSession, &UiActions::open_session},
        {Purpose::SaveSession, &UiActions::save_session},
        {Purpose::Screenshot, &UiActions::screenshot},
    };
    for (const auto& [purpose, member] : cases) {
        UiActions out;
        apply_browser_choice(purpose, "/p", out);
        EXPECT_EQ(out.*member, "/p");
        int set = 0;
        for (const auto& [_, m] : cases)
            set += (out.*m).has_value();
        EXPECT_EQ(set, 1);
    }
}

TEST(FileMenu, save_session_uses_the_known_path_or_asks) {
    EditorFixture f;
    UiState ui;
    UiActions out;
    EditorView view = f.view();
    save_session_or_ask(view, ui, out);
    EXPECT_FALSE(out.save_session);
    EXPECT_TRUE(ui.file_browser.open_requested);
    EXPECT_EQ(ui.file_browser.purpose, Purpose::SaveSession);
    EXPECT_EQ(ui.file_browser.file_name, "grid.json");
    EXPECT_EQ(ui.file_browser.extensions, std::vector<std::string>{".json"});

    UiState ui2;
    view.session_path = "/s/edit.json";
    save_session_or_ask(view, ui2, out);
    EXPECT_EQ(out.save_session, "/s/edit.json");
    EXPECT_FALSE(ui2.file_browser.open_requested);
    ask_for_file(view, ui2, Purpose::SaveSession);
    EXPECT_EQ(ui2.file_browser.file_name, "edit.json");  // "save as" proposes the current name
}

TEST(FileMenu, quit_asks_only_with_unsaved_edits) {
    EditorFixture f;
    EditorView view = f.view();
    UiState ui;
    UiActions out;
    request_quit(view, ui, out);
    EXPECT_TRUE(out.quit);
    view.unsaved = true;
    UiActions out2;
    request_quit(view, ui, out2);
    EXPECT_FALSE(out2.quit);
    EXPECT_TRUE(ui.file_browser.quit_requested);
}

TEST(FileMenu, view_toggles_are_valid_commands_that_flip_one_flag) {
    const Mesh mesh = grid(2, 2);
    Document doc;
    const ViewToggle toggles[] = {ViewToggle::Wireframe, ViewToggle::FlatShading,
                                  ViewToggle::UvView, ViewToggle::Checker};
    const auto flags = [](const ViewSettings& v) {
        return std::array<bool, 4>{v.wireframe, v.flat, v.uv_view, v.checker};
    };
    for (int i = 0; i < 4; ++i) {
        const std::array<bool, 4> before = flags(doc.view);
        apply_command(mesh, toggle_view_command(doc.view, toggles[i]), doc);
        const std::array<bool, 4> after = flags(doc.view);
        for (int j = 0; j < 4; ++j)
            EXPECT_EQ(after[j], j == i ? !before[j] : before[j]) << i << " " << j;
        apply_command(mesh, toggle_view_command(doc.view, toggles[i]), doc);
        EXPECT_EQ(flags(doc.view), before);
    }
}

TEST(StatusBar, progress_text_says_phase_and_elapsed_seconds) {
    const auto now = std::chrono::steady_clock::now();
    SolveStatus status;
    EXPECT_EQ(progress_text(status, false, now), "");
    EXPECT_EQ(progress_text(status, true, now), "working...");
    EXPECT_EQ(progress_text(status, true, now, 3.04), "working... 3.0 s");
    status.phase = SolveStatus::Phase::Preparing;
    status.since = now - std::chrono::milliseconds(1240);
    EXPECT_EQ(progress_text(status, true, now), "preparing... 1.2 s");
    status.phase = SolveStatus::Phase::Solving;
    status.since = now - std::chrono::milliseconds(60);
    EXPECT_EQ(progress_text(status, false, now), "solving... 0.1 s");
}

// ---------------------------------------------------------------------------------------------
// Widgets in a headless ImGui context

constexpr int kKeyEnter = 257, kKeyEscape = 256, kKeyBackspace = 259, kKeyHome = 268;

class ImGuiTest : public ::testing::Test {
protected:
    void SetUp() override {
        test::create_headless_imgui(1280, 800);
        ImGuiIO& io = ImGui::GetIO();
        io.KeyMap[ImGuiKey_Enter] = kKeyEnter;
        io.KeyMap[ImGuiKey_Escape] = kKeyEscape;
        io.KeyMap[ImGuiKey_Backspace] = kKeyBackspace;
        view_ = std::make_unique<EditorView>(fixture_.view());
    }
    void TearDown() override { ImGui::DestroyContext(); }

    //! One frame of `draw` (default: the File menu, the dialogs, the status bar); unbalanced
    //! Begin/End or Push/Pop fail the test.
    void frame(const std::function<void()>& draw = {}) {
        ImGui::NewFrame();
        if (draw) {
            draw();
        } else {
            main_menu(*view_, ui_, out_);
            file_dialogs(*view_, ui_, out_);
            if (ui_.show_help)
                help_window(*view_, ui_);
            status_bar(*view_, ui_, out_);
        }
        std::vector<std::string> errors;
        ImGui::ErrorCheckEndFrameRecover(test::collect_imgui_error, &errors);
        for (const std::string& e : errors)
            ADD_FAILURE() << "ImGui: " << e;
        ImGui::Render();
    }
    void frames(int n) {
        for (int i = 0; i < n; ++i)
            frame();
    }

    void type(const std::string& text) {
        for (const char c : text)
            ImGui::GetIO().AddInputCharacter(static_cast<unsigned>(c));
        frame();
    }
    void press(int key) {
        ImGui::GetIO().KeysDown[key] = true;
        frame();
        ImGui::GetIO().KeysDown[key] = false;
        frame();
    }

    //! Finds the item `label` of window `window_name` by moving the mouse over the window until
    //! ImGui reports it hovered, then clicks it. The item's id is the label hashed with the
    //! window's id (and `scope` pushed in between, if given). Buttons of a dialog are found
    //! sooner from the bottom.
    bool click(const char* window_name, const char* label, const char* scope = nullptr,
               bool bottom_up = false) {
        ImGuiWindow* window = ImGui::FindWindowByName(window_name);
        if (window == nullptr || !window->WasActive)
            return false;
        ImGuiID seed = window->ID;
        if (scope != nullptr)
            seed = ImHashStr(scope, 0, seed);
        const ImGuiID id = ImHashStr(label, 0, seed);
        const ImVec2 pos = window->Pos, size = window->Size;
        ImGuiIO& io = ImGui::GetIO();
        for (float t = 2.0f; t < size.y; t += 3.0f) {
            const float y = bottom_up ? pos.y + size.y - t : pos.y + t;
            for (float x = pos.x + 4.0f; x < pos.x + size.x; x += 12.0f) {
                io.MousePos = ImVec2(x, y);
                frame();
                if (ImGui::GetCurrentContext()->HoveredId == id) {
                    io.MouseDown[0] = true;
                    frame();
                    io.MouseDown[0] = false;
                    frame();
                    return true;
                }
            }
        }
        return false;
    }

    //! The window of the innermost open popup (a menu, a modal), or null.
    static ImGuiWindow* top_popup() {
        ImGuiContext& g = *ImGui::GetCurrentContext();
        return g.OpenPopupStack.empty() ? nullptr : g.OpenPopupStack.back().Window;
    }

    //! Opens a menu of the main menu bar.
    bool open_menu(const char* label) {
        return click("##MainMenuBar", label, "##menubar") && top_popup() != nullptr;
    }
    bool click_in_menu(const char* label) {
        ImGuiWindow* menu = top_popup();
        return menu != nullptr && click(menu->Name, label);
    }
    //! Clicks a button of the innermost dialog.
    bool click_button(const char* label) {
        ImGuiWindow* dialog = top_popup();
        return dialog != nullptr && click(dialog->Name, label, nullptr, true);
    }

    EditorFixture fixture_;
    std::unique_ptr<EditorView> view_;
    UiState ui_;
    UiActions out_;
};

TEST_F(ImGuiTest, file_open_mesh_opens_the_browser) {
    frames(2);
    ASSERT_TRUE(open_menu("File"));
    ASSERT_TRUE(click_in_menu("Open mesh..."));
    EXPECT_EQ(ui_.file_browser.purpose, Purpose::OpenMesh);
    frames(2);
    EXPECT_TRUE(
        ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel));
    EXPECT_EQ(std::string(top_popup()->Name).find("Open mesh"), 0u);
}

TEST_F(ImGuiTest, file_save_session_writes_to_the_known_path) {
    view_->session_path = "/s/known.json";
    frames(2);
    ASSERT_TRUE(open_menu("File"));
    ASSERT_TRUE(click_in_menu("Save session"));
    EXPECT_EQ(out_.save_session, "/s/known.json");
    EXPECT_FALSE(ui_.file_browser.open_requested);
}

TEST_F(ImGuiTest, recent_files_open_by_extension) {
    ui_.recent_files = {"/r/a.json", "/r/b.off"};
    frames(2);
    ASSERT_TRUE(open_menu("File"));
    ASSERT_TRUE(click_in_menu("Recent files"));
    ASSERT_TRUE(click_in_menu("b.off##/r/b.off"));
    EXPECT_EQ(out_.open_mesh, "/r/b.off");
    EXPECT_FALSE(out_.open_session);
}

TEST_F(ImGuiTest, undo_is_enabled_only_with_history) {
    frames(2);
    ASSERT_TRUE(open_menu("Edit"));
    click_in_menu("Undo");  // disabled: a click, if it lands at all, does nothing
    EXPECT_FALSE(out_.undo);

    fixture_.editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    fixture_.editor.finish();
    ASSERT_TRUE(fixture_.editor.can_undo());
    frames(2);
    if (top_popup() == nullptr)
        ASSERT_TRUE(open_menu("Edit"));
    ASSERT_TRUE(click_in_menu("Undo"));
    EXPECT_TRUE(out_.undo);
    EXPECT_FALSE(out_.redo);
}

TEST_F(ImGuiTest, view_menu_moves_the_camera_and_emits_view_commands) {
    ui_.camera.set_viewport(950, 776);
    frames(2);
    ASSERT_TRUE(open_menu("View"));
    ASSERT_TRUE(click_in_menu("Wireframe"));
    ASSERT_EQ(out_.commands.size(), 1u);
    EXPECT_EQ(command_to_json(out_.commands[0]),
              (CommandJson{{"type", "set_view"}, {"wireframe", true}}));

    ASSERT_TRUE(open_menu("View"));
    ASSERT_TRUE(click_in_menu("Fit view"));
    Camera expected;  // a fit done here, from the same start
    expected.set_viewport(950, 776);
    expected.fit_to_points(view_->positions());
    EXPECT_NEAR(ui_.camera.pose().distance, expected.pose().distance, 1e-12);
    EXPECT_NE(ui_.camera.pose().distance, Camera().pose().distance);

    ASSERT_TRUE(open_menu("View"));
    ASSERT_TRUE(click_in_menu("Preset views"));
    ASSERT_TRUE(click_in_menu("Top"));
    Camera top = ui_.camera;
    top.set_preset(ViewPreset::Top);
    EXPECT_TRUE(ui_.camera.pose().orientation.isApprox(top.pose().orientation));
    EXPECT_FALSE(ui_.camera.pose().orientation.isApprox(Eigen::Quaterniond::Identity()));
    EXPECT_EQ(out_.commands.size(), 1u);  // the camera is not a command
}

TEST_F(ImGuiTest, browser_saves_a_typed_name_with_its_extension) {
    const fs::path dir = test::temp_dir();
    ui_.file_browser.directory = dir.string();
    open_file_browser(ui_.file_browser, Purpose::SaveSession);
    frames(3);
    type("edit");
    press(kKeyEnter);
    EXPECT_EQ(out_.save_session, (dir / "edit.json").string());
    EXPECT_EQ(ui_.file_browser.purpose, Purpose::None);
    frames(2);
    EXPECT_EQ(top_popup(), nullptr);
}

TEST_F(ImGuiTest, browser_asks_before_overwriting) {
    const fs::path dir = test::temp_dir();
    touch(dir / "shot.png");
    ui_.file_browser.directory = dir.string();
    open_file_browser(ui_.file_browser, Purpose::Screenshot);
    frames(3);
    type("shot");
    press(kKeyEnter);
    EXPECT_FALSE(out_.screenshot);
    EXPECT_EQ(ui_.file_browser.confirm_overwrite, (dir / "shot.png").string());
    ASSERT_NE(top_popup(), nullptr);
    ASSERT_TRUE(click_button("Overwrite"));
    EXPECT_EQ(out_.screenshot, (dir / "shot.png").string());
}

TEST_F(ImGuiTest, browser_lists_the_folder_and_opens_a_clicked_file) {
    const fs::path dir = test::temp_dir();
    touch(dir / "bar.off");
    touch(dir / "skip.txt");
    fs::create_directory(dir / "meshes");
    ui_.file_browser.directory = dir.string();
    open_file_browser(ui_.file_browser, Purpose::OpenMesh);
    frames(3);
    const DirectoryListing& l = ui_.file_browser.listing;
    ASSERT_EQ(l.entries.size(), 2u);
    EXPECT_EQ(l.entries[0].name, "meshes");
    EXPECT_EQ(l.entries[1].name, "bar.off");

    // Typing a name that is not there is an inline error, not a request.
    type("missing.off");
    press(kKeyEnter);
    EXPECT_FALSE(out_.open_mesh);
    EXPECT_NE(ui_.file_browser.error.find("missing.off"), std::string::npos);
    EXPECT_NE(top_popup(), nullptr);

    ui_.file_browser.file_name = "bar.off";
    frame();
    ASSERT_NE(top_popup(), nullptr);
    ASSERT_TRUE(click_button("Open"));
    EXPECT_EQ(out_.open_mesh, (dir / "bar.off").string());
}

TEST_F(ImGuiTest, browser_handles_a_large_folder) {
    const fs::path dir = test::temp_dir();
    for (int i = 0; i < 2000; ++i)
        touch(dir / ("m" + std::to_string(i) + ".obj"));
    ui_.file_browser.directory = dir.string();
    open_file_browser(ui_.file_browser, Purpose::OpenMesh);
    frames(3);
    ASSERT_EQ(ui_.file_browser.listing.entries.size(), 2000u);
    EXPECT_EQ(ui_.file_browser.listing.entries[0].name, "m0.obj");
    EXPECT_EQ(ui_.file_browser.listing.entries[1].name, "m1.obj");  // by name, not number
    EXPECT_EQ(ui_.file_browser.listing.entries[2].name, "m10.obj");
    type("m1999.obj");
    press(kKeyEnter);
    EXPECT_EQ(out_.open_mesh, (dir / "m1999.obj").string());
}

TEST_F(ImGuiTest, browser_escape_cancels) {
    open_file_browser(ui_.file_browser, Purpose::OpenSession);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    press(kKeyEscape);
    frames(1);
    EXPECT_EQ(top_popup(), nullptr);
    EXPECT_EQ(ui_.file_browser.purpose, Purpose::None);
    EXPECT_FALSE(out_.open_session);
}

TEST_F(ImGuiTest, recovery_offer_restore_and_discard) {
    view_->recovery_offer = "grid.off, 3 commands, 2 minutes ago";
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    EXPECT_STREQ(top_popup()->Name, "Restore unsaved session?");
    ASSERT_TRUE(click_button("Restore"));
    EXPECT_TRUE(out_.restore_recovery);
    EXPECT_FALSE(out_.discard_recovery);

    // The app clears the offer once handled; a new offer asks again.
    view_->recovery_offer.clear();
    frames(2);
    EXPECT_EQ(top_popup(), nullptr);
    out_ = {};
    view_->recovery_offer = "again";
    frames(3);
    ASSERT_TRUE(click_button("Discard"));
    EXPECT_TRUE(out_.discard_recovery);
    EXPECT_FALSE(out_.restore_recovery);
}

TEST_F(ImGuiTest, quit_with_unsaved_edits_asks_save_discard_or_cancel) {
    view_->unsaved = true;
    frames(2);
    ASSERT_TRUE(open_menu("File"));
    ASSERT_TRUE(click_in_menu("Quit"));
    EXPECT_FALSE(out_.quit);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    ASSERT_TRUE(click_button("Cancel"));
    EXPECT_FALSE(out_.quit);
    EXPECT_FALSE(ui_.file_browser.quit_requested);

    // Esc is Cancel.
    request_quit(*view_, ui_, out_);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    press(kKeyEscape);
    frames(1);
    EXPECT_EQ(top_popup(), nullptr);
    EXPECT_FALSE(out_.quit);

    request_quit(*view_, ui_, out_);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    ASSERT_TRUE(click_button("Discard"));
    EXPECT_TRUE(out_.quit);
    EXPECT_TRUE(out_.discard_edits);
    EXPECT_FALSE(out_.save_session);
}

TEST_F(ImGuiTest, quit_save_without_a_session_file_asks_for_one_and_quits_after_saving_it) {
    const fs::path dir = test::temp_dir();
    ui_.file_browser.directory = dir.string();
    view_->unsaved = true;
    request_quit(*view_, ui_, out_);
    frames(3);
    ASSERT_TRUE(click_button("Save as..."));
    EXPECT_FALSE(out_.quit);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    EXPECT_EQ(std::string(top_popup()->Name).find("Save session"), 0u);
    type("edit");
    press(kKeyEnter);
    EXPECT_EQ(out_.save_session, (dir / "edit.json").string());
    EXPECT_TRUE(out_.quit);  // the app quits only if that save succeeds
    EXPECT_FALSE(out_.discard_edits);

    // Cancelling the browser cancels the quit too.
    out_ = {};
    request_quit(*view_, ui_, out_);
    frames(3);
    ASSERT_TRUE(click_button("Save as..."));
    frames(3);
    press(kKeyEscape);
    frames(2);
    EXPECT_FALSE(ui_.file_browser.quit_after_save);
    EXPECT_FALSE(out_.quit);
}

TEST_F(ImGuiTest, quit_save_with_a_session_file_saves_there_and_quits) {
    view_->unsaved = true;
    view_->session_path = "/s/known.json";
    request_quit(*view_, ui_, out_);
    frames(3);
    ASSERT_TRUE(click_button("Save"));
    EXPECT_EQ(out_.save_session, "/s/known.json");
    EXPECT_TRUE(out_.quit);
}

TEST_F(ImGuiTest, escape_closes_an_open_menu_and_ctrl_chords_still_work) {
    // The frame the editor builds: menus and dialogs first, then the key bindings.
    auto with_keys = [this] {
        main_menu(*view_, ui_, out_);
        file_dialogs(*view_, ui_, out_);
        key_bindings(*view_, ui_, out_);
    };
    auto key = [&](int k, bool ctrl = false) {
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = ctrl;
        io.KeysDown[k] = true;
        frame(with_keys);
        io.KeysDown[k] = false;
        frame(with_keys);
        io.KeyCtrl = false;
    };
    fixture_.editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    fixture_.editor.finish();
    ui_.tools.tool = Tool::RoiBrush;
    frames(2);
    ASSERT_TRUE(open_menu("View"));
    ASSERT_NE(top_popup(), nullptr);
    // A plain key waits (H would toggle the help), a Ctrl chord works with the menu open.
    key('H');
    EXPECT_FALSE(ui_.show_help);
    key('Z', true);
    EXPECT_TRUE(out_.undo);
    ASSERT_NE(top_popup(), nullptr);
    // Esc closes the menu, and only that: the tool stays.
    key(kKeyEscape);
    EXPECT_EQ(top_popup(), nullptr);
    EXPECT_EQ(ui_.tools.tool, Tool::RoiBrush);
    // With no menu open Esc is the select tool again.
    key(kKeyEscape);
    EXPECT_EQ(ui_.tools.tool, Tool::Select);
    // A submenu: Esc closes it and its parent.
    ASSERT_TRUE(open_menu("View"));
    ASSERT_TRUE(click_in_menu("Preset views"));
    ASSERT_NE(top_popup(), nullptr);
    key(kKeyEscape);
    EXPECT_EQ(top_popup(), nullptr);
}

TEST_F(ImGuiTest, reset_view_returns_to_the_opening_camera_not_the_last_fit) {
    ui_.camera.set_viewport(950, 776);
    ui_.camera.fit_to_points(view_->positions());
    ui_.camera.orbit(30, 10);
    ui_.opening_camera = ui_.camera;  // what the document opened with
    const CameraPose opening = ui_.camera.pose();
    ui_.camera.orbit(200, -50);
    ui_.camera.fit_to_points(view_->positions());  // a later fit: not where R goes
    ui_.camera.zoom(0.5);
    frames(2);
    ASSERT_TRUE(open_menu("View"));
    ASSERT_TRUE(click_in_menu("Reset view"));
    EXPECT_TRUE(ui_.camera.pose().orientation.isApprox(opening.orientation));
    EXPECT_NEAR(ui_.camera.pose().distance, opening.distance, 1e-12);
    EXPECT_LE((ui_.camera.pose().target - opening.target).norm(), 1e-12);
    EXPECT_EQ(ui_.camera.width(), 950);

    // Home does the same.
    ui_.camera.orbit(100, 0);
    ImGuiIO& io = ImGui::GetIO();
    io.KeysDown[kKeyHome] = true;
    frame([this] { key_bindings(*view_, ui_, out_); });
    io.KeysDown[kKeyHome] = false;
    EXPECT_TRUE(ui_.camera.pose().orientation.isApprox(opening.orientation));
}

TEST_F(ImGuiTest, status_bar_spans_the_bottom) {
    ui_.status = "saved /s/x.json";
    view_->unsaved = true;
    frames(2);
    ImGuiWindow* bar = ImGui::FindWindowByName("##status_bar");
    ASSERT_NE(bar, nullptr);
    EXPECT_FLOAT_EQ(bar->Pos.x, 0.0f);
    EXPECT_FLOAT_EQ(bar->Pos.y + bar->Size.y, 800.0f);
    EXPECT_FLOAT_EQ(bar->Size.x, 1280.0f);
    EXPECT_LE(bar->Size.y, 30.0f);
}

TEST(StatusBar, line_names_the_file_marks_unsaved_edits_and_shows_the_status) {
    EditorFixture f;
    EditorView view = f.view();
    view.frame_ms = 16.66;
    UiState ui;
    ui.status = "saved /s/x.json";
    const auto now = std::chrono::steady_clock::now();
    StatusLine line = status_line(view, ui, now);
    EXPECT_EQ(line.file, "grid.off");
    EXPECT_EQ(line.status, "saved /s/x.json");
    EXPECT_EQ(line.frame, "16.7 ms");
    EXPECT_EQ(line.progress, "");
    view.unsaved = true;
    EXPECT_EQ(status_line(view, ui, now).file, "grid.off*");
}

TEST(StatusBar, line_shows_progress_while_work_is_pending) {
    EditorFixture f;
    // Results reach the document only in poll(), which this test never calls: the editor
    // stays busy however fast the worker is, so the assertion does not depend on timing.
    f.editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    f.editor.execute({{"type", "add_anchor"}, {"vertex", 24}, {"kind", "handle"}});
    f.editor.execute({{"type", "move_anchor"}, {"vertex", 24}, {"position", {1.0, 1.0, 0.5}}});
    ASSERT_TRUE(f.editor.busy());
    const EditorView view = f.view();
    UiState ui;
    const std::string progress =
        status_line(view, ui, std::chrono::steady_clock::now(), 2.0).progress;
    // Preparing or solving (with the solver's own start), or waiting to be taken.
    EXPECT_TRUE(progress == "working... 2.0 s" || progress.starts_with("preparing... ") ||
                progress.starts_with("solving... "))
        << progress;
    EXPECT_TRUE(progress.ends_with(" s")) << progress;
    f.editor.finish();
    EXPECT_EQ(status_line(view, ui, std::chrono::steady_clock::now(), 2.0).progress, "");
}

TEST_F(ImGuiTest, help_window_draws_and_closes) {
    ui_.show_help = true;
    frames(3);
    ImGuiWindow* help = ImGui::FindWindowByName("Help");
    ASSERT_NE(help, nullptr);
    EXPECT_TRUE(help->WasActive);
    EXPECT_GT(help->Size.y, 200.0f);  // the table is there
    ASSERT_TRUE(click("Help", "#CLOSE"));
    EXPECT_FALSE(ui_.show_help);
}

// ---------------------------------------------------------------------------------------------
// The replace question: every door that replaces the document asks it with unsaved edits

TEST(FileMenu, an_open_waits_for_the_replace_question_only_with_unsaved_edits) {
    EditorFixture f;
    EditorView view = f.view();
    UiState ui;
    UiActions out;
    out.open_mesh = "/m/b.off";
    EXPECT_FALSE(ask_before_replacing(view, ui, out));  // nothing unsaved: it opens
    EXPECT_EQ(out.open_mesh, "/m/b.off");
    EXPECT_FALSE(ui.file_browser.replace_requested.pending());

    view.unsaved = true;
    EXPECT_TRUE(ask_before_replacing(view, ui, out));
    EXPECT_FALSE(out.open_mesh || out.open_session);
    EXPECT_EQ(ui.file_browser.replace_requested.purpose, Purpose::OpenMesh);
    EXPECT_EQ(ui.file_browser.replace_requested.path, "/m/b.off");
    EXPECT_TRUE(dialog_open(view, ui));  // the keys wait for the question

    // A session dropped while the question waits: the question is about it now.
    UiActions drop;
    std::string status;
    ASSERT_TRUE(open_dropped_files({"/s/edit.json"}, drop, status));
    EXPECT_TRUE(ask_before_replacing(view, ui, drop));
    EXPECT_FALSE(drop.open_session);
    EXPECT_EQ(ui.file_browser.replace_requested.purpose, Purpose::OpenSession);
    EXPECT_EQ(ui.file_browser.replace_requested.path, "/s/edit.json");

    // Answers pass: a Discard, and an open after a save of the same frame.
    UiActions discard;
    discard.open_mesh = "/m/c.off";
    discard.discard_edits = true;
    EXPECT_FALSE(ask_before_replacing(view, ui, discard));
    EXPECT_EQ(discard.open_mesh, "/m/c.off");
    UiActions save;
    save.open_mesh = "/m/c.off";
    save.save_session = "/s/edit.json";
    EXPECT_FALSE(ask_before_replacing(view, ui, save));
    EXPECT_EQ(save.open_mesh, "/m/c.off");
    // No open, no question.
    UiActions other;
    other.save_mesh = "/m/out.off";
    EXPECT_FALSE(ask_before_replacing(view, ui, other));
}

TEST(FileMenu, replace_answers_save_discard_cancel) {
    EditorFixture f;
    EditorView view = f.view();
    view.unsaved = true;
    const FileBrowserState::PendingOpen pending{Purpose::OpenSession, "/s/other.json"};

    UiState ui;
    UiActions cancel;
    ui.file_browser.replace_requested = pending;
    answer_replace(UnsavedAnswer::Cancel, view, ui, cancel);
    EXPECT_FALSE(ui.file_browser.replace_requested.pending());
    EXPECT_FALSE(cancel.open_mesh || cancel.open_session || cancel.save_session);

    UiActions discard;
    ui.file_browser.replace_requested = pending;
    answer_replace(UnsavedAnswer::Discard, view, ui, discard);
    EXPECT_EQ(discard.open_session, "/s/other.json");
    EXPECT_TRUE(discard.discard_edits);
    EXPECT_FALSE(discard.save_session);

    // Save without a session file: the browser first; the open waits for that save.
    UiActions save_as;
    ui.file_browser.replace_requested = pending;
    answer_replace(UnsavedAnswer::Save, view, ui, save_as);
    EXPECT_FALSE(save_as.open_session || save_as.save_session);
    EXPECT_EQ(ui.file_browser.purpose, Purpose::SaveSession);
    EXPECT_EQ(ui.file_browser.open_after_save.path, "/s/other.json");

    // Save with one: saved there, then opened (the app opens only if the save succeeded).
    UiState ui2;
    view.session_path = "/s/edit.json";
    UiActions save;
    ui2.file_browser.replace_requested = pending;
    answer_replace(UnsavedAnswer::Save, view, ui2, save);
    EXPECT_EQ(save.save_session, "/s/edit.json");
    EXPECT_EQ(save.open_session, "/s/other.json");
    EXPECT_FALSE(save.discard_edits);
}

TEST_F(ImGuiTest, replace_question_asks_save_discard_or_cancel) {
    view_->unsaved = true;
    ui_.recent_files = {"/r/b.off"};
    frames(2);
    // Recent files with unsaved edits: the question, not an open.
    ASSERT_TRUE(open_menu("File"));
    ASSERT_TRUE(click_in_menu("Recent files"));
    ASSERT_TRUE(click_in_menu("b.off##/r/b.off"));
    ASSERT_TRUE(ask_before_replacing(*view_, ui_, out_));  // what the app does with out_
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    EXPECT_STREQ(top_popup()->Name, "Open with unsaved edits?");
    ASSERT_TRUE(click_button("Cancel"));
    EXPECT_FALSE(out_.open_mesh);
    EXPECT_FALSE(ui_.file_browser.replace_requested.pending());
    frames(2);
    EXPECT_EQ(top_popup(), nullptr);

    // Esc is Cancel.
    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/r/b.off"};
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    press(kKeyEscape);
    frames(1);
    EXPECT_EQ(top_popup(), nullptr);
    EXPECT_FALSE(out_.open_mesh);
    EXPECT_FALSE(ui_.file_browser.replace_requested.pending());

    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/r/b.off"};
    frames(3);
    ASSERT_TRUE(click_button("Discard"));
    EXPECT_EQ(out_.open_mesh, "/r/b.off");
    EXPECT_TRUE(out_.discard_edits);
    EXPECT_FALSE(out_.save_session);
}

TEST_F(ImGuiTest, replace_save_as_opens_once_the_session_is_saved_and_its_cancel_opens_nothing) {
    const fs::path dir = test::temp_dir();
    ui_.file_browser.directory = dir.string();
    view_->unsaved = true;
    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/m/b.off"};
    frames(3);
    ASSERT_TRUE(click_button("Save as..."));
    EXPECT_FALSE(out_.open_mesh);
    frames(3);
    ASSERT_NE(top_popup(), nullptr);
    EXPECT_EQ(std::string(top_popup()->Name).find("Save session"), 0u);
    type("edit");
    press(kKeyEnter);
    EXPECT_EQ(out_.save_session, (dir / "edit.json").string());
    EXPECT_EQ(out_.open_mesh, "/m/b.off");
    EXPECT_FALSE(out_.discard_edits);
    EXPECT_FALSE(ui_.file_browser.open_after_save.pending());

    // Cancelling the browser cancels the open too.
    out_ = {};
    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/m/b.off"};
    frames(3);
    ASSERT_TRUE(click_button("Save as..."));
    frames(3);
    press(kKeyEscape);
    frames(2);
    EXPECT_FALSE(ui_.file_browser.open_after_save.pending());
    EXPECT_FALSE(out_.open_mesh || out_.save_session);
    // A later save of its own opens nothing.
    open_file_browser(ui_.file_browser, Purpose::SaveSession);
    frames(3);
    type("other");
    press(kKeyEnter);
    EXPECT_EQ(out_.save_session, (dir / "other.json").string());
    EXPECT_FALSE(out_.open_mesh);
}

TEST_F(ImGuiTest, one_question_at_a_time) {
    view_->unsaved = true;
    ui_.file_browser.quit_requested = true;
    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/m/b.off"};
    frames(3);
    ASSERT_EQ(ImGui::GetCurrentContext()->OpenPopupStack.Size, 1);
    EXPECT_STREQ(top_popup()->Name, "Quit with unsaved edits?");
    ASSERT_TRUE(click_button("Cancel"));
    frames(3);
    // The other question comes once the first is answered.
    ASSERT_EQ(ImGui::GetCurrentContext()->OpenPopupStack.Size, 1);
    EXPECT_STREQ(top_popup()->Name, "Open with unsaved edits?");
    EXPECT_FALSE(out_.quit);
}

TEST_F(ImGuiTest, ctrl_o_opens_the_mesh_browser_unless_a_question_waits) {
    auto with_keys = [this] {
        main_menu(*view_, ui_, out_);
        file_dialogs(*view_, ui_, out_);
        key_bindings(*view_, ui_, out_);
    };
    auto ctrl_o = [&] {
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = true;
        io.KeysDown['O'] = true;
        frame(with_keys);
        io.KeysDown['O'] = false;
        frame(with_keys);
        io.KeyCtrl = false;
    };
    view_->unsaved = true;
    ui_.file_browser.replace_requested = {Purpose::OpenMesh, "/m/b.off"};
    frame(with_keys);
    ctrl_o();
    EXPECT_EQ(ui_.file_browser.purpose, Purpose::None);
    ui_.file_browser.replace_requested = {};
    frames(2);
    ctrl_o();
    EXPECT_EQ(ui_.file_browser.purpose, Purpose::OpenMesh);
}

}  // namespace
}  // namespace lapedit::ui
