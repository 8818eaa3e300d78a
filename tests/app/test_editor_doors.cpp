// The doors that replace the open document (File > Open mesh, File > Open session, Recent
// files, a file dropped on the window), driven headlessly through the real interface: with
// unsaved edits each asks Save / Discard / Cancel before anything is replaced, as quitting
// does; an open that fails changes nothing; a Discard leaves no recovery offer behind.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui_internal.h>

#include "engine/edit/persistence/recovery.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/io/io.h"
#include "tests/app/headless_editor.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using test::HeadlessEditor;
using Purpose = ui::FileBrowserState::Purpose;

constexpr int kKeyEnter = 257, kKeyEscape = 256, kKeyBackspace = 259;
//! Small windows: every frame draws the scene.
constexpr int kWindowWidth = 800, kWindowHeight = 600;

AppOptions editor_doors_options_for(const std::string& mesh, const std::string& state_dir) {
    AppOptions o;
    o.mesh_path = mesh;
    o.state_dir = state_dir;
    return o;
}

void editor_doors_add_three_edits(Editor& e) {
    e.execute(nlohmann::json::parse(R"({"type": "add_anchor", "vertex": 0, "kind": "fixed"})"));
    e.execute(nlohmann::json::parse(R"({"type": "add_anchor", "vertex": 201, "kind": "handle"})"));
    e.execute(nlohmann::json::parse(
        R"({"type": "move_anchor", "vertex": 201, "position": [1, 0, 3.5]})"));
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

//! The session files of the recovery stores in `state` (running editors' included).
std::vector<std::string> recovery_files(const std::string& state) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(state, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("recovery-", 0) == 0 && e.path().extension() == ".json" &&
            name.find(".meta.") == std::string::npos)
            files.push_back(e.path().string());
    }
    return files;
}

//! Whether the popup whose title starts with `title` is on screen (last frame's popup stack).
bool popup_open(const std::string& title) {
    for (const ImGuiPopupData& p : GImGui->OpenPopupStack) {
        if (p.Window && std::string(p.Window->Name).starts_with(title))
            return true;
    }
    return false;
}
bool replace_question_open() {
    return popup_open("Open with unsaved edits?");
}

void press(HeadlessEditor& h, int key) {
    h.io().KeysDown[key] = true;
    h.app().note_input();
    h.frame();
    h.io().KeysDown[key] = false;
    h.frame();
}

void type(HeadlessEditor& h, const std::string& text) {
    for (const char c : text)
        h.io().AddInputCharacter(static_cast<unsigned>(c));
    h.frame();
}

//! Clicks the item `label` of window `window_name` (id: the label hashed with the window's id
//! and `scope`, if given), found by moving the mouse down the window's left part until ImGui
//! reports it hovered (menu items span their menu's width).
bool click(HeadlessEditor& h, const char* window_name, const char* label,
           const char* scope = nullptr) {
    ImGuiWindow* window = ImGui::FindWindowByName(window_name);
    if (window == nullptr || !window->WasActive)
        return false;
    ImGuiID seed = window->ID;
    if (scope != nullptr)
        seed = ImHashStr(scope, 0, seed);
    const ImGuiID id = ImHashStr(label, 0, seed);
    ImGuiIO& io = h.io();
    for (float t = 2.0f; t < window->Size.y; t += 2.0f) {
        for (const float dx : {16.0f, 40.0f}) {
            io.MousePos = ImVec2(window->Pos.x + dx, window->Pos.y + t);
            h.frame();
            if (GImGui->HoveredId == id) {
                io.MouseDown[0] = true;
                h.frame();
                io.MouseDown[0] = false;
                h.frame();
                return true;
            }
        }
    }
    return false;
}

ImGuiWindow* top_popup() {
    return GImGui->OpenPopupStack.empty() ? nullptr : GImGui->OpenPopupStack.back().Window;
}

//! The doors, each asked the way a person asks it.
enum class Door { OpenMesh, OpenSession, RecentFiles, Drop };

const char* door_name(Door d) {
    switch (d) {
        case Door::OpenMesh:
            return "File > Open mesh";
        case Door::OpenSession:
            return "File > Open session";
        case Door::RecentFiles:
            return "File > Recent files";
        case Door::Drop:
            return "a drop";
    }
    return "?";
}

