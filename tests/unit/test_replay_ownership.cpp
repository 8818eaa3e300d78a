// `lapedit replay` owns only what it writes (docs/robustness.md): its staging folders carry a
// marker and only those are removed; a file in --out that the last replay there did not write
// (its manifest) is replaced only with --overwrite; an input of the session is never replaced;
// screenshot pixels have a budget. Each test runs the binary as a person does and checks the
// user's files byte for byte.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/unit/support.h"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kReplayOwnershipLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

bool replay_ownership_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

std::string replay_ownership_read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

//! `lapedit replay ARGS` with DISPLAY unset; its exit code, and its output in `output`.
int replay_ownership_replay(const std::string& args, std::string* output = nullptr) {
    // One log per test: ctest runs this program's tests in parallel processes.
    const std::string log = std::string(LAPEDIT_TEST_TMP) + "/replay-ownership-" +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                            ".log";
    const int status = std::system(
        ("env -u DISPLAY " + kReplayOwnershipLapedit + " replay " + args + " > " + log + " 2>&1")
            .c_str());
    if (output)
        *output = replay_ownership_read_text(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

//! Every entry under `dir`: a file's bytes, a link's target, "<dir>" for a folder.
std::map<std::string, std::string> replay_ownership_snapshot(const fs::path& dir) {
    std::map<std::string, std::string> all;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string rel = e.path().lexically_relative(dir).string();
        if (e.is_symlink())
            all[rel] = "-> " + fs::read_symlink(e.path()).string();
        else if (e.is_directory())
            all[rel] = "<dir>";
        else
            all[rel] = replay_ownership_read_text(e.path());
    }
    return all;
}

//! A pid that is not running: a child that has exited and been reaped.
pid_t replay_ownership_dead_pid() {
    const pid_t pid = ::fork();
    if (pid == 0)
        ::_exit(0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return pid;
}

//! A session on `mesh_path` (as written in the session) that bends the bar, then `more`.
json bend_session(const std::string& mesh_path, const std::vector<json>& more = {}) {
    json commands = {{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
                     {{"type", "add_anchor"}, {"vertex", 201}, {"kind", "handle"}},
                     {{"type", "move_anchor"}, {"vertex", 201}, {"position", {0.5, 0.2, 3.9}}}};
    for (const json& c : more)
        commands.push_back(c);
    return {{"format", "lapedit-session"},
            {"version", 1},
            {"mesh", {{"path", mesh_path}}},
            {"commands", commands}};
}

json shot(const std::string& name) {
    return {{"type", "screenshot"}, {"name", name}, {"width", 32}, {"height", 24}};
}

//! A folder holding the user's files, the session s.json and its mesh m.off ("m.off" in it).
struct UserFolder {
    fs::path dir;
    std::string session() const { return (dir / "s.json").string(); }
    void write_session(const std::vector<json>& more = {}) const {
        std::ofstream(dir / "s.json") << bend_session("m.off", more).dump(1);
    }
};

UserFolder user_folder() {
    UserFolder f{fs::path(lapedit::test::temp_dir()) / "o"};
    fs::create_directories(f.dir / ".replay-999998/keep");
    std::ofstream(f.dir / ".replay-999998/keep/data.txt") << "x\n";
    const fs::path stale = f.dir / (".replay-" + std::to_string(replay_ownership_dead_pid()));
    fs::create_directories(stale / "keep");
    std::ofstream(stale / "keep/data.txt") << "y\n";
    std::ofstream(f.dir / "notes.txt") << "my notes\n";
    std::ofstream(f.dir / ".bashrc") << "alias ll='ls -l'\n";
    fs::copy_file(lapedit::test::source_path("assets/meshes/bar.off"), f.dir / "m.off");
    f.write_session();
    return f;
}

//! `before` (a snapshot) is still all there, byte for byte.
void expect_kept(const std::map<std::string, std::string>& before, const fs::path& dir) {
    const auto now = replay_ownership_snapshot(dir);
    for (const auto& [name, bytes] : before) {
        const auto it = now.find(name);
        ASSERT_NE(it, now.end()) << name << " was removed";
        EXPECT_TRUE(it->second == bytes) << name << " changed";
    }
}

}  // namespace

TEST(ReplayOwnership, a_stale_looking_folder_replay_did_not_make_is_left_alone) {
    // A `.replay-<pid>` folder of the user's, whose pid is not running: it looks stale but
    // replay did not make it.
    const UserFolder f = user_folder();
    const auto before = replay_ownership_snapshot(f.dir);
    std::string out;
    ASSERT_EQ(
        replay_ownership_replay(f.session() + " --screenshots none --out " + f.dir.string(), &out),
        0)
        << out;
    expect_kept(before, f.dir);
    EXPECT_EQ(replay_ownership_read_text(f.dir / ".replay-999998/keep/data.txt"), "x\n");
    EXPECT_TRUE(fs::exists(f.dir / "final.off"));

    // Beside a folder that does not exist yet: `.o2.replay-<pid>` of the user's stays too.
    const fs::path beside =
        f.dir.parent_path() / (".o2.replay-" + std::to_string(replay_ownership_dead_pid()));
    fs::create_directories(beside / "keep");
    std::ofstream(beside / "keep/data.txt") << "z\n";
    ASSERT_EQ(replay_ownership_replay(
                  f.session() + " --screenshots none --out " + f.dir.string() + "2", &out),
              0)
        << out;
    EXPECT_EQ(replay_ownership_read_text(beside / "keep/data.txt"), "z\n");
    EXPECT_TRUE(fs::exists(f.dir.string() + "2/final.off"));
}

TEST(ReplayOwnership, a_staging_name_taken_by_the_user_gets_another_name) {
    // The replay's own pid: the child makes `.replay-<its pid>` and then becomes lapedit.
    const UserFolder f = user_folder();
    const pid_t child = ::fork();
    if (child == 0) {
        const fs::path taken = f.dir / (".replay-" + std::to_string(::getpid()));
        fs::create_directories(taken);
        std::ofstream(taken / "data.txt") << "mine\n";
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        const std::string session = f.session(), out = f.dir.string();
        ::execl(kReplayOwnershipLapedit.c_str(), "lapedit", "replay", session.c_str(),
                "--screenshots", "none", "--out", out.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(replay_ownership_read_text(f.dir / (".replay-" + std::to_string(child)) / "data.txt"),
              "mine\n");
    EXPECT_TRUE(fs::exists(f.dir / "final.off"));
    for (const auto& e : fs::directory_iterator(f.dir)) {
        const std::string name = e.path().filename().string();
        // No staging folder of the replay's is left (it made one under another name).
        std::error_code ec;
        EXPECT_FALSE(fs::exists(e.path() / ".lapedit-replay-staging", ec)) << name;
    }
}

TEST(ReplayOwnership, a_staging_folder_a_killed_replay_left_is_removed) {
    // One that replay made: its marker names a pid that is gone.
    const UserFolder f = user_folder();
    const pid_t dead = replay_ownership_dead_pid();
    const fs::path stale = f.dir / (".replay-" + std::to_string(dead) + "-0badf00d");
    fs::create_directories(stale / "shots");
    std::ofstream(stale / ".lapedit-replay-staging")
        << "lapedit replay staging folder\npid " << dead << "\ntoken " << std::string(32, 'a')
        << "\n";
    // A marker that names another pid is not one: that folder stays.
    const fs::path other = f.dir / (".replay-" + std::to_string(replay_ownership_dead_pid()));
    fs::create_directories(other);
    std::ofstream(other / ".lapedit-replay-staging")
        << "lapedit replay staging folder\npid 1\ntoken " << std::string(32, 'b') << "\n";
    ASSERT_EQ(replay_ownership_replay(f.session() + " --screenshots none --out " + f.dir.string()),
              0);
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(other / ".lapedit-replay-staging"));
}

TEST(ReplayOwnership, screenshot_names_of_replays_own_are_refused) {
    const UserFolder f = user_folder();
    for (const std::string name : {".replay-999999", ".lapedit-replay-manifest.json",
                                   ".lapedit-replay-staging", ".lapedit-previous"}) {
        f.write_session({shot(name)});
        std::string out;
        EXPECT_EQ(replay_ownership_replay(f.session() + " --out " + f.dir.string(), &out), 1)
            << name;
        EXPECT_TRUE(replay_ownership_contains(out, "command 3 (screenshot)") &&
                    replay_ownership_contains(out, "replay's own"))
            << out;
    }
}

TEST(ReplayOwnership, a_replay_into_the_users_folder_leaves_every_file_of_theirs_as_it_was) {
    const UserFolder f = user_folder();
    const std::string out_dir = " --size 32x24 --out " + f.dir.string();
    std::string out;
    // Failures, each before anything is computed: nothing in the folder changes.
    struct Case {
        std::vector<json> more;
        std::string flags;
        std::vector<std::string> words;
    };
    fs::create_hard_link(f.dir / "m.off", f.dir / "hard.png");
    fs::create_symlink("m.off", f.dir / "soft.png");
    const std::vector<Case> cases = {
        {{shot("notes.txt")},
         "",
         {"command 3 (screenshot)", "notes.txt", "was not written by replay",
          "--overwrite replaces it"}},
        {{shot(".bashrc")}, "", {".bashrc", "was not written by replay", "--overwrite"}},
        {{shot("s.json")}, "", {"s.json", "is the session file", "never writes over its inputs"}},
        {{shot("s.json")}, "--overwrite", {"s.json", "is the session file"}},
        {{shot("m.off")}, "--overwrite", {"m.off", "is the session's mesh"}},
        {{shot("hard.png")}, "--overwrite", {"hard.png", "is the session's mesh"}},
        {{shot("soft.png")}, "--overwrite", {"soft.png", "is the session's mesh"}},
        // A command that fails while replaying (its handle is outside the bi-Laplacian ROI).
        {{{{"type", "set_method"}, {"method", "bilaplacian"}},
          {{"type", "roi_set"}, {"vertices", {90, 91, 92, 93}}}},
         "",
         {"command 4 (roi_set)", "outside the region of interest"}},
    };
    for (const Case& c : cases) {
        f.write_session(c.more);
        const auto before = replay_ownership_snapshot(f.dir);
        EXPECT_EQ(replay_ownership_replay(f.session() + " " + c.flags + out_dir, &out), 1)
            << json(c.more).dump();
        for (const std::string& word : c.words)
            EXPECT_TRUE(replay_ownership_contains(out, word)) << word << " in:\n" << out;
        EXPECT_EQ(replay_ownership_snapshot(f.dir), before) << out;
    }

    // The mesh named final.off, in --out: refused, --overwrite or not.
    fs::rename(f.dir / "m.off", f.dir / "final.off");
    std::ofstream(f.dir / "s.json") << bend_session("final.off").dump();
    auto before = replay_ownership_snapshot(f.dir);
    EXPECT_EQ(replay_ownership_replay(f.session() + " --overwrite" + out_dir, &out), 1);
    EXPECT_TRUE(replay_ownership_contains(out, "final.off is the session's mesh")) << out;
    EXPECT_EQ(replay_ownership_snapshot(f.dir), before);
    fs::rename(f.dir / "final.off", f.dir / "m.off");

    // A success writes its files and changes nothing of the user's.
    f.write_session({shot("a.png")});
    before = replay_ownership_snapshot(f.dir);
    ASSERT_EQ(replay_ownership_replay(f.session() + out_dir, &out), 0) << out;
    expect_kept(before, f.dir);
    for (const char* name :
         {"final.off", "final.png", "a.png", "report.json", ".lapedit-replay-manifest.json"})
        EXPECT_TRUE(fs::exists(f.dir / name)) << name;
    const json manifest =
        json::parse(replay_ownership_read_text(f.dir / ".lapedit-replay-manifest.json"));
    EXPECT_EQ(manifest["files"]["a.png"]["bytes"], fs::file_size(f.dir / "a.png"));
    EXPECT_FALSE(manifest["files"].contains("notes.txt"));
}

TEST(ReplayOwnership, a_second_replay_replaces_its_own_files_and_nothing_else) {
    const UserFolder f = user_folder();
    const std::string out_dir = " --size 32x24 --screenshots every --out " + f.dir.string();
    f.write_session({shot("a.png")});
    std::string out;
    ASSERT_EQ(replay_ownership_replay(f.session() + out_dir, &out), 0) << out;
    const std::string first = replay_ownership_read_text(f.dir / "final.off");
    // Another session into the same folder: its own earlier outputs are replaced.
    f.write_session(
        {{{"type", "move_anchor"}, {"vertex", 201}, {"position", {0, 0, 3}}}, shot("a.png")});
    ASSERT_EQ(replay_ownership_replay(f.session() + out_dir, &out), 0) << out;
    EXPECT_NE(replay_ownership_read_text(f.dir / "final.off"), first);
    EXPECT_TRUE(fs::exists(f.dir / "shots/004_screenshot.png"));
    EXPECT_FALSE(replay_ownership_contains(out, "replaced")) << out;

    // A file of replay's that the user changed since is theirs now.
    std::ofstream(f.dir / "final.off", std::ios::app) << "# my edit\n";
    auto before = replay_ownership_snapshot(f.dir);
    EXPECT_EQ(replay_ownership_replay(f.session() + out_dir, &out), 1);
    EXPECT_TRUE(replay_ownership_contains(out, "final.off changed since replay wrote it") &&
                replay_ownership_contains(out, "--overwrite replaces it"))
        << out;
    EXPECT_EQ(replay_ownership_snapshot(f.dir), before);
    // So is a file of theirs in shots/: the folder is not replaced whole.
    fs::remove(f.dir / "final.off");
    std::ofstream(f.dir / "shots/mine.txt") << "keep\n";
    before = replay_ownership_snapshot(f.dir);
    EXPECT_EQ(replay_ownership_replay(f.session() + out_dir, &out), 1);
    EXPECT_TRUE(
        replay_ownership_contains(out, "shots holds shots/mine.txt, which replay did not write"))
        << out;
    EXPECT_EQ(replay_ownership_snapshot(f.dir), before);

    // --overwrite replaces it and says so, in the output and in report.json.
    ASSERT_EQ(replay_ownership_replay(f.session() + " --overwrite" + out_dir, &out), 0) << out;
    EXPECT_TRUE(replay_ownership_contains(out, "note: replaced " + (f.dir / "shots").string() +
                                                   ", which replay did not write (--overwrite)"))
        << out;
    EXPECT_FALSE(fs::exists(f.dir / "shots/mine.txt"));
    const json report = json::parse(replay_ownership_read_text(f.dir / "report.json"));
    ASSERT_TRUE(report.contains("notes")) << report.dump();
    EXPECT_TRUE(replay_ownership_contains(report["notes"].dump(), "replaced")) << report.dump();
    EXPECT_EQ(replay_ownership_read_text(f.dir / "notes.txt"), "my notes\n");
}

TEST(ReplayOwnership, overwrite_replaces_a_users_file_and_says_so) {
    const UserFolder f = user_folder();
    f.write_session({shot("notes.txt")});
    std::string out;
    ASSERT_EQ(replay_ownership_replay(
                  f.session() + " --overwrite --size 32x24 --out " + f.dir.string(), &out),
              0)
        << out;
    EXPECT_TRUE(replay_ownership_contains(out, "note: replaced " + (f.dir / "notes.txt").string()))
        << out;
    EXPECT_EQ(replay_ownership_read_text(f.dir / "notes.txt").substr(1, 3), "PNG");
    EXPECT_EQ(replay_ownership_read_text(f.dir / ".bashrc"), "alias ll='ls -l'\n");
    // Now it is replay's: the next replay replaces it without --overwrite.
    ASSERT_EQ(replay_ownership_replay(f.session() + " --size 32x24 --out " + f.dir.string(), &out),
              0)
        << out;
}

TEST(ReplayOwnership, screenshot_pixels_are_refused_over_their_budget_before_anything_runs) {
    const UserFolder f = user_folder();
    const auto big = [](const std::string& name, int w, int h) {
        return json{{"type", "screenshot"}, {"name", name}, {"width", w}, {"height", h}};
    };
    std::string out;
    json beside = big("b.png", 8192, 8192);
    beside["beside"] = "a.png";
    f.write_session({big("a.png", 8192, 8192), beside});
    EXPECT_EQ(replay_ownership_replay(f.session() + " --out " + f.dir.string() + "/r", &out), 1);
    EXPECT_TRUE(replay_ownership_contains(out, "command 4 (screenshot)") &&
                replay_ownership_contains(out, "16384x8192") &&
                replay_ownership_contains(out, "134217728 pixels") &&
                replay_ownership_contains(out, "67108864 pixels (8192x8192)"))
        << out;
    EXPECT_FALSE(fs::exists(f.dir / "r"));

    // Images kept for a later `beside`: at most one of the largest size at once.
    json c = big("c.png", 16, 8192), d = big("d.png", 16, 8192);
    c["beside"] = "a.png";
    d["beside"] = "b.png";
    f.write_session({big("a.png", 5000, 8192), big("b.png", 5000, 8192), c, d});
    EXPECT_EQ(replay_ownership_replay(f.session() + " --out " + f.dir.string() + "/r", &out), 1);
    EXPECT_TRUE(replay_ownership_contains(out, "command 4 (screenshot): keeping \"b.png\"") &&
                replay_ownership_contains(out, "81920000 pixels"))
        << out;

    // Released after its last `beside`: a then c, b then d, fit. (The session then fails at a
    // command that runs first, so no large image is rendered.)
    f.write_session({{{"type", "set_method"}, {"method", "bilaplacian"}},
                     {{"type", "roi_set"}, {"vertices", {90, 91, 92, 93}}},
                     big("a.png", 5000, 8192),
                     c,
                     big("b.png", 5000, 8192),
                     d});
    EXPECT_EQ(replay_ownership_replay(f.session() + " --out " + f.dir.string() + "/r", &out), 1);
    EXPECT_TRUE(replay_ownership_contains(out, "command 4 (roi_set)")) << out;
    EXPECT_FALSE(replay_ownership_contains(out, "over the budget")) << out;
}

// ---- states that show nothing, and a membrane that would move nothing ----------------------

TEST(ReplaySilentAcceptance, a_field_or_view_without_its_input_is_a_note_naming_the_command) {
    const UserFolder f = user_folder();
    f.write_session({{{"type", "show_field"}, {"field", "function"}},
                     {{"type", "paint_function"}, {"vertices", {0, 201}}, {"value", 1.0}},
                     {{"type", "set_view"}, {"mode", "uv"}},
                     {{"type", "parameterize"}, {"method", "harmonic"}},
                     {{"type", "show_field"}, {"field", "distortion"}},
                     {{"type", "set_view"}, {"mode", "3d"}}});
    std::string out;
    ASSERT_EQ(replay_ownership_replay(
                  f.session() + " --screenshots none --out " + f.dir.string() + "/r", &out),
              0)
        << out;
    EXPECT_TRUE(
        replay_ownership_contains(out,
                                  "note: command 3 (show_field): the function field has no values "
                                  "until some are painted (paint_function first)"))
        << out;
    EXPECT_TRUE(replay_ownership_contains(
        out,
        "note: command 5 (set_view): the uv view shows the 3D view until a "
        "parameterization runs"))
        << out;
    // Once the uvs exist, the distortion field shows: no note for command 7.
    EXPECT_FALSE(replay_ownership_contains(out, "command 7")) << out;
    const json report = json::parse(replay_ownership_read_text(f.dir / "r/report.json"));
    ASSERT_EQ(report["notes"].size(), 2u) << report["notes"].dump();
    EXPECT_TRUE(replay_ownership_contains(report["notes"][0], "command 3 (show_field)"));

    f.write_session({{{"type", "show_field"}, {"field", "distortion"}}});
    ASSERT_EQ(replay_ownership_replay(
                  f.session() + " --screenshots none --out " + f.dir.string() + "/r", &out),
              0)
        << out;
    EXPECT_TRUE(replay_ownership_contains(
        out,
        "note: command 3 (show_field): the distortion field has no values "
        "until a parameterization runs (parameterize first)"))
        << out;
}

TEST(ReplaySilentAcceptance, a_membrane_that_fixes_every_vertex_is_refused) {
    const UserFolder f = user_folder();
    std::string out;
    // Without anchors: the bend's three commands are not in this session.
    std::ofstream(f.dir / "s.json") << json{{"format", "lapedit-session"},
                                            {"version", 1},
                                            {"mesh", {{"path", "m.off"}}},
                                            {"commands", {{{"type", "membrane"}, {"count", 202}}}}}
                                           .dump();
    EXPECT_EQ(replay_ownership_replay(
                  f.session() + " --screenshots none --out " + f.dir.string() + "/r", &out),
              1);
    EXPECT_TRUE(
        replay_ownership_contains(out, "command 0: membrane:") &&
        replay_ownership_contains(out, "\"count\" 202 fixes every one of the mesh's 202 vertices"))
        << out;
    EXPECT_FALSE(fs::exists(f.dir / "r"));
    std::ofstream(f.dir / "s.json") << json{{"format", "lapedit-session"},
                                            {"version", 1},
                                            {"mesh", {{"path", "m.off"}}},
                                            {"commands", {{{"type", "membrane"}, {"count", 201}}}}}
                                           .dump();
    EXPECT_EQ(replay_ownership_replay(
                  f.session() + " --screenshots none --out " + f.dir.string() + "/r", &out),
              0)
        << out;
}

// ---- the session corpus (the fuzzer's seeds) into folders that already hold files ----------

TEST(ReplayOwnership, every_test_session_leaves_the_files_in_its_folder_as_they_were) {
    const fs::path dir = fs::path(lapedit::test::temp_dir()) / "out";
    std::vector<std::string> sessions;
    for (const auto& e : fs::directory_iterator(lapedit::test::source_path("tests/sessions"))) {
        if (e.path().extension() == ".json")
            sessions.push_back(e.path().string());
    }
    ASSERT_GE(sessions.size(), 10u);
    std::string list;
    for (const std::string& s : sessions) {
        list += s + " ";
        const fs::path folder = dir / fs::path(s).stem();
        fs::create_directories(folder / (".replay-" + std::to_string(replay_ownership_dead_pid())));
        std::ofstream(folder / (".replay-" + std::to_string(replay_ownership_dead_pid())) /
                      "data.txt")
            << "x\n";
        std::ofstream(folder / "notes.txt") << "notes of " << s << "\n";
        std::ofstream(folder / ".bashrc") << "# mine\n";
    }
    auto before = replay_ownership_snapshot(dir);
    std::string out;
    ASSERT_EQ(replay_ownership_replay(list + "--screenshots none --out " + dir.string(), &out), 0)
        << out;
    expect_kept(before, dir);
    // A file of the user's under an output name: every session refuses, nothing changes.
    for (const std::string& s : sessions)
        std::ofstream(dir / fs::path(s).stem() / "report.json") << "{}\n";
    before = replay_ownership_snapshot(dir);
    EXPECT_EQ(replay_ownership_replay(list + "--screenshots none --out " + dir.string(), &out), 1);
    for (const std::string& s : sessions) {
        EXPECT_TRUE(replay_ownership_contains(
            out,
            (dir / fs::path(s).stem() / "report.json").string() + " changed since replay wrote it"))
            << s << "\n"
            << out;
    }
    EXPECT_EQ(replay_ownership_snapshot(dir), before);
}
