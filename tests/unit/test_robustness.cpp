// Hostile input (docs/robustness.md, "Cases tried"): deeply nested JSON, integers beyond 32 and
// 64 bits, numbers beyond a double, special files as inputs and outputs, outputs that must appear
// all together or not at all, batches whose session names could escape --out, crafted STL.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/edit/commands.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

bool robustness_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

template <class F>
std::string robustness_error_of(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "no error";
}

std::string robustness_read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A valid session on assets/meshes/bar.off with these commands.
json robustness_session_json(const json& commands) {
    return {{"format", "lapedit-session"},
            {"version", 1},
            {"mesh", {{"path", test::source_path("assets/meshes/bar.off")}}},
            {"commands", commands}};
}

const std::string kRobustnessLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";

int robustness_run(const std::string& command, std::string* output = nullptr) {
    // One log per test: ctest runs this program's tests in parallel processes.
    const std::string log = std::string(LAPEDIT_TEST_TMP) + "/robustness-run-" +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                            ".log";
    const int code = std::system((command + " > " + log + " 2>&1").c_str());
    if (output)
        *output = robustness_read_text(log);
    return code;
}

}  // namespace

// ---- item 2: nesting depth ----------------------------------------------------------------

TEST(Robustness, deeply_nested_json_is_refused_before_it_is_built) {
    // 60,000 nested objects as an unknown argument crashed replay (the copy of each command
    // recursed per level); 1,000,000 nested arrays too.
    std::string deep = R"({"format": "lapedit-session", "version": 1, "mesh": {"path": "m.off"},
        "commands": [{"type": "clear_anchors", "junk": )";
    for (int i = 0; i < 60000; ++i)
        deep += "{\"a\":";
    deep += "1";
    deep += std::string(60000, '}');
    deep += "}]}";
    const std::string path = test::write_temp_file("deep.json", deep);
    const std::string error = robustness_error_of([&] { load_session(path); });
    EXPECT_TRUE(robustness_contains(error, "deep.json")) << error;
    EXPECT_TRUE(robustness_contains(error, "more than 64 deep")) << error;

    const std::string arrays = std::string(1000000, '[') + std::string(1000000, ']');
    EXPECT_TRUE(robustness_contains(
        robustness_error_of([&] { parse_json_bounded(arrays, "t", "arrays"); }), "deep"));
    // Brackets inside strings are text, not nesting.
    EXPECT_EQ(json_nesting_depth(R"({"a": "[[[[[[[[{{{{\"[[[["})", 100), 1);
    EXPECT_NO_THROW(parse_json_bounded(R"({"a": [[[1]]], "b": "[[[[[[["})", "t", "x", 4));
    EXPECT_THROW(parse_json_bounded(R"({"a": [[[[1]]]]})", "t", "x", 4), IOException);
}

// ---- item 6: integers range-checked before narrowing --------------------------------------

TEST(Robustness, json_integers_are_range_checked_before_narrowing) {
    EXPECT_EQ(json_integer(json(5), "n", 0, 10), 5);
    EXPECT_EQ(json_int(json(-7), "n", -10, 10), -7);
    for (const json& bad : {json(4294967296LL), json(-2147483649LL), json(11), json(1.5), json("3"),
                            json(true), json(18446744073709551615ULL)}) {
        const std::string e = robustness_error_of([&] { json_int(bad, "mesh.vertices", 0, 10); });
        EXPECT_TRUE(robustness_contains(e, "\"mesh.vertices\" must be an integer in [0, 10], got"))
            << e;
    }
    EXPECT_EQ(json_integer(json(9223372036854775807LL), "n", 0, INT64_MAX), INT64_MAX);
    EXPECT_THROW(json_integer(json(9223372036854775808ULL), "n", 0, INT64_MAX),
                 InvalidInputException);
}

TEST(Robustness, a_vertex_beyond_32_bits_is_not_vertex_0) {
    const Mesh mesh = bar(4);
    Document doc;
    for (const json& vertex : {json(4294967296LL), json(-2147483649LL)}) {
        const std::string e = robustness_error_of([&] {
            apply_command(mesh, {{"type", "add_anchor"}, {"vertex", vertex}, {"kind", "fixed"}},
                          doc);
        });
        EXPECT_TRUE(robustness_contains(e, "add_anchor")) << e;
        EXPECT_TRUE(robustness_contains(e, "\"vertex\" must be an integer in")) << e;
    }
    EXPECT_TRUE(doc.anchors.empty());
    const std::string e = robustness_error_of([&] {
        apply_command(mesh, {{"type", "roi_paint"}, {"vertices", {1, 4294967298LL}}}, doc);
    });
    EXPECT_TRUE(robustness_contains(e, "\"vertices\" must be an integer in")) << e;
}

TEST(Robustness, session_version_and_mesh_counts_beyond_32_bits_are_refused) {
    json s = robustness_session_json(json::array());
    s["version"] = 4294967297LL;  // read as 1 before
    EXPECT_TRUE(robustness_contains(robustness_error_of([&] { session_from_json(s); }),
                                    "\"version\" must be an integer"));
    s["version"] = 1;
    s["mesh"]["vertices"] = (1LL << 32) + 202;  // matched a 202-vertex mesh before
    EXPECT_TRUE(robustness_contains(robustness_error_of([&] { session_from_json(s); }),
                                    "\"mesh.vertices\""));
    s["mesh"]["vertices"] = 202;
    s["mesh"]["faces"] = -2147483649LL;
    EXPECT_TRUE(
        robustness_contains(robustness_error_of([&] { session_from_json(s); }), "\"mesh.faces\""));
    s["mesh"]["faces"] = 400;
    EXPECT_EQ(session_from_json(s).mesh.vertices, 202);
}

TEST(Robustness, obj_face_indices_beyond_32_bits_are_refused) {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967299\n";
    const std::string e = robustness_error_of([&] { io_detail::parse_obj(obj, "big.obj"); });
    EXPECT_TRUE(robustness_contains(e, "big.obj:4")) << e;
    EXPECT_TRUE(robustness_contains(e, "\"4294967299\" is not a vertex index")) << e;
    EXPECT_THROW(io_detail::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "z.obj"),
                 IOException);
    EXPECT_EQ(io_detail::parse_obj(
                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1 -2/2 3/2\n", "ok.obj")
                  .num_faces(),
              1);
}

// ---- item 12: numbers beyond a double -----------------------------------------------------

TEST(Robustness, numbers_beyond_a_double_are_a_named_error_and_the_batch_goes_on) {
    const std::string dir = test::temp_dir();
    const std::string huge = dir + "/huge.json", digits = dir + "/digits.json",
                      good = dir + "/good.json";
    const json ok =
        robustness_session_json({{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}}});
    std::string text = ok.dump();
    std::ofstream(good) << text;
    std::string bad = text;
    bad.replace(bad.find("\"vertex\":0"), 10, "\"vertex\":1e999");
    std::ofstream(huge) << bad;
    bad = text;
    bad.replace(bad.find("\"vertex\":0"), 10, "\"vertex\":" + std::string(400, '7'));
    std::ofstream(digits) << bad;
    for (const std::string& path : {huge, digits}) {
        const std::string e = robustness_error_of([&] { load_session(path); });
        EXPECT_TRUE(robustness_contains(e, "load_session: " + path)) << e;
    }
    std::string output;
    EXPECT_EQ(robustness_run("env -u DISPLAY " + kRobustnessLapedit + " replay " + huge + " " +
                                 digits + " " + good + " --screenshots none --out " + dir + "/out",
                             &output),
              1 << 8);
    EXPECT_TRUE(robustness_contains(output, huge + ": load_session")) << output;
    EXPECT_TRUE(robustness_contains(output, digits + ": load_session")) << output;
    EXPECT_TRUE(fs::exists(dir + "/out/good/final.off")) << output;
}

// ---- item 11: inputs are regular files of bounded size ------------------------------------

TEST(Robustness, inputs_must_be_regular_files) {
    const std::string dir = test::temp_dir();
    const std::string fifo = dir + "/mesh.off";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // Opened with O_NONBLOCK and refused after fstat: a FIFO with no writer does not block.
    std::string e = robustness_error_of([&] { read_mesh(fifo); });
    EXPECT_TRUE(robustness_contains(e, "is a FIFO, not a regular file")) << e;
    e = robustness_error_of([&] { load_session(fifo); });
    EXPECT_TRUE(robustness_contains(e, "load_session") && robustness_contains(e, "a FIFO")) << e;
    e = robustness_error_of([&] { read_vertex_function(fifo, 3, std::nullopt); });
    EXPECT_TRUE(robustness_contains(e, "a FIFO")) << e;
    e = robustness_error_of([&] { read_mesh("/dev/zero.off"); });  // no such file: the open fails
    EXPECT_TRUE(robustness_contains(e, "cannot open")) << e;
    fs::create_directory(dir + "/folder.off");
    e = robustness_error_of([&] { read_mesh(dir + "/folder.off"); });
    EXPECT_TRUE(robustness_contains(e, "is a directory")) << e;
    // A character device behind a mesh-looking name (a symbolic link to /dev/zero).
    fs::create_symlink("/dev/zero", dir + "/zero.off");
    e = robustness_error_of([&] { read_mesh(dir + "/zero.off"); });
    EXPECT_TRUE(robustness_contains(e, "is a character device, not a regular file")) << e;
    e = robustness_error_of([&] { load_session("/dev/urandom"); });
    EXPECT_TRUE(robustness_contains(e, "a character device")) << e;
}

TEST(Robustness, inputs_larger_than_the_limit_are_refused_unless_it_is_raised) {
    const std::string path = test::source_path("assets/meshes/bar.off");
    const auto size = fs::file_size(path);
    const std::string e = robustness_error_of([&] { read_mesh(path, size - 1); });
    EXPECT_TRUE(robustness_contains(e, "more than the limit of " + std::to_string(size - 1))) << e;
    EXPECT_EQ(read_mesh(path, size).num_vertices(), read_mesh(path).num_vertices());
    // lap's flag raises (or lowers) it.
    const auto r = test::lap_cli(
        {path, "-batch", "-max_input_mb", "1", "-curvature", test::temp_dir() + "/h.txt"});
    EXPECT_EQ(r.code, 0) << r.err;
}

// ---- item 4: outputs never replace special files ------------------------------------------

TEST(Robustness, outputs_refuse_devices_fifos_and_folders_and_write_through_links) {
    const std::string dir = test::temp_dir();
    const std::string fifo = dir + "/h.txt";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string e = robustness_error_of([&] { write_file_atomically(fifo, "x\n"); });
    EXPECT_TRUE(robustness_contains(e, "it is a FIFO, and outputs are regular files only")) << e;
    struct stat st;
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";

    // A link to a character device (as `-curvature /dev/null` would be) stays a device.
    const std::string null_link = dir + "/null.txt";
    fs::create_symlink("/dev/null", null_link);
    const Mesh mesh = bar(4);
    const auto r = test::lap_cli(
        {test::source_path("assets/meshes/bar.off"), "-batch", "-curvature", null_link});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(robustness_contains(r.err, "character device")) << r.err;
    EXPECT_TRUE(fs::is_symlink(null_link));
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));

    fs::create_directory(dir + "/folder.off");
    e = robustness_error_of([&] { write_mesh(mesh, dir + "/folder.off"); });
    EXPECT_TRUE(robustness_contains(e, "it is a directory")) << e;

    // A link to a regular file is written through: the file changes, the link stays.
    std::ofstream(dir + "/real.txt") << "old\n";
    fs::create_symlink("real.txt", dir + "/link.txt");
    write_file_atomically(dir + "/link.txt", "new\n");
    EXPECT_TRUE(fs::is_symlink(dir + "/link.txt"));
    EXPECT_EQ(robustness_read_text(dir + "/real.txt"), "new\n");
    fs::create_symlink("missing.txt", dir + "/dangling.txt");
    e = robustness_error_of([&] { write_file_atomically(dir + "/dangling.txt", "x"); });
    EXPECT_TRUE(robustness_contains(e, "symbolic link to nothing")) << e;
    EXPECT_FALSE(fs::exists(dir + "/missing.txt"));
}

// ---- item 8: all outputs or none ----------------------------------------------------------

TEST(Robustness, staged_writes_appear_together_or_not_at_all) {
    const std::string dir = test::temp_dir();
    std::ofstream(dir + "/a.txt") << "old a\n";
    {
        StagedWrites staged;
        write_file_atomically(dir + "/a.txt", "new a\n");
        write_file_atomically(dir + "/b.txt", "new b\n");
        EXPECT_EQ(robustness_read_text(dir + "/a.txt"), "old a\n");
        EXPECT_FALSE(fs::exists(dir + "/b.txt"));
        // destroyed without commit: nothing changes, no temporary is left
    }
    EXPECT_EQ(robustness_read_text(dir + "/a.txt"), "old a\n");
    EXPECT_FALSE(fs::exists(dir + "/b.txt"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    {
        StagedWrites staged;
        write_file_atomically(dir + "/a.txt", "new a\n");
        write_file_atomically(dir + "/b.txt", "new b\n");
        staged.commit();
    }
    EXPECT_EQ(robustness_read_text(dir + "/a.txt"), "new a\n");
    EXPECT_EQ(robustness_read_text(dir + "/b.txt"), "new b\n");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
}

TEST(Robustness, a_failed_lap_run_writes_no_file) {
    // -output_mesh fails (a folder is in the way) after -curvature and -parameterize were
    // computed: none of the three may be written.
    const std::string dir = test::temp_dir();
    fs::create_directory(dir + "/out.off");
    const auto r = test::lap_cli({test::source_path("assets/meshes/grid.off"), "-batch",
                                  "-curvature", dir + "/h.txt", "-parameterize", dir + "/uv.txt",
                                  "-param_method", "harmonic", "-output_mesh", dir + "/out.off"});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(robustness_contains(r.err, "out.off")) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/h.txt"));
    EXPECT_FALSE(fs::exists(dir + "/uv.txt"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1)
        << "a temporary was left";
}

TEST(Robustness, lap_refuses_to_overwrite_its_input_mesh) {
    const std::string dir = test::temp_dir();
    const std::string input = dir + "/in.off";
    fs::copy_file(test::source_path("assets/meshes/bar.off"), input);
    const std::string before = robustness_read_text(input);
    const auto r = test::lap_cli(
        {input, "-batch", "-anchor", "0", "0", "0", "1", "-output_mesh", dir + "/./in.off"});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(robustness_contains(r.err, "-output_mesh") &&
                robustness_contains(r.err, "is the input mesh"))
        << r.err;
    EXPECT_EQ(robustness_read_text(input), before);
}

// ---- item 10: -dump_matrices --------------------------------------------------------------

TEST(Robustness, dump_matrices_into_a_file_or_an_unwritable_place_is_an_error) {
    const std::string dir = test::temp_dir();
    std::ofstream(dir + "/file") << "x";
    const std::string mesh = test::source_path("assets/meshes/bar.off");
    auto r = test::lap_cli(
        {mesh, "-batch", "-anchor", "0", "0", "0", "1", "-dump_matrices", dir + "/file"});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(robustness_contains(r.err, "-dump_matrices") &&
                robustness_contains(r.err, "is a file"))
        << r.err;
    r = test::lap_cli(
        {mesh, "-batch", "-anchor", "0", "0", "0", "1", "-dump_matrices", dir + "/file/sub"});
    EXPECT_EQ(r.code, 1);
    EXPECT_TRUE(robustness_contains(r.err, "cannot make the folder")) << r.err;
}

// ---- item 7: batches stay inside --out ----------------------------------------------------

TEST(Robustness, batch_output_folders_stay_inside_out_and_never_collide) {
    // Two sessions with the same file name: both results are there.
    const std::string dir = test::temp_dir();
    fs::create_directories(dir + "/x");
    fs::create_directories(dir + "/y");
    std::ofstream(dir + "/x/s.json")
        << robustness_session_json({{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}}})
               .dump();
    std::ofstream(dir + "/y/s.json") << robustness_session_json(json::array()).dump();
    std::ofstream(dir + "/y/...json") << robustness_session_json(json::array()).dump();
    std::string output;
    ASSERT_EQ(robustness_run("env -u DISPLAY " + kRobustnessLapedit + " replay " + dir +
                                 "/x/s.json " + dir + "/y/s.json " + dir +
                                 "/y/...json --screenshots none --out " + dir + "/out",
                             &output),
              0)
        << output;
    EXPECT_TRUE(fs::exists(dir + "/out/s/final.off"));
    EXPECT_TRUE(fs::exists(dir + "/out/s-2/final.off"));
    EXPECT_TRUE(fs::exists(dir + "/out/session-2/final.off"));
    EXPECT_FALSE(fs::exists(dir + "/final.off")) << "written outside --out";
}

TEST(Robustness, replay_removes_the_staging_folders_a_killed_replay_left) {
    const std::string dir = test::temp_dir();
    std::ofstream(dir + "/s.json") << robustness_session_json(json::array()).dump();
    // A pid that is not running: a fresh child that has exited and been reaped.
    const pid_t dead = ::fork();
    if (dead == 0)
        ::_exit(0);
    ASSERT_GT(dead, 0);
    int status = 0;
    ::waitpid(dead, &status, 0);
    // Replay's own: the marker it puts in each staging folder names the pid.
    const auto mark = [&](const std::string& folder) {
        std::ofstream(folder + "/.lapedit-replay-staging")
            << "lapedit replay staging folder\npid " << dead << "\ntoken " << std::string(32, 'f')
            << "\n";
    };
    const std::string stale_beside = dir + "/.out.replay-" + std::to_string(dead);
    fs::create_directories(stale_beside + "/shots");
    mark(stale_beside);
    ASSERT_EQ(robustness_run("env -u DISPLAY " + kRobustnessLapedit + " replay " + dir +
                             "/s.json --screenshots none --out " + dir + "/out"),
              0);
    EXPECT_FALSE(fs::exists(stale_beside));
    const std::string stale_inside = dir + "/out/.replay-" + std::to_string(dead);
    fs::create_directories(stale_inside);
    mark(stale_inside);
    ASSERT_EQ(robustness_run("env -u DISPLAY " + kRobustnessLapedit + " replay " + dir +
                             "/s.json --screenshots none --out " + dir + "/out"),
              0);
    EXPECT_FALSE(fs::exists(stale_inside));
    EXPECT_TRUE(fs::exists(dir + "/out/final.off"));
}

// ---- smaller items ------------------------------------------------------------------------

TEST(Robustness, screenshot_names_dot_and_nul_are_refused) {
    const Mesh mesh = bar(4);
    Document doc;
    for (const std::string& name :
         {std::string("."), std::string("a\0b.png", 7), std::string(300, 'x')}) {
        const std::string e = robustness_error_of([&] {
            apply_command(mesh, {{"type", "screenshot"}, {"name", name}}, doc);
        });
        EXPECT_TRUE(robustness_contains(e, "must be a plain file name")) << e;
    }
    EXPECT_NO_THROW(apply_command(mesh, {{"type", "screenshot"}, {"name", "a.b.png"}}, doc));
}

// ---- item 13: crafted STL -----------------------------------------------------------------

TEST(Robustness, stl_welding_by_a_tree_keeps_the_order_of_first_appearance) {
    // The weld is an ordered map, so a crafted file whose corners share one hash is not
    // quadratic (its time is measured by bench_stl_weld, not here); this checks that welding
    // keeps the order of first appearance: 3 corners per facet, distinct, in file order.
    std::string text = "solid s\n";
    const int n = 200;
    for (int i = 0; i < n; ++i) {
        text += "facet normal 0 0 0\nouter loop\n";
        text += "vertex " + std::to_string(n - i) + " 0 0\n";
        text += "vertex " + std::to_string(n - i) + " 1 0\n";
        text += "vertex " + std::to_string(n - i) + " 0 1\n";
        text += "endloop\nendfacet\n";
    }
    text += "endsolid s\n";
    const Mesh mesh = io_detail::parse_stl(text, "s.stl");
    EXPECT_EQ(mesh.num_vertices(), 3 * n);
    EXPECT_EQ(mesh.num_faces(), n);
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(mesh.faces()(i, 0), 3 * i);
        EXPECT_EQ(mesh.positions()(3 * i, 0), n - i);
    }
    // Welding: -0.0 and 0.0 are one vertex, in order of first appearance.
    const std::string shared =
        "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex -0 -0 0\nvertex 0 1 0\n"
        "vertex -1 0 0\nendloop\nendfacet\nendsolid\n";
    const Mesh welded = io_detail::parse_stl(shared, "w.stl");
    EXPECT_EQ(welded.num_vertices(), 4);
    EXPECT_EQ(welded.faces()(1, 0), 0);
    EXPECT_EQ(welded.faces()(1, 2), 3);
}