//! Asks to open `path` through `door` (the browser: its name field and Enter).
void request_through(HeadlessEditor& h, Door door, const std::string& path) {
    ui::UiState& ui = h.app().ui();
    switch (door) {
        case Door::OpenMesh:
        case Door::OpenSession:
            ui.file_browser.directory = fs::path(path).parent_path().string();
            ui::open_file_browser(
                ui.file_browser, door == Door::OpenMesh ? Purpose::OpenMesh : Purpose::OpenSession);
            h.app().note_input();
            h.frames(3);
            type(h, fs::path(path).filename().string());
            press(h, kKeyEnter);
            break;
        case Door::RecentFiles: {
            ui.recent_files = {path};
            h.frames(2);
            ASSERT_TRUE(click(h, "##MainMenuBar", "File", "##menubar")) << "the File menu";
            ASSERT_NE(top_popup(), nullptr);
            ASSERT_TRUE(click(h, top_popup()->Name, "Recent files"));
            const std::string label = fs::path(path).filename().string() + "##" + path;
            ASSERT_TRUE(click(h, top_popup()->Name, label.c_str())) << label;
            h.io().MousePos = ImVec2(-1, -1);
            break;
        }
        case Door::Drop:
            h.app().request_open(path);
            break;
    }
    h.frames(3);
}

constexpr Door kDoors[] = {Door::OpenMesh, Door::OpenSession, Door::RecentFiles, Door::Drop};

//! A temporary folder with the document's mesh (bar.off), a second mesh (cube.off) and a session
//! on that second mesh (second.json: one anchor): what the doors open.
struct Files {
    std::string dir = test::temp_dir();
    std::string bar = dir + "/bar.off";
    std::string second_mesh = dir + "/cube.off";
    std::string second_session = dir + "/second.json";
    Files() {
        fs::copy_file(test::source_path("assets/meshes/bar.off"), bar);
        fs::copy_file(test::source_path("assets/meshes/cube.off"), second_mesh);
        Editor e(read_mesh(second_mesh));
        e.execute(nlohmann::json::parse(R"({"type": "add_anchor", "vertex": 7, "kind": "fixed"})"));
        MeshReference ref;
        ref.path = "cube.off";
        ref.vertices = e.rest().num_vertices();
        ref.faces = e.rest().num_faces();
        ref.sha256 = sha256_file(second_mesh);
        save_session(record_session(e, ref), second_session);
    }
    //! What `door` opens, and the mesh that is then shown.
    std::string target(Door door) const {
        return door == Door::OpenSession ? second_session : second_mesh;
    }
    std::string state(const std::string& name = "state") const { return dir + "/" + name; }
};

//! The editor on the bar with three unsaved edits, autosaved: what every door replaces.
struct Edited {
    std::string state;
    HeadlessEditor h;
    MatrixXd positions;
    std::string recovery_bytes;  //!< the recovery file as the autosave wrote it
    Edited(const Files& files, const std::string& state_name, const std::string& save_as = "")
        : state(files.state(state_name)),
          h(
              [&] {
                  AppOptions o = editor_doors_options_for(files.bar, state);
                  o.save_as = save_as;
                  return o;
              }(),
              kWindowWidth, kWindowHeight) {
        h.frames(1);
        editor_doors_add_three_edits(h.app().editor());
        h.settle();
        h.app().idle();  // the autosave
        positions = h.app().editor().display_positions();
        // The edits came before the first autosave, which wrote all three at once.
        const std::vector<std::string> files_now = recovery_files(state);
        if (files_now.size() == 1 && load_session(files_now[0]).commands.size() == 3)
            recovery_bytes = read_bytes(files_now[0]);
    }
    //! The document is the bar with its three edits, unsaved, and nothing else opened.
    void expect_unchanged(const Files& files) {
        EXPECT_EQ(h.app().mesh_path(), files.bar);
        EXPECT_EQ(h.app().editor().commands().size(), 3u);
        EXPECT_TRUE(h.app().unsaved());
        EXPECT_EQ(h.app().editor().display_positions(), positions);
        // Its recovery file is there, as the autosave wrote it.
        const std::vector<std::string> now = recovery_files(state);
        ASSERT_EQ(now.size(), 1u);
        EXPECT_EQ(read_bytes(now[0]), recovery_bytes);
    }
    //! `door`'s file is open, with nothing unsaved and no recovery file left of the bar.
    void expect_opened(const Files& files, Door door) {
        EXPECT_TRUE(fs::equivalent(h.app().mesh_path(), files.second_mesh)) << h.app().status();
        EXPECT_EQ(h.app().editor().rest().num_vertices(), 386);
        EXPECT_EQ(h.app().editor().commands().size(), door == Door::OpenSession ? 1u : 0u);
        EXPECT_FALSE(h.app().unsaved());
        EXPECT_TRUE(recovery_files(state).empty());
    }
};

