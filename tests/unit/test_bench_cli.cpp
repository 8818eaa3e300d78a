// `lapedit bench --quick`: the smoke test of the benchmark (26K armadillo only). It checks that
// the JSON is well formed and complete and that every figure is a finite number, never the
// timings themselves (no timed tests: docs/testing.md).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "engine/edit/editing_methods.h"
#include "tests/unit/support.h"

namespace {

const std::string kLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

#if defined(__SANITIZE_ADDRESS__)
// ASan slows every step down: two frames per method on libcgal-demo's elephant (2,775 vertices)
// still run every part of the bench and produce every figure.
constexpr int kFrames = 2;
constexpr const char* kBenchMesh = "elephant.off";
constexpr int kBenchVertices = 2775;
#else
constexpr int kFrames = 20;                          // what --quick runs
constexpr const char* kBenchMesh = "armadillo.off";  // the bench's own
constexpr int kBenchVertices = 26002;
#endif

}  // namespace

TEST(BenchCli, quick_run_writes_complete_json_with_finite_ratios_and_a_plot) {
    // Fail clearly if the mesh is missing (the bench reads the armadillo by its built-in path).
    const std::string mesh = lapedit::test::cgal_mesh_path(kBenchMesh);
    const std::string dir = lapedit::test::temp_dir();
    const std::string json_path = dir + "/bench.json", png = dir + "/bench.png";
    const std::string mesh_option =
        std::string(kBenchMesh) == "armadillo.off" ? std::string() : " --mesh " + mesh;
    const std::string command = kLapedit + " bench --quick --frames " + std::to_string(kFrames) +
                                mesh_option + " --json=" + json_path + " --plot " + png + " > " +
                                dir + "/table.md 2> " + dir + "/log.txt";
    ASSERT_EQ(std::system(command.c_str()), 0) << "see " << dir << "/log.txt";

    std::ifstream in(json_path);
    ASSERT_TRUE(in) << json_path;
    const nlohmann::json j = nlohmann::json::parse(in);  // throws (fails) if malformed
    ASSERT_GT(j.at("machine").at("read_bandwidth_GBps").get<double>(), 0.0);
    EXPECT_EQ(j.at("frames").get<int>(), kFrames);
    ASSERT_EQ(j.at("sizes").size(), 1u);
    const nlohmann::json& size = j.at("sizes")[0];
    EXPECT_EQ(size.at("label"), "26K");
    EXPECT_EQ(size.at("vertices"), kBenchVertices);
    // Every method a person can pick without a region of interest is benchmarked, by the
    // method table's name: a method added to the table needs no change in the bench.
    for (const lapedit::MethodFamily& family : lapedit::method_families()) {
        for (const bool hard : {false, true}) {
            lapedit::DeformSettings settings;
            settings.method = family.family;
            settings.hard = hard;
            const char* name = lapedit::to_string(lapedit::resolve_editing_method(settings, false));
            EXPECT_TRUE(size.contains(name)) << name << " is not benchmarked";
            // And driven through the Editor (bench_editor_path.h): its rows beside the kernels'.
            const nlohmann::json& path = size.at("editor_path").at(name);
            EXPECT_GT(path.at("first_anchor_s").get<double>(), 0.0) << name;
            EXPECT_GT(path.at("handle_drag").at("previews_per_second").get<double>(), 0.0) << name;
            EXPECT_GT(path.at("group_drag").at("commit_s").get<double>(), 0.0) << name;
        }
    }
    for (const char* method : {"least_squares", "hard", "bilaplacian"}) {
        // The basis frames are the same solution as the sweep (docs/performance.md).
        EXPECT_LE(size.at(method).at("basis_vs_solve_relative_difference").get<double>(), 1e-10)
            << method;
    }
    const nlohmann::json& normals = size.at("vertex_normals");
    for (const char* figure :
         {"precompute_s", "serial_pass_s", "gather_1_thread_s", "gather_2_threads_s"}) {
        EXPECT_GT(normals.at(figure).get<double>(), 0.0) << figure;
    }
    // The UI frame is measured at the largest size when the build has the editor and an EGL
    // context opens; else "skipped" says why, and it is the only part skipped.
    const nlohmann::json& ui = size.at("ui_frame");
    const auto& skipped = size.at("skipped");
    if (ui.is_null()) {
        ASSERT_EQ(skipped.size(), 1u);
        EXPECT_EQ(skipped[0].get<std::string>().rfind("UI frame: ", 0), 0u) << skipped[0];
    } else {
        EXPECT_TRUE(skipped.empty()) << skipped;
        EXPECT_EQ(ui.at("idle_frames"), 20);
        EXPECT_GT(ui.at("preparing_frames").get<int>(), 0);
    }
    const bool cgal = j.at("cgal_available").get<bool>();
    const auto& targets = j.at("targets");
    // 17 kernel and session targets (18 with the UI frame), then the editor path's: per linear
    // method its two previews and its anchor additions, least squares' first anchor, ARAP's
    // additions and its move.
    ASSERT_EQ(targets.size(), (ui.is_null() ? 17u : 18u) + 3u * 3u + 1u + 2u);
    if (cgal) {
        // The ARAP assembly's reference: CGAL's weights and matrix, apart from its preprocess.
        const nlohmann::json& arap = size.at("arap");
        EXPECT_GT(arap.at("cgal_assembly_s").get<double>(), 0.0);
    }
    std::set<std::string> names;
    for (const auto& t : targets) {
        const std::string name = t.at("name");
        names.insert(name);
        EXPECT_EQ(t.at("size"), "26K") << name;
        EXPECT_GT(t.at("target").get<double>(), 0.0) << name;
        const std::string unit = t.at("unit");
        EXPECT_TRUE(unit == "ratio" || unit == "GB") << name;
        if (t.at("value").is_null()) {
            // Only the CGAL ratios may be missing, and only in a build without CGAL.
            EXPECT_FALSE(cgal) << name;
            EXPECT_NE(name.find("CGAL"), std::string::npos) << name;
            EXPECT_FALSE(t.at("met").get<bool>()) << name;
            continue;
        }
        const double value = t.at("value");
        EXPECT_TRUE(std::isfinite(value) && value > 0) << name << " = " << value;
        EXPECT_EQ(t.at("met").get<bool>(), value <= t.at("target").get<double>()) << name;
    }
    EXPECT_EQ(names.size(), targets.size()) << "one entry per target";
    EXPECT_EQ(names.count("ARAP handle drag preview through the editor vs the kernel iteration "
                          "(local + global + normals)"),
              1u);

    std::ifstream image(png, std::ios::binary);
    char signature[8] = {};
    image.read(signature, 8);
    EXPECT_EQ(std::string(signature + 1, 3), "PNG");
}

TEST(BenchCli, refuses_sizes_and_frames_out_of_range_naming_the_option) {
    const std::string dir = lapedit::test::temp_dir();
    struct Case {
        std::string arguments, expected;
    };
    for (const Case& c :
         {Case{"--sizes 5", "--sizes takes a whole number from 1 to 4, not '5'"},
          Case{"--sizes 0", "--sizes takes a whole number from 1 to 4, not '0'"},
          Case{"--sizes 3x", "not '3x'"}, Case{"--sizes 99999999999", "not '99999999999'"},
          Case{"--frames 0", "--frames takes a whole number from 1"},
          Case{"--frames", "--frames needs a value"}}) {
        const std::string log = dir + "/log.txt";
        const std::string command = kLapedit + " bench " + c.arguments + " > /dev/null 2> " + log;
        const int status = std::system(command.c_str());
        ASSERT_TRUE(WIFEXITED(status)) << c.arguments;
        EXPECT_EQ(WEXITSTATUS(status), 2) << c.arguments;
        std::ifstream in(log);
        const std::string text((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
        EXPECT_NE(text.find(c.expected), std::string::npos) << c.arguments << ": " << text;
    }
}
