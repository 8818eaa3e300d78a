// Sessions of millions of commands: packed commands keep exactly what the JSON said, and a
// replay of 10^6 commands stays within 10x the session file's size in memory.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/packed_commands.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

const std::string kSessionBudgetLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

//! Runs `lapedit args…` with stdout and stderr to /dev/null; returns its exit code and sets
//! `peak_kb` to its peak resident set size.
int run_lapedit(const std::vector<std::string>& args, long& peak_kb) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(kSessionBudgetLapedit.c_str()));
        for (const std::string& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        freopen("/dev/null", "w", stdout);
        freopen("/dev/null", "w", stderr);
        unsetenv("DISPLAY");
        execv(kSessionBudgetLapedit.c_str(), argv.data());
        _exit(127);
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    peak_kb = usage.ru_maxrss;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(PackedCommands, keep_every_value_of_every_command_exactly) {
    const std::vector<CommandJson> commands = {
        {{"type", "clear_roi"}},
        {{"type", "add_anchor"}, {"vertex", 7}, {"position", {0.1, -2.5e-300, 1e300}}},
        {{"type", "select"}, {"vertices", {0, 1, 2147483647}}, {"mode", "add"}},
        {{"type", "move_anchor"}, {"vertex", -1}, {"position", {1.0 / 3, 2.0, -0.0}}},
        {{"type", "screenshot"}, {"name", "caf\u00e9 \u2603.png"}, {"failed", "why"}},
        {{"type", "set_view"}, {"nested", {{"a", {1, {2, 3}}}, {"b", nullptr}, {"c", true}}}},
    };
    const PackedCommands packed(commands);
    ASSERT_EQ(packed.size(), commands.size());
    for (size_t i = 0; i < commands.size(); ++i) {
        EXPECT_EQ(packed[i], commands[i]) << i;
        // The same text: a session saved from packed commands is byte-identical.
        EXPECT_EQ(packed[i].dump(2), commands[i].dump(2)) << i;
    }
    // Doubles keep every bit (1/3 and -0.0 included).
    EXPECT_EQ(packed[3]["position"][0].get<double>(), 1.0 / 3);
    EXPECT_TRUE(std::signbit(packed[3]["position"][2].get<double>()));
    EXPECT_EQ(packed.to_vector(), commands);
    EXPECT_EQ(to_json_array(packed), json(commands));
    size_t n = 0;
    for (const CommandJson& c : packed)
        EXPECT_EQ(c, commands[n++]);
    EXPECT_EQ(n, commands.size());
    EXPECT_THROW(packed.at(commands.size()), std::out_of_range);
}

TEST(PackedCommands, a_loaded_session_holds_about_its_text_not_a_tree_per_command) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(1), dir + "/m.off");
    const size_t n = 100000;
    {
        std::ofstream f(dir + "/s.json");
        f << R"({"format":"lapedit-session","version":1,"mesh":{"path":"m.off"},"commands":[)";
        for (size_t i = 0; i < n; ++i)
            f << (i ? "," : "") << R"({"type":"clear_roi"})";
        f << "]}";
    }
    const Session s = load_session(dir + "/s.json");
    ASSERT_EQ(s.commands.size(), n);
    EXPECT_EQ(s.commands[n - 1], json({{"type", "clear_roi"}}));
    // 21 bytes of text a command, far less than a JSON tree per command would take.
    EXPECT_LT(s.commands.bytes(), 40 * n);
}

TEST(PackedCommands, the_commands_key_twice_is_refused) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(1), dir + "/m.off");
    std::ofstream(dir + "/s.json")
        << R"({"format":"lapedit-session","version":1,"mesh":{"path":"m.off"},)"
        << R"("commands":[{"type":"clear_roi"}],"commands":[]})";
    try {
        load_session(dir + "/s.json");
        FAIL() << "no error";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find("\"commands\" appears twice"), std::string::npos)
            << e.what();
    }
}

TEST(SessionBudget, a_million_commands_replay_within_ten_times_their_size_on_disk) {
    const std::string dir = test::temp_dir();
    write_mesh(icosphere(2), dir + "/m.off");
    const size_t n = 1000000;
    const std::string path = dir + "/million.json";
    {
        std::ofstream f(path);
        f << R"({"format":"lapedit-session","version":1,"mesh":{"path":"m.off"},"commands":[)";
        for (size_t i = 0; i < n; ++i)
            f << (i ? "," : "") << R"({"type":"clear_roi"})";
        f << "]}";
    }
    const auto file_kb = static_cast<long>(std::filesystem::file_size(path) / 1024);
    long peak_kb = 0;
    ASSERT_EQ(
        run_lapedit({"replay", path, "--out", dir + "/out", "--screenshots", "none"}, peak_kb), 0);
    EXPECT_LT(peak_kb, 10 * file_kb)
        << "peak " << peak_kb << " KiB for a " << file_kb << " KiB session";
    // The report still times every command.
    std::ifstream report(dir + "/out/report.json");
    const json r = json::parse(report);
    ASSERT_EQ(r["commands"].size(), n);
    EXPECT_EQ(r["commands"][n - 1]["index"], n - 1);
    EXPECT_EQ(r["commands"][0]["type"], "clear_roi");
    EXPECT_FALSE(std::filesystem::exists(dir + "/out/.report-commands"));
}