TEST(EditorDoors, with_unsaved_edits_every_door_asks_and_changes_nothing) {
    const Files files;
    for (const Door door : kDoors) {
        SCOPED_TRACE(door_name(door));
        Edited e(files, "state" + std::to_string(int(door)));
        ASSERT_FALSE(e.recovery_bytes.empty()) << "the autosave wrote no recovery file";
        request_through(e.h, door, files.target(door));
        EXPECT_TRUE(replace_question_open());
        const auto& pending = e.h.app().ui().file_browser.replace_requested;
        EXPECT_EQ(pending.path, files.target(door));
        EXPECT_EQ(pending.purpose,
                  door == Door::OpenSession ? Purpose::OpenSession : Purpose::OpenMesh);
        e.expect_unchanged(files);
        e.h.frames(5);  // the question waits: nothing opens meanwhile
        EXPECT_TRUE(replace_question_open());
        e.expect_unchanged(files);
    }
}

TEST(EditorDoors, cancel_and_escape_keep_the_document_and_open_nothing) {
    const Files files;
    for (const Door door : kDoors) {
        SCOPED_TRACE(door_name(door));
        Edited e(files, "state" + std::to_string(int(door)));
        request_through(e.h, door, files.target(door));
        ASSERT_TRUE(replace_question_open());
        press(e.h, kKeyEscape);  // Esc is Cancel
        e.h.frames(3);
        EXPECT_FALSE(replace_question_open());
        EXPECT_FALSE(e.h.app().ui().file_browser.replace_requested.pending());
        e.expect_unchanged(files);
        // The Cancel button's answer, as the app takes it.
        request_through(e.h, door, files.target(door));
        ASSERT_TRUE(replace_question_open());
        e.h.app().answer_replace(ui::UnsavedAnswer::Cancel);
        e.h.frames(3);
        EXPECT_FALSE(replace_question_open());
        e.expect_unchanged(files);
    }
}

TEST(EditorDoors, discard_opens_the_new_file_and_no_recovery_offer_is_left) {
    const Files files;
    for (const Door door : kDoors) {
        SCOPED_TRACE(door_name(door));
        const std::string state = files.state("state" + std::to_string(int(door)));
        {
            Edited e(files, "state" + std::to_string(int(door)));
            request_through(e.h, door, files.target(door));
            ASSERT_TRUE(replace_question_open());
            e.h.app().answer_replace(ui::UnsavedAnswer::Discard);
            e.h.frames(3);
            EXPECT_FALSE(replace_question_open());
            e.expect_opened(files, door);
            if (door == Door::OpenSession)
                EXPECT_EQ(e.h.app().session_path(), files.second_session);
            // The new document's own edits, then the editor goes away without saving them.
            e.h.app().editor().execute(
                nlohmann::json::parse(R"({"type": "add_anchor", "vertex": 3, "kind": "fixed"})"));
            e.h.settle();
        }
        // The next start offers the new document's edits only: the bar's were discarded.
        const std::vector<RecoveryCandidate> offers = find_recoverable(state);
        ASSERT_EQ(offers.size(), 1u);
        EXPECT_TRUE(fs::equivalent(offers[0].mesh_path, files.second_mesh)) << offers[0].mesh_path;
        EXPECT_EQ(offers[0].command_count, door == Door::OpenSession ? 2u : 1u);
    }
}

TEST(EditorDoors, save_writes_the_session_then_opens) {
    const Files files;
    for (const Door door : kDoors) {
        SCOPED_TRACE(door_name(door));
        const std::string saved = files.dir + "/saved" + std::to_string(int(door)) + ".json";
        {
            Edited e(files, "state" + std::to_string(int(door)), saved);
            request_through(e.h, door, files.target(door));
            ASSERT_TRUE(replace_question_open());
            e.h.app().answer_replace(ui::UnsavedAnswer::Save);
            e.h.frames(3);
            EXPECT_FALSE(replace_question_open());
            e.expect_opened(files, door);
        }
        EXPECT_TRUE(find_recoverable(files.state("state" + std::to_string(int(door)))).empty());
        // The saved session is the bar's three edits (and the camera a save records).
        const Session s = load_session(saved);
        ASSERT_EQ(s.commands.size(), 4u);
        EXPECT_EQ(s.commands[2].at("type"), "move_anchor");
        EXPECT_EQ(s.mesh.sha256, sha256_file(files.bar));
    }
}

