// Budgets and progress of requests that are legal but huge: the spectral estimate refuses what
// the machine cannot take, long loops report progress, and cancelled work changes nothing.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/lap/lap_steps.h"
#include "engine/edit/editor.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/spectral.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

//! Records every report; cancels itself after `cancel_after` of them (0: never).
class RecordingProgress : public Progress {
public:
    explicit RecordingProgress(int cancel_after = 0) : cancel_after_(cancel_after) {}
    void report(std::string_view stage, double fraction, std::string_view detail) override {
        std::lock_guard lock(mutex_);
        stages.emplace_back(stage);
        fractions.push_back(fraction);
        details.emplace_back(detail);
        if (cancel_after_ > 0 && static_cast<int>(fractions.size()) >= cancel_after_)
            cancel();
    }
    std::vector<std::string> stages, details;
    std::vector<double> fractions;

private:
    int cancel_after_;
    std::mutex mutex_;
};

std::string refusal(const Mesh& mesh, const SpectralOptions& options) {
    try {
        laplacian_eigenpairs(mesh, options);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "";
}

// A bar bent by its top vertex, the bottom one fixed.
struct BudgetsBentBar {
    Mesh mesh = bar(20);
    std::vector<int> handles{0, mesh.num_vertices() - 1};
    MatrixXd targets() const {
        MatrixXd T(2, 3);
        T.row(0) = mesh.positions().row(handles[0]);
        T.row(1) = mesh.positions().row(handles[1]) + Eigen::RowVector3d(1.0, 0.5, 0);
        return T;
    }
};

}  // namespace

TEST(SpectralBudget, the_issue_s_requests_are_refused_by_their_estimate) {
    const SpectralBudget budget = default_spectral_budget();
    EXPECT_GT(budget.max_bytes, 0);
    EXPECT_EQ(budget.max_seconds, 600);
    // -eigs all on 19,881 vertices: dense, three 3.2 GB matrices and hours of flops.
    const SpectralCost all = estimate_spectral_cost(19881, -1, SpectralMethod::Auto);
    EXPECT_EQ(all.method, SpectralMethod::Dense);
    EXPECT_GT(all.bytes, std::int64_t(9e9));
    EXPECT_GT(all.seconds, 600);
    // Eigenvector index 2,500 on 100K vertices (2,501 pairs by Lanczos), and index 5,000.
    for (const int count : {2501, 5001}) {
        const SpectralCost c = estimate_spectral_cost(100000, count, SpectralMethod::Auto);
        EXPECT_EQ(c.method, SpectralMethod::Lanczos);
        EXPECT_GT(c.bytes, std::int64_t(8) * 100000 * 2 * count);  // at least the Krylov basis
        EXPECT_GT(c.seconds, 600) << count;
    }
    // What the editor asks for by default (10 pairs) on 100K vertices is cheap.
    const SpectralCost ten = estimate_spectral_cost(100000, 10, SpectralMethod::Auto);
    EXPECT_LT(ten.bytes, std::int64_t(1) << 30);
    EXPECT_LT(ten.seconds, 60);
}

