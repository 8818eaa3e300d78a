// `lapedit bench --quick`: the smoke test of the benchmark (26K armadillo only). It checks that
// the JSON is well formed and complete and that every figure is a finite number, never the
// timings themselves (no timed tests: docs/testing.md).
#include <cmath>
#include <cstdlib>
#include <filesystem>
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

// The bytes of a file; empty if it cannot be read.
std::string bench_cli_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `lapedit bench <arguments>` with stdout and stderr to `log`; its exit status (-1 if it did not
// exit).
int bench_cli_run(const std::string& arguments, const std::string& log) {
    const int status =
        std::system((kLapedit + " bench " + arguments + " > " + log + " 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Writes `contents` to `path`; returns `path`.
std::string bench_cli_write(const std::string& path, const std::string& contents) {
    std::ofstream(path, std::ios::binary) << contents;
    return path;
}

// An earlier run's JSON (3 sizes), kept in docs/.
nlohmann::json bench_cli_saved_run() {
    return nlohmann::json::parse(
        bench_cli_bytes(lapedit::test::source_path("docs/bench-2026-12-24.json")));
}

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

    // The plot drawn again from the run's JSON, measuring nothing, is the same image.
    const std::string redrawn = dir + "/redrawn.png";
    ASSERT_EQ(bench_cli_run("--plot-from " + json_path + " --plot " + redrawn, dir + "/redraw.txt"),
              0)
        << bench_cli_bytes(dir + "/redraw.txt");
    EXPECT_EQ(bench_cli_bytes(redrawn), bench_cli_bytes(png)) << redrawn << " differs from " << png;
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
          Case{"--frames", "--frames needs a value"},
          Case{"--plot-from", "--plot-from needs a value"},
          Case{"--plot-from run.json", "--plot-from measures nothing"},
          Case{"--plot-from run.json --plot out.png --sizes 2", "--plot-from measures nothing"}}) {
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

TEST(BenchCli, plot_from_redraws_an_earlier_run_leaving_out_what_it_has_no_figures_for) {
    const std::string dir = lapedit::test::temp_dir();
    const std::string saved = lapedit::test::source_path("docs/bench-2026-12-24.json");
    const std::string whole = dir + "/whole.png", log = dir + "/log.txt";
    ASSERT_EQ(bench_cli_run("--plot-from " + saved + " --plot " + whole, log), 0)
        << bench_cli_bytes(log);
    EXPECT_EQ(bench_cli_bytes(whole).rfind("\x89PNG", 0), 0u);

    // A run from before the editor path: its series are left out, the kernels' drawn as before.
    nlohmann::json older = bench_cli_saved_run();
    for (nlohmann::json& size : older.at("sizes"))
        ASSERT_EQ(size.erase("editor_path"), 1u);
    const std::string older_json = bench_cli_write(dir + "/older.json", older.dump(2)),
                      older_png = dir + "/older.png";
    ASSERT_EQ(bench_cli_run("--plot-from " + older_json + " --plot " + older_png, log), 0)
        << bench_cli_bytes(log);
    EXPECT_EQ(bench_cli_bytes(older_png).rfind("\x89PNG", 0), 0u);
    EXPECT_NE(bench_cli_bytes(older_png), bench_cli_bytes(whole)) << "the editor rows are drawn";

    // A figure the run wrote as null (unmeasured) leaves that point out.
    nlohmann::json unmeasured = bench_cli_saved_run();
    unmeasured["sizes"][0]["least_squares"]["frame_buffer_s"] = nullptr;
    const std::string unmeasured_json =
        bench_cli_write(dir + "/unmeasured.json", unmeasured.dump(2));
    ASSERT_EQ(bench_cli_run("--plot-from " + unmeasured_json + " --plot " + dir + "/u.png", log), 0)
        << bench_cli_bytes(log);
    EXPECT_NE(bench_cli_bytes(dir + "/u.png"), bench_cli_bytes(whole));
}

TEST(BenchCli, plot_from_refuses_a_broken_run_naming_the_field_and_writes_no_image) {
    const std::string dir = lapedit::test::temp_dir();
    // A sentinel number the dump writes as is, replaced in the text by what JSON cannot hold.
    const auto with_text = [](nlohmann::json j, const nlohmann::json::json_pointer& at,
                              const std::string& text) {
        j[at] = 12345.678;
        std::string s = j.dump(2);
        const std::size_t p = s.find("12345.678");
        return s.replace(p, 9, text);
    };
    const nlohmann::json run = bench_cli_saved_run();
    const std::string text = run.dump(2);
    const std::string cut_after = "\"frame_basis_product_s\": ";
    nlohmann::json a_string = run, missing = run, vertices = run, bandwidth = run;
    a_string["sizes"][1]["arap"]["local_step_s"] = "fast";
    missing["sizes"][1]["least_squares"].erase("limit_12_byte_s");
    vertices["sizes"][0]["vertices"] = "many";
    bandwidth["machine"].erase("read_bandwidth_GBps");
    using Pointer = nlohmann::json::json_pointer;
    struct Case {
        std::string name, contents, expected;
    } cases[] = {
        {"truncated", text.substr(0, text.find(cut_after) + cut_after.size()),
         "(in \"sizes[0].bilaplacian.frame_basis_product_s\")"},
        {"a string", a_string.dump(2),
         "\"sizes[1].arap.local_step_s\" must be a number (null: not measured), got \"fast\""},
        {"NaN", with_text(run, Pointer("/sizes/2/least_squares/frame_buffer_s"), "NaN"),
         "(in \"sizes[2].least_squares.frame_buffer_s\")"},
        {"overflow",
         with_text(run, Pointer("/sizes/0/editor_path/hard/handle_drag/preview_median_s"), "1e999"),
         "(in \"sizes[0].editor_path.hard.handle_drag.preview_median_s\")"},
        {"missing", missing.dump(2), "\"sizes[1].least_squares.limit_12_byte_s\" is missing"},
        {"vertices", vertices.dump(2), "\"sizes[0].vertices\" must be an integer"},
        {"bandwidth", bandwidth.dump(2), "\"machine.read_bandwidth_GBps\" is missing"},
        {"not JSON", "PNG", "not valid JSON"},
    };
    for (const Case& c : cases) {
        const std::string input = bench_cli_write(dir + "/run.json", c.contents);
        const std::string png = dir + "/out.png", log = dir + "/log.txt";
        EXPECT_EQ(bench_cli_run("--plot-from " + input + " --plot " + png, log), 2) << c.name;
        const std::string said = bench_cli_bytes(log);
        EXPECT_NE(said.find("lapedit bench"), std::string::npos) << c.name << ": " << said;
        EXPECT_NE(said.find(input), std::string::npos) << c.name << ": " << said;
        EXPECT_NE(said.find(c.expected), std::string::npos) << c.name << ": " << said;
        EXPECT_FALSE(std::filesystem::exists(png)) << c.name;
    }
    // A file that is not there, and the output named as the input (left as it was).
    EXPECT_EQ(bench_cli_run("--plot-from " + dir + "/none.json --plot " + dir + "/out.png",
                            dir + "/log.txt"),
              2);
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.png"));
    const std::string input = bench_cli_write(dir + "/same.json", text);
    EXPECT_EQ(bench_cli_run("--plot-from " + input + " --plot " + input, dir + "/log.txt"), 2);
    EXPECT_NE(bench_cli_bytes(dir + "/log.txt").find("is the run's JSON"), std::string::npos)
        << bench_cli_bytes(dir + "/log.txt");
    EXPECT_EQ(bench_cli_bytes(input), text);
}

TEST(BenchCli, usage_lists_plot_from) {
    const std::string dir = lapedit::test::temp_dir();
    ASSERT_EQ(bench_cli_run("--help", dir + "/usage.txt"), 0);
    const std::string usage = bench_cli_bytes(dir + "/usage.txt");
    EXPECT_NE(usage.find("lapedit bench --plot-from RUN.json --plot FILE.png"), std::string::npos)
        << usage;
    EXPECT_NE(usage.find("is left out"), std::string::npos) << usage;
}