TEST(EditorDoors, save_without_a_session_file_asks_for_one_and_opens_once_saved) {
    const Files files;
    Edited e(files, "state");
    request_through(e.h, Door::OpenMesh, files.second_mesh);
    ASSERT_TRUE(replace_question_open());
    e.h.app().answer_replace(ui::UnsavedAnswer::Save);
    e.h.frames(3);
    // The browser, saving a session (one popup id for every purpose: its name is the first).
    ASSERT_NE(top_popup(), nullptr);
    EXPECT_TRUE(std::string(top_popup()->Name).ends_with("###file_browser"));
    EXPECT_EQ(e.h.app().ui().file_browser.purpose, Purpose::SaveSession);
    e.expect_unchanged(files);
    // Esc in the browser: the open is cancelled too.
    press(e.h, kKeyEscape);
    e.h.frames(3);
    EXPECT_EQ(top_popup(), nullptr);
    EXPECT_FALSE(e.h.app().ui().file_browser.open_after_save.pending());
    e.expect_unchanged(files);

    request_through(e.h, Door::Drop, files.second_mesh);
    ASSERT_TRUE(replace_question_open());
    e.h.app().ui().file_browser.directory = files.dir;
    e.h.app().answer_replace(ui::UnsavedAnswer::Save);
    e.h.frames(3);
    // The proposed name is the mesh's stem: type over it.
    for (int i = 0; i < 20; ++i)
        press(e.h, kKeyBackspace);
    type(e.h, "kept");
    press(e.h, kKeyEnter);
    e.h.frames(3);
    ASSERT_TRUE(fs::exists(files.dir + "/kept.json")) << e.h.app().status();
    EXPECT_EQ(load_session(files.dir + "/kept.json").commands.size(), 4u);
    e.expect_opened(files, Door::Drop);
}

TEST(EditorDoors, a_save_that_fails_opens_nothing_and_says_why) {
    const Files files;
    Edited e(files, "state", files.dir + "/no/such/folder/s.json");
    request_through(e.h, Door::Drop, files.second_mesh);
    ASSERT_TRUE(replace_question_open());
    e.h.app().answer_replace(ui::UnsavedAnswer::Save);
    e.h.frames(3);
    EXPECT_NE(e.h.app().status().find("could not save session"), std::string::npos)
        << e.h.app().status();
    EXPECT_FALSE(replace_question_open());
    // The bar with its edits (and the camera command the save recorded first), unsaved.
    EXPECT_EQ(e.h.app().mesh_path(), files.bar);
    EXPECT_TRUE(e.h.app().unsaved());
    const std::vector<CommandJson>& commands = e.h.app().editor().commands();
    ASSERT_EQ(commands.size(), 4u);
    EXPECT_EQ(commands[2].at("type"), "move_anchor");
    EXPECT_EQ(commands[3].at("type"), "camera");
    EXPECT_EQ(recovery_files(e.state).size(), 1u);
}

TEST(EditorDoors, without_unsaved_edits_every_door_opens_at_once) {
    const Files files;
    for (const Door door : kDoors) {
        SCOPED_TRACE(door_name(door));
        const std::string state = files.state("state" + std::to_string(int(door)));
        HeadlessEditor h(editor_doors_options_for(files.bar, state), kWindowWidth, kWindowHeight);
        h.frames(2);
        ASSERT_FALSE(h.app().unsaved());
        request_through(h, door, files.target(door));
        EXPECT_FALSE(replace_question_open());
        EXPECT_FALSE(h.app().ui().file_browser.replace_requested.pending());
        EXPECT_TRUE(fs::equivalent(h.app().mesh_path(), files.second_mesh)) << h.app().status();
        EXPECT_FALSE(h.app().unsaved());
    }
}

