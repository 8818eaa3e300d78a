// `lapedit replay` as a person runs it (the binary), checked against the same session run
// in-process through the Editor, as the interactive editor runs it.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/edit/session.h"
#include "engine/geometry/io.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

int run(const std::string& command) {
    return std::system((command + " > /dev/null 2>&1").c_str());
}

const std::string kLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

}  // namespace

TEST(Replay, the_demo_session_replays_headlessly_to_the_editors_result) {
    const std::string dir = test::temp_dir();
    const std::string session_path = test::source_path("assets/sessions/demo.json");
    ASSERT_EQ(run("env -u DISPLAY " + kLapedit + " replay " + session_path + " --out " + dir), 0);
    const Mesh replayed = read_mesh(dir + "/final.off");

    const Session session = load_session(session_path);
    Editor editor(read_mesh(resolve_mesh_path(session, session_path)), session.settings);
    for (const Command& c : session.commands) {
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
}

TEST(Replay, a_bad_session_fails_and_writes_nothing) {
    const std::string dir = test::temp_dir();
    auto json =
        nlohmann::json::parse(std::ifstream(test::source_path("assets/sessions/demo.json")));
    json["mesh"]["path"] = test::source_path("assets/meshes/bar.off");
    json["commands"][3]["vertex"] = 5000;
    const std::string bad = dir + "/bad.json";
    std::ofstream(bad) << json.dump();
    EXPECT_NE(run(kLapedit + " replay " + bad + " --out " + dir + "/out"), 0);
    EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
    json["commands"][3]["vertex"] = 201;
    json["mesh"]["sha256"] = std::string(64, 'a');
    std::ofstream(bad) << json.dump();
    EXPECT_NE(run(kLapedit + " replay " + bad + " --out " + dir + "/out"), 0);
    EXPECT_EQ(run(kLapedit + " replay " + bad + " --force --out " + dir + "/out"), 0);
}