TEST(SpectralBudget, index_2500_on_a_100k_mesh_is_refused_at_once_with_the_default_budget) {
    const Mesh mesh = grid(315, 316);  // 316 * 317 = 100,172 vertices
    SpectralOptions options;
    options.count = 2501;  // what the eigenvector field asks for index 2,500
    options.generalized = true;
    const auto start = std::chrono::steady_clock::now();
    const std::string message = refusal(mesh, options);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
    EXPECT_NE(message.find("laplacian_eigenpairs: 2,501 eigenpairs of a 100,172-vertex mesh "
                           "(lanczos) need about "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(" h; the limit is "), std::string::npos) << message;  // hours
    EXPECT_NE(message.find(" and 10 min ("), std::string::npos) << message;
}

TEST(SpectralBudget, a_request_over_the_budget_is_refused_with_its_estimate) {
    const Mesh mesh = icosphere(3);  // 642 vertices
    SpectralOptions options;
    options.count = 100;
    options.budget.max_seconds = 1e-6;  // injected: any real request is over it
    std::string message = refusal(mesh, options);
    EXPECT_NE(message.find("laplacian_eigenpairs: 100 eigenpairs of a 642-vertex mesh (lanczos) "
                           "need about "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("; the limit is "), std::string::npos) << message;
    EXPECT_NE(message.find("-max_spectral_minutes"), std::string::npos) << message;

    options = {};
    options.count = -1;
    options.budget.max_bytes = 1000;
    message = refusal(mesh, options);
    EXPECT_NE(message.find("all 642 eigenpairs of a 642-vertex mesh (dense) need about"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("the limit is 1 MB"), std::string::npos) << message;

    EXPECT_EQ(describe_bytes(std::int64_t(4100) << 20), "4.3 GB");
    EXPECT_EQ(describe_seconds(1200), "20 min");
}

TEST(SpectralBudget, accepted_requests_still_give_the_sphere_s_eigenvalues_bit_for_bit) {
    const Mesh mesh = icosphere(4);  // 2562 vertices: Lanczos
    SpectralOptions options;
    options.count = 16;
    options.generalized = true;
    const SpectralResult plain = laplacian_eigenpairs(mesh, options);
    RecordingProgress progress;
    options.progress = &progress;
    const SpectralResult heard = laplacian_eigenpairs(mesh, options);
    ASSERT_EQ(plain.values.size(), 16);
    // λ ≈ l(l+1) with multiplicity 2l + 1 on the unit sphere.
    EXPECT_LT(std::abs(plain.values(0)), 1e-8);
    for (int k = 1; k <= 3; ++k)
        EXPECT_NEAR(plain.values(k), 2.0, 0.02);
    for (int k = 4; k <= 8; ++k)
        EXPECT_NEAR(plain.values(k), 6.0, 0.06);
    // A sink changes nothing.
    EXPECT_EQ(heard.values, plain.values);
    EXPECT_EQ(heard.vectors, plain.vectors);
    // It heard the factorization, the Lanczos steps and the end.
    const auto heard_stage = [&](const std::string& s) {
        return std::find(progress.stages.begin(), progress.stages.end(), s) !=
               progress.stages.end();
    };
    EXPECT_TRUE(heard_stage("eigenpairs: factoring"));
    EXPECT_TRUE(heard_stage("eigenpairs: Lanczos"));
    EXPECT_EQ(progress.stages.back(), "eigenpairs");
    EXPECT_EQ(progress.fractions.back(), 1.0);
}

TEST(SpectralBudget, a_cancelled_eigensolve_stops_between_lanczos_steps) {
    const Mesh mesh = icosphere(4);
    SpectralOptions options;
    options.count = 16;
    RecordingProgress progress(5);
    options.progress = &progress;
    EXPECT_THROW(laplacian_eigenpairs(mesh, options), CancelledException);
    EXPECT_EQ(progress.fractions.size(), 5u);  // not one report after the cancellation
}

TEST(Progress, an_arap_run_reports_monotone_fractions_and_the_same_bits) {
    const BudgetsBentBar b;
    ArapOptions options;
    options.iterations = 5;
    ArapData data, same;
    arap_precompute(b.mesh, b.handles, {}, options, data);
    arap_precompute(b.mesh, b.handles, {}, options, same);
    RecordingProgress progress;
    const ArapResult heard = arap_solve(data, b.targets(), 5, 0, &progress);
    const ArapResult plain = arap_solve(same, b.targets(), 5, 0);
    EXPECT_EQ(heard.positions, plain.positions);
    EXPECT_EQ(heard.energy, plain.energy);
    ASSERT_EQ(progress.fractions.size(), 6u);
    for (size_t i = 0; i < progress.fractions.size(); ++i) {
        EXPECT_EQ(progress.stages[i], "arap");
        EXPECT_DOUBLE_EQ(progress.fractions[i], i / 5.0);
    }
    EXPECT_EQ(progress.details[0], "iteration 1 of 5");
    EXPECT_EQ(progress.details[4], "iteration 5 of 5");
}

TEST(Progress, cancelling_stops_an_arap_run_and_leaves_its_guess) {
    const BudgetsBentBar b;
    ArapOptions options;
    ArapData data;
    arap_precompute(b.mesh, b.handles, {}, options, data);
    const MatrixXd guess = data.guess;
    RecordingProgress progress(3);
    EXPECT_THROW(arap_solve(data, b.targets(), kArapMaxIterations, 0, &progress),
                 CancelledException);
    EXPECT_EQ(progress.fractions.size(), 3u);
    EXPECT_EQ(data.guess, guess);
    // The next solve from the same start gives the bits of one that was never cancelled.
    ArapData fresh;
    arap_precompute(b.mesh, b.handles, {}, options, fresh);
    EXPECT_EQ(arap_solve(data, b.targets(), 4, 0).positions,
              arap_solve(fresh, b.targets(), 4, 0).positions);
}

TEST(Progress, cancelling_in_the_editor_keeps_the_document_and_the_session_replays) {
    const Mesh mesh = grid(60, 60);
    const int handle = 60 * 61 / 2;
    const std::vector<json> setup = {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", handle}, {"kind", "handle"}},
        {{"type", "move_anchor"}, {"vertex", handle}, {"position", {0.5, 0.5, 0.4}}}};
    Editor editor(mesh);
    for (const json& c : setup)
        editor.execute(c);
    editor.finish();
    const std::shared_ptr<const MatrixXd> before = editor.document().positions;
    ASSERT_TRUE(before);
    // 10,000 iterations of ARAP on 3,721 vertices: seconds, long enough to cancel inside.
    editor.execute(
        {{"type", "set_method"}, {"method", "arap"}, {"iterations", 10000}, {"tolerance", 0}});
    const auto start = std::chrono::steady_clock::now();
    while (editor.work_progress().find("arap: iteration") == std::string::npos &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_NE(editor.work_progress().find(" of 10000"), std::string::npos);
    editor.cancel_work();
    editor.finish();
    EXPECT_EQ(editor.document().positions, before);  // the same array: nothing changed
    EXPECT_EQ(editor.problem(), kCancelled);
    EXPECT_EQ(editor.take_error(), kCancelled);
    EXPECT_EQ(editor.work_progress(), "");
    const std::vector<CommandJson> commands = editor.commands();
    ASSERT_EQ(commands.size(), 4u);
    EXPECT_EQ(commands.back().value(kFailedMember, ""), kCancelled);

    // The recorded session replays to the same state: the cancelled command is cancelled
    // again before it runs (not 10,000 iterations), and that failure is expected.
    Editor replayed(mesh);
    for (const CommandJson& c : commands)
        replayed.execute(c);
    replayed.finish();
    EXPECT_EQ(replayed.take_error(), "");
    EXPECT_EQ(replayed.problem(), kCancelled);
    ASSERT_TRUE(replayed.document().positions);
    EXPECT_EQ(*replayed.document().positions, *before);

    // Work after a cancellation runs as usual.
    editor.execute(
        {{"type", "set_method"}, {"method", "arap"}, {"iterations", 3}, {"tolerance", 0}});
    editor.finish();
    EXPECT_EQ(editor.take_error(), "");
    EXPECT_NE(editor.document().positions, before);
}

TEST(Progress, lap_v_prints_the_long_steps_as_they_start) {
    const std::string dir = test::temp_dir();
    const std::string mesh = test::source_path("assets/meshes/bar.off");
    const test::LapRun r = test::lap_cli({"-batch",
                                          "-v",
                                          "-input_mesh",
                                          mesh,
                                          "-anchor",
                                          "0",
                                          "0",
                                          "0",
                                          "0",
                                          "-anchor",
                                          "5",
                                          "0.1",
                                          "0.2",
                                          "1",
                                          "-method",
                                          "arap",
                                          "-iterations",
                                          "20",
                                          "-tolerance",
                                          "0",
                                          "-output_mesh",
                                          dir + "/out.off"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("lap: build and factorization...\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("lap: arap: iteration 1 of 20, 0.0 s\n"), std::string::npos) << r.out;
    // Without -v: nothing of it.
    const test::LapRun quiet = test::lap_cli(
        {"-batch", "-input_mesh", mesh, "-anchor", "0", "0", "0", "0", "-anchor", "5", "0.1", "0.2",
         "1", "-method", "arap", "-iterations", "20", "-output_mesh", dir + "/out2.off"});
    ASSERT_EQ(quiet.code, 0) << quiet.err;
    EXPECT_EQ(quiet.out.find("iteration"), std::string::npos) << quiet.out;
}

// A factorization reports nothing from inside CHOLMOD (at 1.66M vertices it takes most of a
// minute): under -v its elapsed time is printed once a second while it runs.
TEST(Progress, lap_v_prints_the_elapsed_time_of_a_step_that_cannot_report) {
    std::ostringstream out;
    lap::LapProgress progress(true, out);
    report_progress(&progress, "build and factorization", -1);
    {
        const lap::LapHeartbeat beat(&progress, "build and factorization");
        std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    }
    const std::string text = out.str();
    EXPECT_EQ(text.rfind("lap: build and factorization...\n", 0), 0u) << text;
    EXPECT_TRUE(std::regex_search(
        text, std::regex("\nlap: build and factorization, [1-9][0-9]*\\.[0-9] s\n")))
        << text;
    // At most one line a second: the start line and at most three more in 2.5 s.
    EXPECT_LE(std::count(text.begin(), text.end(), '\n'), 4) << text;

    std::ostringstream quiet_text;
    lap::LapProgress quiet(false, quiet_text);
    {
        const lap::LapHeartbeat beat(&quiet, "build and factorization");
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    EXPECT_EQ(quiet_text.str(), "");
    const lap::LapHeartbeat nobody(nullptr, "build and factorization");  // no sink: no thread
}

TEST(SpectralBudget, lap_refuses_a_spectral_request_over_its_flag_s_budget) {
    const std::string dir = test::temp_dir();
    const std::string mesh = test::source_path("assets/meshes/sphere.off");
    const test::LapRun r = test::lap_cli({"-batch", "-input_mesh", mesh, "-spectral", dir + "/s",
                                          "-eigs", "all", "-max_spectral_mb", "1"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("need about"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the limit is 1 MB and 10 min"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/svalues.txt"));
    const test::LapRun alone = test::lap_cli(
        {"-batch", "-input_mesh", mesh, "-curvature", dir + "/c.txt", "-max_spectral_mb", "1"});
    EXPECT_EQ(alone.code, 1);
    EXPECT_NE(alone.err.find("go with -spectral"), std::string::npos) << alone.err;
}

TEST(Progress, replay_prints_what_a_long_command_is_doing) {
    const std::string dir = test::temp_dir();
    const std::string mesh = test::source_path("assets/meshes/bumpy_strip.off");
#if defined(__SANITIZE_ADDRESS__)
    const int iterations = 1000;  // ASan slows every iteration down: fewer still take seconds
#else
    const int iterations = 10000;
#endif
    const json session = {
        {"format", "lapedit-session"},
        {"version", 1},
        {"mesh", {{"path", mesh}}},
        {"commands",
         {{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
          {{"type", "add_anchor"}, {"vertex", 1700}, {"kind", "handle"}},
          {{"type", "move_anchor"}, {"vertex", 1700}, {"position", {1.0, 2.0, 3.0}}},
          // Several seconds of ARAP: long enough for the once-a-second line on a fast machine.
          {{"type", "set_method"},
           {"method", "arap"},
           {"iterations", iterations},
           {"tolerance", 0}}}}};
    const std::string path = test::write_temp_file("long.json", session.dump());
    const std::string command = "env -u DISPLAY " + std::string(LAPEDIT_BIN_DIR) +
                                "/lapedit replay " + path + " --out " + dir +
                                "/out --screenshots none > " + dir + "/log.txt 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0);
    std::ifstream in(dir + "/log.txt");
    const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(log.find(": command 3 (set_method): solving "), std::string::npos) << log;
    EXPECT_NE(log.find(" of " + std::to_string(iterations) + ")"), std::string::npos) << log;
    EXPECT_EQ(log.find("command 0 "), std::string::npos) << log;  // short commands: nothing
}

TEST(SpectralBudget, out_of_memory_in_the_spectral_path_is_a_named_solver_error) {
    // Budget and dense limit raised out of the way: the dense matrix of 501,264 vertices is
    // 2 TB, an allocation the kernel refuses at once (nothing is touched).
    if (physical_memory_bytes() > (std::int64_t(1) << 40))
        GTEST_SKIP() << "a machine with more than 1 TiB of memory could allocate it";
    const Mesh mesh = grid(707, 707);
    SpectralOptions options;
    options.count = -1;
    options.method = SpectralMethod::Dense;
    options.max_dense_vertices = 1000000;
    options.budget.max_bytes = std::numeric_limits<std::int64_t>::max();
    options.budget.max_seconds = 1e30;
    try {
        laplacian_eigenpairs(mesh, options);
        FAIL() << "a 2 TB matrix was allocated";
    } catch (const SolverException& e) {
        EXPECT_NE(std::string(e.what()).find("laplacian_eigenpairs: out of memory in the dense "
                                             "eigensolver (501,264 eigenpairs of a "
                                             "501,264-vertex mesh, estimated 8040.6 GB)"),
                  std::string::npos)
            << e.what();
    }
}