TEST(EditorDoors, an_open_that_fails_keeps_the_document_its_edits_and_their_recovery_file) {
    const Files files;
    const std::string broken_mesh = files.dir + "/broken.off";
    std::ofstream(broken_mesh) << "OFF\n3 1 0\n0 0 0\n1 0 0\n";  // cut short
    // A session whose mesh is fine but whose commands are not: refused after the mesh is read.
    const std::string broken_session = files.dir + "/broken.json";
    {
        nlohmann::json j = nlohmann::json::parse(read_bytes(files.second_session));
        j["commands"].push_back({{"type", "add_anchor"}, {"vertex", 100000}, {"kind", "fixed"}});
        std::ofstream(broken_session) << j.dump(2);
    }
    const std::string state = files.state();
    {
        Edited e(files, "state");
        for (const auto& [door, path] :
             {std::pair{Door::Drop, broken_mesh}, std::pair{Door::OpenSession, broken_session}}) {
            SCOPED_TRACE(path);
            request_through(e.h, door, path);
            ASSERT_TRUE(replace_question_open());
            e.h.app().answer_replace(ui::UnsavedAnswer::Discard);
            e.h.frames(3);
            EXPECT_NE(e.h.app().status().find("could not open"), std::string::npos)
                << e.h.app().status();
            e.expect_unchanged(files);
        }
    }
    // The edits are still offered back: the Discard never happened.
    const std::vector<RecoveryCandidate> offers = find_recoverable(state);
    ASSERT_EQ(offers.size(), 1u);
    EXPECT_EQ(offers[0].command_count, 3u);
    EXPECT_TRUE(fs::equivalent(offers[0].mesh_path, files.bar)) << offers[0].mesh_path;
}

TEST(EditorDoors, a_document_replaced_without_being_asked_stays_recoverable) {
    // EditorApp::open_mesh called directly (not a door: no question) with unsaved edits: the
    // edits stay in a recovery file for the next start instead of going silently.
    const Files files;
    const std::string state = files.state();
    {
        Edited e(files, "state");
        ASSERT_TRUE(e.h.app().open_mesh(files.second_mesh)) << e.h.app().status();
        e.h.frames(2);
        EXPECT_TRUE(fs::equivalent(e.h.app().mesh_path(), files.second_mesh));
        EXPECT_FALSE(e.h.app().unsaved());
    }
    const std::vector<RecoveryCandidate> offers = find_recoverable(state);
    ASSERT_EQ(offers.size(), 1u);
    EXPECT_EQ(offers[0].command_count, 3u);
    EXPECT_TRUE(fs::equivalent(offers[0].mesh_path, files.bar)) << offers[0].mesh_path;
}

// ---- undo and redo say what they did; the Undo History walks the timeline ----

TEST(UndoHistoryWindow, undo_redo_name_the_step_and_a_click_walks_to_it) {
    const std::string dir = test::temp_dir();
    HeadlessEditor h(
        editor_doors_options_for(test::source_path("assets/meshes/bar.off"), dir + "/state"),
        kWindowWidth, kWindowHeight);
    h.frames(2);
    editor_doors_add_three_edits(h.app().editor());
    h.settle();
    h.io().KeyCtrl = true;
    press(h, 'Z');
    EXPECT_EQ(h.app().status(), "Undo: Move anchor on vertex 201");
    h.io().KeyShift = true;
    press(h, 'Z');
    h.io().KeyShift = false;
    h.io().KeyCtrl = false;
    EXPECT_EQ(h.app().status(), "Redo: Move anchor on vertex 201");
    EXPECT_EQ(h.app().editor().history_position(), 3u);

    h.app().ui().show_history = true;
    h.app().note_input();
    h.frames(2);
    ASSERT_TRUE(click(h, "Undo History", "Add fixed anchor on vertex 0##1"));
    h.settle();
    EXPECT_EQ(h.app().editor().history_position(), 1u);
    EXPECT_EQ(h.app().editor().document().anchors.size(), 1u);
    EXPECT_EQ(h.app().status(), "Undo 2 steps, the last: Add handle anchor on vertex 201");
    ASSERT_TRUE(click(h, "Undo History", "Move anchor on vertex 201##3"));
    h.settle();
    EXPECT_EQ(h.app().editor().history_position(), 3u);
    EXPECT_EQ(h.app().status(), "Redo 2 steps, the last: Move anchor on vertex 201");
}

}  // namespace
}  // namespace lapedit
