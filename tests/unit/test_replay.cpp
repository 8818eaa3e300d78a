// `lapedit replay` as a person runs it (the binary), checked against the same session run
// in-process through the Editor, as the interactive editor runs it.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/io/io.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

int replay_run(const std::string& command) {
    return std::system((command + " > /dev/null 2>&1").c_str());
}

const std::string kReplayLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

}  // namespace

TEST(Replay, the_demo_session_replays_headlessly_to_the_editors_result) {
    const std::string dir = test::temp_dir();
    const std::string session_path = test::source_path("assets/sessions/demo.json");
    ASSERT_EQ(replay_run("env -u DISPLAY " + kReplayLapedit + " replay " + session_path +
                         " --out " + dir),
              0);
    const Mesh replayed = read_mesh(dir + "/final.off");

    const Session session = load_session(session_path);
    Editor editor(read_mesh(resolve_mesh_path(session, session_path)), session.settings);
    for (const CommandJson& c : session.commands) {
        editor.execute(c);
        editor.poll();  // interactive: no waiting between commands
    }
    editor.finish();
    const double diagonal = replayed.bounding_box_diagonal();
    EXPECT_LT((replayed.positions() - editor.display_positions()).cwiseAbs().maxCoeff(),
              1e-12 * diagonal);
    EXPECT_GT((replayed.positions() - editor.rest().positions()).norm(), 0.1) << "nothing moved";
    std::ifstream report(dir + "/report.json");
    const auto json = nlohmann::json::parse(report);
    EXPECT_EQ(json["commands"].size(), session.commands.size());
    EXPECT_TRUE(std::filesystem::exists(dir + "/field.txt"));
    // What answered each solve: the commands' counts add up to the report's, and the first
    // solve prepared its structure.
    int solves = 0;
    std::string first_structure;
    for (const auto& entry : json["commands"]) {
        if (!entry.contains("solve_path"))
            continue;
        for (const auto& [path, count] : entry["solve_path"].items())
            solves += count.get<int>();
        if (first_structure.empty())
            first_structure = entry["structure_path"].begin().key();
    }
    int total = 0;
    for (const auto& [path, count] : json["solve_paths"]["commits"].items())
        total += count.get<int>();
    EXPECT_GT(solves, 0);
    EXPECT_EQ(solves, total);
    EXPECT_EQ(first_structure, "prepared");
}

TEST(Replay, a_bad_session_fails_and_writes_nothing) {
    const std::string dir = test::temp_dir();
    auto json =
        nlohmann::json::parse(std::ifstream(test::source_path("assets/sessions/demo.json")));
    json["mesh"]["path"] = test::source_path("assets/meshes/bar.off");
    json["commands"][3]["vertex"] = 5000;
    const std::string bad = dir + "/bad.json";
    std::ofstream(bad) << json.dump();
    EXPECT_NE(replay_run(kReplayLapedit + " replay " + bad + " --out " + dir + "/out"), 0);
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
    json["commands"][3]["vertex"] = 201;
    json["mesh"]["sha256"] = std::string(64, 'a');
    std::ofstream(bad) << json.dump();
    EXPECT_NE(replay_run(kReplayLapedit + " replay " + bad + " --out " + dir + "/out"), 0);
    EXPECT_EQ(replay_run(kReplayLapedit + " replay " + bad + " --force --out " + dir + "/out"), 0);
}

TEST(Replay, a_recorded_failure_replays_and_an_unrecorded_one_fails_naming_the_command) {
    // A session whose solve fails: bi-Laplacian, a handle and a fixed anchor, an ROI with neither.
    const std::string dir = test::temp_dir();
    nlohmann::json session = {
        {"format", "lapedit-session"},
        {"version", 1},
        {"mesh", {{"path", test::source_path("assets/meshes/bar.off")}}},
        {"commands",
         {{{"type", "set_method"}, {"method", "bilaplacian"}},
          {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
          {{"type", "add_anchor"}, {"vertex", 201}, {"kind", "handle"}},
          {{"type", "move_anchor"}, {"vertex", 201}, {"position", {0.5, 0.2, 3.9}}},
          {{"type", "roi_set"}, {"vertices", {90, 91, 92, 93}}}}}};
    const std::string path = dir + "/s.json";
    std::ofstream(path) << session.dump();
    const std::string replay = "env -u DISPLAY " + kReplayLapedit + " replay " + path +
                               " --screenshots none --out " + dir + "/out";
    const std::string log = dir + "/log.txt";
    EXPECT_NE(std::system((replay + " > " + log + " 2>&1").c_str()), 0);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("command 4 (roi_set)"), std::string::npos) << text;
    EXPECT_NE(text.find("outside the region of interest"), std::string::npos) << text;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));

    session["commands"][4]["failed"] = "bilaplacian: the handle is outside the region of interest";
    std::ofstream(path) << session.dump();
    ASSERT_EQ(replay_run(replay), 0);
    // The state is the one before the failed solve: the move's.
    session["commands"].erase(4);
    std::ofstream(dir + "/before.json") << session.dump();
    ASSERT_EQ(replay_run("env -u DISPLAY " + kReplayLapedit + " replay " + dir +
                         "/before.json --screenshots none --out " + dir + "/before"),
              0);
    EXPECT_EQ(read_mesh(dir + "/out/final.off").positions(),
              read_mesh(dir + "/before/final.off").positions());
}

TEST(Replay, refuses_a_membrane_over_one_anchor_naming_the_command) {
    // The engine's rule, as the editor and lap apply it (test_editor, test_lap_cli).
    const std::string dir = test::temp_dir();
    nlohmann::json session = {
        {"format", "lapedit-session"},
        {"version", 1},
        {"mesh", {{"path", test::source_path("assets/meshes/bar.off")}}},
        {"commands",
         {{{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}}, {{"type", "membrane"}}}}};
    const std::string path = dir + "/s.json";
    std::ofstream(path) << session.dump();
    const std::string log = dir + "/log.txt";
    EXPECT_NE(std::system(("env -u DISPLAY " + kReplayLapedit + " replay " + path +
                           " --screenshots none --out " + dir + "/out > " + log + " 2>&1")
                              .c_str()),
              0);
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("command 1: membrane: only one fixed vertex (vertex 3)"), std::string::npos)
        << text;
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}
