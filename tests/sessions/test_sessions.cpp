// Replay + screenshot-diff tests (docs/testing.md). Every tests/sessions/*.json is replayed by
// the `lapedit replay` binary with DISPLAY unset (EGL surfaceless), each screenshot it marks is
// compared with tests/golden/sessions/<session>/<name>, and the files it writes are checked
// against answers that do not come from lapedit (analytic curvature, eigenfunctions, maximum
// principles, untouched vertices). Regenerate the goldens, then look at every one of them:
//   LAPEDIT_UPDATE_GOLDENS=1 ctest --test-dir build -R sessions
// A failing comparison writes <build>/tests/sessions/failures/<session>/<shot>.actual.png and
// .diff.png and prints their paths.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/render/image_diff.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kLapedit = std::string(LAPEDIT_BIN_DIR) + "/lapedit";
constexpr const char* kRegenerate = "LAPEDIT_UPDATE_GOLDENS=1 ctest --test-dir build -R sessions";

fs::path sessions_dir() {
    return test::source_path("tests/sessions");
}
fs::path goldens_dir() {
    return test::source_path("tests/golden/sessions");
}

bool updating_goldens() {
    const char* update = std::getenv("LAPEDIT_UPDATE_GOLDENS");
    return update && std::string(update) == "1";
}

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

json read_json(const fs::path& path) {
    return json::parse(read_text(path));
}

//! The session files, sorted: each becomes one test.
std::vector<std::string> session_names() {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(sessions_dir())) {
        if (e.path().extension() == ".json")
            names.push_back(e.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    return names;
}

struct RunResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr
};

//! Runs `lapedit <args>` with DISPLAY removed (and `env` set), output into `log`.
RunResult run_lapedit(const std::string& args, const fs::path& log, const std::string& env = "") {
    const std::string command =
        "env -u DISPLAY " + env + " " + kLapedit + " " + args + " > " + log.string() + " 2>&1";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

// The images here were rendered by Mesa llvmpipe (report.json's "gl" says which). On this
// machine a render is byte-identical run to run; the tolerance is for other Mesa / LLVM
// versions: their shading differs by a few levels (the channel threshold; 16 also covers the
// specular highlight's pow()), and their rasterization flips the coverage of some silhouette
// and wireframe pixels (the fraction: 0.5% of 320x240 is 384 pixels, a ring around a sphere's
// outline). A real regression — a field not shown, a legend missing, the mesh not deformed,
// the camera turned — changes thousands of pixels. The same tolerance as tests/render's
// goldens, so a Mesa update moves both suites alike.
ImageDiffOptions golden_tolerance() {
    ImageDiffOptions options;
    options.channel_threshold = 16;
    options.max_differing_fraction = 0.005;
    return options;
}

//! Compares the replayed `shot` (a file in the replay's output) with its golden, or makes the
//! golden when regenerating. A missing golden fails.
void expect_matches_golden(const std::string& session, const fs::path& shot) {
    const std::string name = shot.filename().string();
    const Image actual = read_image(shot.string());
    ASSERT_FALSE(is_uniform(actual)) << session << "/" << name << ": the image is blank";
    ASSERT_GT(count_colors(actual), 8) << session << "/" << name << ": almost no content";
    const fs::path golden = goldens_dir() / session / name;
    if (updating_goldens()) {
        fs::create_directories(golden.parent_path());
        fs::copy_file(shot, golden, fs::copy_options::overwrite_existing);
        std::cout << "updated golden " << golden.string() << "\n";
        return;
    }
    if (!fs::exists(golden)) {
        ADD_FAILURE() << "golden image " << golden.string()
                      << " is missing (this replay's image is " << shot.string()
                      << "). Create the goldens with " << kRegenerate
                      << " and look at them before committing.";
        return;
    }
    const ImageDiffResult r =
        compare_images(read_image(golden.string()), actual, golden_tolerance());
    if (r.match)
        return;
    const fs::path failures = fs::path(LAPEDIT_SESSION_FAILURES) / session;
    fs::create_directories(failures);
    const std::string stem = shot.stem().string();
    const fs::path actual_path = failures / (stem + ".actual.png");
    const fs::path diff_path = failures / (stem + ".diff.png");
    write_png(actual_path.string(), actual);
    if (!r.diff.empty())
        write_png(diff_path.string(), r.diff);
    ADD_FAILURE() << session << "/" << name << " differs from " << golden.string() << ": "
                  << r.summary() << "\n  actual: " << actual_path.string()
                  << "\n  diff:   " << (r.diff.empty() ? "(sizes differ)" : diff_path.string())
                  << "\n  if the change is intended: " << kRegenerate;
}

//! A replayed session: its JSON, the rest mesh and what replay wrote.
struct Replayed {
    std::string name;
    json session;
    fs::path out;
    json report;
    Mesh rest;
    Mesh final;

    int num_vertices() const { return rest.num_vertices(); }
    VectorXd field() const {
        return read_vertex_function((out / "field.txt").string(), num_vertices());
    }
    MatrixXd uv() const { return read_uv((out / "uv.txt").string(), num_vertices()); }
    //! The `vertices` of every command of `type` in the session.
    std::set<int> vertices_of(const std::string& type) const {
        std::set<int> ids;
        for (const json& c : session["commands"]) {
            if (c["type"] == type)
                ids.insert(c["vertices"].begin(), c["vertices"].end());
        }
        return ids;
    }
};

//! Replays tests/sessions/<name>.json into <build>/tests/sessions/out/<out_name> (the session's
//! name by default; tests that may run in parallel with the golden test use their own).
Replayed replay_session(const std::string& name, const std::string& extra = "",
                        const std::string& out_name = "") {
    Replayed r;
    r.name = name;
    const fs::path session = sessions_dir() / (name + ".json");
    r.session = read_json(session);
    r.out = fs::path(LAPEDIT_SESSION_OUT) / (out_name.empty() ? name : out_name);
    fs::remove_all(r.out);
    fs::create_directories(r.out.parent_path());
    const RunResult run = run_lapedit(
        "replay " + session.string() + " --out " + r.out.string() + " --size 320x240 " + extra,
        r.out.string() + ".log");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    if (run.exit_code != 0)
        return r;
    EXPECT_NE(run.output.find("screenshots to " + r.out.string()), std::string::npos) << run.output;
    r.report = read_json(r.out / "report.json");
    r.rest = read_mesh((sessions_dir() / r.session["mesh"]["path"].get<std::string>()).string());
    r.final = read_mesh((r.out / "final.off").string());
    return r;
}

//! The marked screenshots of a replay, as report.json lists them (not shots/, not final.png).
std::vector<std::string> marked_shots(const Replayed& r) {
    std::vector<std::string> names;
    for (const json& s : r.report["screenshots"]) {
        const std::string name = s["name"];
        if (!s["command"].is_null() && name.rfind("shots/", 0) != 0)
            names.push_back(name);
    }
    return names;
}

Vector3d final_vertex(const Replayed& r, int v) {
    return r.final.positions().row(v).transpose();
}

void expect_unchanged_outside(const Replayed& r, const std::set<int>& inside) {
    int moved = 0;
    for (int v = 0; v < r.num_vertices(); ++v) {
        if (!inside.count(v) && r.final.positions().row(v) != r.rest.positions().row(v))
            ++moved;
    }
    EXPECT_EQ(moved, 0) << "vertices outside the region moved";
}

//! Images of two shots of one session differ (each shows the state at its own command).
void expect_images_differ(const Replayed& r, const std::string& a, const std::string& b) {
    const ImageDiffResult d = compare_images(read_image((r.out / a).string()),
                                             read_image((r.out / b).string()), golden_tolerance());
    EXPECT_FALSE(d.match) << a << " and " << b << " show the same state: " << d.summary();
}

double correlation(const VectorXd& a, const VectorXd& b) {
    const VectorXd x = a.array() - a.mean(), y = b.array() - b.mean();
    return x.dot(y) / (x.norm() * y.norm());
}

// What each session must have computed, from answers that do not come from lapedit.
const std::map<std::string, std::function<void(const Replayed&)>>& session_checks() {
    static const std::map<std::string, std::function<void(const Replayed&)>> checks = {
        {"deform_multi_handle",
         [](const Replayed& r) {
             // Least squares then the seed's step 4: the anchors sit on their targets.
             EXPECT_LT((final_vertex(r, 201) - Vector3d(0, 1.2, 3.9)).norm(), 1e-9);
             EXPECT_LT((final_vertex(r, 149) - Vector3d(0, 0.1, 2.0)).norm(), 1e-9);
             EXPECT_TRUE(r.final.positions().row(0) == r.rest.positions().row(0));
             // handles.png was taken before the moves: it must not show the end state.
             expect_images_differ(r, "handles.png", "deformed.png");
         }},
        {"roi_editing",
         [](const Replayed& r) {
             std::set<int> roi = r.vertices_of("roi_set");
             const std::set<int> painted = r.vertices_of("roi_paint");
             roi.insert(painted.begin(), painted.end());
             expect_unchanged_outside(r, roi);
             EXPECT_NEAR(final_vertex(r, 220).z(), 0.3, 1e-3) << "the handle block was lifted";
         }},
        {"bilaplacian",
         [](const Replayed& r) {
             expect_unchanged_outside(r, r.vertices_of("roi_set"));
             EXPECT_LT((final_vertex(r, 220) - Vector3d(0.5, 0.5, 0.3)).norm(), 1e-9)
                 << "hard handles";
         }},
        {"arap",
         [](const Replayed& r) {
             EXPECT_LT((final_vertex(r, 201) - Vector3d(0, 2.0, 3.0)).norm(), 0.05);
             // As rigid as possible: a 70-degree bend keeps the edge lengths within a few
             // percent on average (a linear method shrinks the bent part far more).
             const MatrixXi& E = r.rest.topology().edges;
             const MatrixXd& V0 = r.rest.positions();
             const MatrixXd& V1 = r.final.positions();
             double sum = 0;
             for (int e = 0; e < E.rows(); ++e) {
                 const double l0 = (V0.row(E(e, 0)) - V0.row(E(e, 1))).norm();
                 const double l1 = (V1.row(E(e, 0)) - V1.row(E(e, 1))).norm();
                 sum += std::abs(l1 / l0 - 1.0);
             }
             EXPECT_LT(sum / static_cast<double>(E.rows()), 0.05);
         }},
        {"star_rotation",
         [](const Replayed& r) {
             // The ARAP state (right): the base is held, the end sits on its rotated targets.
             const int row = 81;  // bumpy_strip(80, 20): vertex (i, j) is j·81 + i
             for (int j = 0; j <= 20; ++j) {
                 EXPECT_TRUE(r.final.positions().row(j * row) == r.rest.positions().row(j * row));
                 const Vector3d p = r.rest.positions().row(j * row + 80).transpose();
                 // x = 4 turned 90 degrees about z at the pivot (4, 0, -0.5), then lifted.
                 const Vector3d target(4 - p.y() - 1.454, 2.546, p.z());
                 EXPECT_LT((final_vertex(r, j * row + 80) - target).norm(), 1e-2) << j;
             }
             // The lesson: a bump three quarters along (x = 3, its apex at j = 5) turns with the
             // bend, about 67.5 degrees at that point of a quarter circle, and keeps its height.
             const Vector3d base =
                 0.5 * (final_vertex(r, 0 * row + 60) + final_vertex(r, 10 * row + 60));
             const Vector3d up = final_vertex(r, 5 * row + 60) - base;
             const double degrees = std::acos(up.normalized().y()) * 180 / std::numbers::pi;
             EXPECT_GT(degrees, 45) << "the detail did not turn with the handle";
             EXPECT_LT(degrees, 90);
             EXPECT_NEAR(up.norm(), 0.25, 0.05) << "the bump lost its height";
             EXPECT_LT(up.x(), 0) << "turned the wrong way";
         }},
        {"membrane",
         [](const Replayed& r) {
             // The unit sphere's cap within geodesic distance 1.2 of the pole is replaced by a
             // harmonic membrane: by the maximum principle no vertex rises above the held ring,
             // whose height is cos(1.2) = 0.36 (up to the graph distance's overestimate).
             const double top = r.final.positions().col(2).maxCoeff();
             EXPECT_GT(top, std::cos(1.2) - 0.01);
             EXPECT_LT(top, 0.5);
             EXPECT_NEAR(r.rest.positions().col(2).maxCoeff(), 1.0, 1e-9);
         }},
        {"param_seed_uv",
         [](const Replayed& r) {
             // Tutte: every vertex a convex combination of the four pinned square corners.
             const MatrixXd uv = r.uv();
             EXPECT_NEAR(uv.minCoeff(), 0.0, 1e-12);
             EXPECT_NEAR(uv.maxCoeff(), 1.0, 1e-12);
         }},
        {"checker_texture",
         [](const Replayed& r) {
             const MatrixXd uv = r.uv();
             EXPECT_GE(uv.minCoeff(), -1e-12);
             EXPECT_LE(uv.maxCoeff(), 1.0 + 1e-12);
             expect_images_differ(r, "checker_surface.png", "checker_uv.png");
         }},
        {"function_interpolation",
         [](const Replayed& r) {
             // Painted values are kept; the harmonic interpolation stays within [0, 1].
             const VectorXd f = r.field();
             for (const json& c : r.session["commands"]) {
                 if (c["type"] != "paint_function")
                     continue;
                 for (const int v : c["vertices"])
                     EXPECT_DOUBLE_EQ(f[v], c["value"].get<double>()) << "vertex " << v;
             }
             EXPECT_TRUE(f.allFinite());
             EXPECT_GE(f.minCoeff(), -1e-9);
             EXPECT_LE(f.maxCoeff(), 1.0 + 1e-9);
             expect_images_differ(r, "painted.png", "interpolated.png");
         }},
        {"mean_curvature",
         [](const Replayed& r) {
             // Torus R = 1, r = 0.35: H = (1/r + cos t / (R + r cos t)) / 2, from 0.659 on the
             // inner equator (t = pi) to 1.799 on the outer one (t = 0).
             const VectorXd h = r.field();
             EXPECT_NEAR(h.minCoeff(), 0.659, 0.03);
             EXPECT_NEAR(h.maxCoeff(), 1.799, 0.05);
         }},
        {"eigenvector",
         [](const Replayed& r) {
             // Neumann modes of the unit square: 1; cos(pi x), cos(pi y); then cos(pi x) cos(pi y).
             const MatrixXd& V = r.rest.positions();
             const VectorXd expected = (std::numbers::pi * V.col(0)).array().cos() *
                                       (std::numbers::pi * V.col(1)).array().cos();
             EXPECT_GT(std::abs(correlation(r.field(), expected)), 0.99);
         }},
        {"wireframe_flat",
         [](const Replayed& r) { expect_images_differ(r, "flat.png", "wireframe_flat.png"); }},
        {"harmonic_distortion",
         [](const Replayed& r) {
             // The grid's boundary goes onto a circle: equal distance from the boundary's centre.
             const MatrixXd uv = r.uv();
             std::vector<int> boundary;
             for (int v = 0; v < r.num_vertices(); ++v) {
                 const Vector3d p = r.rest.positions().row(v).transpose();
                 if (p.x() == 0 || p.x() == 1 || p.y() == 0 || p.y() == 1)
                     boundary.push_back(v);
             }
             Eigen::Vector2d c = Eigen::Vector2d::Zero();
             for (const int v : boundary)
                 c += uv.row(v).transpose() / static_cast<double>(boundary.size());
             const double radius = (uv.row(boundary[0]).transpose() - c).norm();
             for (const int v : boundary)
                 EXPECT_NEAR((uv.row(v).transpose() - c).norm(), radius, 1e-3 * radius);
             expect_images_differ(r, "distortion_surface.png", "distortion_uv.png");
         }},
    };
    return checks;
}

class Sessions : public ::testing::TestWithParam<std::string> {};

TEST_P(Sessions, replays_headlessly_and_matches_its_goldens) {
    fs::remove_all(fs::path(LAPEDIT_SESSION_FAILURES) / GetParam());  // no stale failures
    const Replayed r = replay_session(GetParam());
    ASSERT_FALSE(r.report.is_null());
    EXPECT_EQ(r.final.num_vertices(), r.rest.num_vertices());
    EXPECT_TRUE(r.final.faces() == r.rest.faces());
    EXPECT_EQ(r.report["commands"].size(), r.session["commands"].size());
    EXPECT_TRUE(fs::exists(r.out / "final.png"));

    // Every screenshot the session marks, at the size it asks for, against its golden.
    std::vector<std::string> marked;
    for (const json& c : r.session["commands"]) {
        if (c["type"] == "screenshot")
            marked.push_back(c["name"].get<std::string>());
    }
    ASSERT_FALSE(marked.empty()) << "a session of the suite must mark a screenshot";
    EXPECT_EQ(marked_shots(r), marked);
    std::set<std::string> beside;  // shots that show an earlier one to their left
    for (const json& c : r.session["commands"]) {
        if (c["type"] == "screenshot" && c.contains("beside"))
            beside.insert(c["name"].get<std::string>());
    }
    for (const json& s : r.report["screenshots"]) {
        if (s["name"] == "final.png")
            continue;
        const Image image = read_image((r.out / s["name"].get<std::string>()).string());
        EXPECT_EQ(image.width, beside.count(s["name"]) ? 640 : 320) << s["name"];
        EXPECT_EQ(image.height, 240) << s["name"];
    }
    for (const std::string& name : marked)
        expect_matches_golden(r.name, r.out / name);

    const auto& checks = session_checks();
    const auto check = checks.find(r.name);
    ASSERT_NE(check, checks.end()) << "add the checks of " << r.name << " to session_checks()";
    check->second(r);
}

INSTANTIATE_TEST_SUITE_P(Golden, Sessions, ::testing::ValuesIn(session_names()),
                         [](const auto& info) { return info.param; });

TEST(SessionGoldens, every_golden_belongs_to_a_screenshot_of_a_session) {
    ASSERT_TRUE(fs::is_directory(goldens_dir())) << goldens_dir();
    for (const auto& dir : fs::directory_iterator(goldens_dir())) {
        const fs::path session = sessions_dir() / (dir.path().filename().string() + ".json");
        ASSERT_TRUE(fs::exists(session)) << dir.path() << " has no session " << session;
        std::set<std::string> marked;
        const json commands = read_json(session)["commands"];
        for (const json& c : commands) {
            if (c["type"] == "screenshot")
                marked.insert(c["name"].get<std::string>());
        }
        for (const auto& golden : fs::directory_iterator(dir.path())) {
            EXPECT_TRUE(marked.count(golden.path().filename().string()))
                << golden.path() << " is no screenshot of " << session << " (remove it)";
        }
    }
}

// ----------------------------------------------------------- replay's command line ---

TEST(ReplayScreenshots, replaying_twice_writes_byte_identical_images) {
    // ARAP runs on the SolveService thread: the images must not depend on its timing.
    const Replayed a = replay_session("arap", "--screenshots every", "arap.twice");
    const fs::path first = a.out.string() + ".first";
    fs::remove_all(first);
    fs::rename(a.out, first);
    const Replayed b = replay_session("arap", "--screenshots every", "arap.twice");
    int images = 0;
    for (const auto& e : fs::recursive_directory_iterator(first)) {
        if (e.path().extension() != ".png" && e.path().extension() != ".off")
            continue;
        const fs::path other = b.out / fs::relative(e.path(), first);
        ASSERT_TRUE(fs::exists(other)) << other;
        EXPECT_TRUE(read_text(e.path()) == read_text(other)) << e.path() << " differs";
        images += e.path().extension() == ".png";
    }
    // One per command in shots/, the marked one and final.png.
    EXPECT_EQ(images, static_cast<int>(a.session["commands"].size()) + 2);
}

TEST(ReplayScreenshots, every_mode_names_a_shot_after_each_command) {
    const Replayed r =
        replay_session("wireframe_flat", "--screenshots every", "wireframe_flat.every");
    EXPECT_TRUE(fs::exists(r.out / "shots/000_set_view.png"));
    EXPECT_TRUE(fs::exists(r.out / "shots/001_screenshot.png"));
    EXPECT_TRUE(fs::exists(r.out / "shots/003_screenshot.png"));
    // The shot after a screenshot command shows what that screenshot shows.
    const ImageDiffResult d = compare_images(
        read_image((r.out / "flat.png").string()),
        read_image((r.out / "shots/001_screenshot.png").string()), ImageDiffOptions{0, 0.0});
    EXPECT_TRUE(d.match) << d.summary();
    EXPECT_EQ(r.report["screenshots"].size(), 4u + 2u + 1u);  // shots/, marked, final
    EXPECT_EQ(r.report["screenshot_mode"], "every");
}

TEST(ReplayScreenshots, none_mode_needs_no_gl_and_marked_mode_says_when_gl_is_missing) {
    const std::string dir = test::temp_dir();
    const std::string session = (sessions_dir() / "arap.json").string();
    // glvnd's libEGL finds no vendor library: no EGL at all.
    const std::string no_egl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json";
    const RunResult none =
        run_lapedit("replay " + session + " --out " + dir + "/none --screenshots none",
                    dir + "/none.log", no_egl);
    EXPECT_EQ(none.exit_code, 0) << none.output;
    EXPECT_TRUE(fs::exists(dir + "/none/final.off"));
    EXPECT_FALSE(fs::exists(dir + "/none/final.png"));
    EXPECT_TRUE(read_json(dir + "/none/report.json")["screenshots"].empty());

    const RunResult marked =
        run_lapedit("replay " + session + " --out " + dir + "/marked", dir + "/marked.log", no_egl);
    if (marked.exit_code == 0)
        GTEST_SKIP() << "this libEGL ignores __EGL_VENDOR_LIBRARY_FILENAMES (not glvnd)";
    EXPECT_EQ(marked.exit_code, 1);
    EXPECT_NE(marked.output.find("cannot render screenshots"), std::string::npos) << marked.output;
    EXPECT_NE(marked.output.find("--screenshots none"), std::string::npos) << marked.output;
    EXPECT_FALSE(fs::exists(dir + "/marked"));
}

TEST(ReplayScreenshots, a_bad_size_or_mode_is_a_usage_error_naming_it) {
    const std::string dir = test::temp_dir();
    const std::string session = (sessions_dir() / "arap.json").string();
    for (const std::string size : {"800", "8x600", "800x", "x600", "800x600x2", "-800x600",
                                   "800X600", "9000x600", "abcxdef"}) {
        const RunResult r = run_lapedit(
            "replay " + session + " --out " + dir + "/out --size " + size, dir + "/log");
        EXPECT_EQ(r.exit_code, 2) << size;
        EXPECT_NE(r.output.find("--size \"" + size + "\""), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("WxH"), std::string::npos) << r.output;
    }
    const RunResult mode =
        run_lapedit("replay " + session + " --out " + dir + "/out --screenshots all", dir + "/log");
    EXPECT_EQ(mode.exit_code, 2);
    EXPECT_NE(mode.output.find("--screenshots \"all\""), std::string::npos) << mode.output;
    EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(ReplayScreenshots, a_failing_session_leaves_the_output_directory_as_it_was) {
    const std::string dir = test::temp_dir();
    json session = read_json(sessions_dir() / "deform_multi_handle.json");
    session["mesh"]["path"] =
        (sessions_dir() / session["mesh"]["path"].get<std::string>()).string();
    const std::string good = dir + "/good.json", bad = dir + "/bad.json";
    std::ofstream(good) << session.dump();
    // Two screenshots of one name: refused before anything runs.
    session["commands"].push_back({{"type", "screenshot"}, {"name", "deformed.png"}});
    std::ofstream(bad) << session.dump();

    const std::string out = dir + "/out";
    EXPECT_EQ(run_lapedit("replay " + good + " --out " + out, dir + "/log").exit_code, 0);
    const std::string before = read_text(out + "/report.json");
    const RunResult r = run_lapedit("replay " + bad + " --out " + out, dir + "/log");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("earlier screenshot"), std::string::npos) << r.output;
    EXPECT_EQ(read_text(out + "/report.json"), before);

    // `beside` must name an earlier screenshot of the same height.
    for (const auto& [shot, message] :
         {std::pair{json{{"type", "screenshot"}, {"name", "b.png"}, {"beside", "later.png"}},
                    "is not an earlier screenshot"},
          std::pair{json{{"type", "screenshot"},
                         {"name", "b.png"},
                         {"height", 100},
                         {"beside", "deformed.png"}},
                    "pixels high"}}) {
        json beside = read_json(good);
        beside["commands"].push_back(shot);
        beside["commands"].push_back({{"type", "screenshot"}, {"name", "later.png"}});
        std::ofstream(bad) << beside.dump();
        const RunResult b = run_lapedit("replay " + bad + " --out " + out, dir + "/log");
        EXPECT_EQ(b.exit_code, 1) << b.output;
        EXPECT_NE(b.output.find(message), std::string::npos) << b.output;
        EXPECT_EQ(read_text(out + "/report.json"), before);
    }

    // A solver failure in the middle of the replay (ROI editing without a handle inside the
    // region): nothing of the new run reaches DIR, and no staging directory is left.
    json unsolvable = read_json(good);
    unsolvable["commands"] =
        json::array({{{"type", "screenshot"}, {"name", "first.png"}},
                     {{"type", "roi_set"}, {"vertices", {10, 11, 12}}},
                     {{"type", "add_anchor"}, {"vertex", 201}, {"kind", "handle"}}});
    std::ofstream(bad) << unsolvable.dump();
    const RunResult s = run_lapedit("replay " + bad + " --out " + out, dir + "/log");
    EXPECT_EQ(s.exit_code, 1) << s.output;
    EXPECT_FALSE(fs::exists(out + "/first.png"));
    EXPECT_EQ(read_text(out + "/report.json"), before);
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        EXPECT_EQ(e.path().filename().string().find(".replay-"), std::string::npos)
            << "staging left behind: " << e.path();
    }
    const RunResult fresh = run_lapedit("replay " + bad + " --out " + dir + "/fresh", dir + "/log");
    EXPECT_EQ(fresh.exit_code, 1);
    EXPECT_FALSE(fs::exists(dir + "/fresh"));
}

}  // namespace
}  // namespace lapedit
