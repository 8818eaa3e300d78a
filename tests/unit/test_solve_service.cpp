#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "engine/edit/solve_service.h"
#include "engine/geometry/exceptions.h"

using namespace lapedit;
using namespace std::chrono_literals;

namespace {

// A fake method: positions = targets' first row broadcast to 4 vertices, plus the key's length
// in x, so a result tells which structure and which targets made it.
struct FakeSolver : PreparedSolver {
    explicit FakeSolver(std::string key, std::chrono::milliseconds solve_time,
                        std::atomic<int>* solves)
        : key_(std::move(key)), solve_time_(solve_time), solves_(solves) {}
    MatrixXd solve(const MatrixXd& targets, const MatrixXd*) override {
        std::this_thread::sleep_for(solve_time_);
        ++*solves_;
        if (targets.rows() == 0)
            throw InvalidInputException("FakeSolver: no targets");
        MatrixXd X = targets.row(0).replicate(4, 1);
        X.col(0).array() += static_cast<double>(key_.size());
        return X;
    }
    std::string key_;
    std::chrono::milliseconds solve_time_;
    std::atomic<int>* solves_;
};

struct FakeFactory : SolverFactory {
    std::unique_ptr<PreparedSolver> prepare(const std::string& key,
                                            const std::atomic<bool>& cancelled) override {
        ++prepares;
        // "slow" keys take long to factor, polling the cancellation flag like a real factory
        // between its phases.
        const auto deadline =
            std::chrono::steady_clock::now() + (key.rfind("slow", 0) == 0 ? 2s : 0s);
        while (std::chrono::steady_clock::now() < deadline) {
            if (cancelled) {
                ++cancelled_prepares;
                return nullptr;
            }
            std::this_thread::sleep_for(1ms);
        }
        if (key == "broken")
            throw SolverException("FakeFactory: matrix not positive definite");
        return std::make_unique<FakeSolver>(key, solve_time, solves);
    }
    std::atomic<int> prepares{0}, cancelled_prepares{0};
    std::chrono::milliseconds solve_time{0};
    std::atomic<int>* solves = nullptr;
};

struct Fixture {
    explicit Fixture(std::chrono::milliseconds solve_time = 0ms) {
        auto f = std::make_unique<FakeFactory>();
        f->solve_time = solve_time;
        f->solves = &solves;
        factory = f.get();
        service = std::make_unique<SolveService>(
            std::move(f), [](const MatrixXd& X) { return MatrixXd::Ones(X.rows(), 3); });
    }
    std::atomic<int> solves{0};
    FakeFactory* factory;
    std::unique_ptr<SolveService> service;
};

MatrixXd target(double x) {
    return MatrixXd::Constant(1, 3, x);
}

}  // namespace

TEST(SolveService, result_carries_positions_normals_and_sequence) {
    Fixture f;
    const uint64_t seq = f.service->post("key", target(2.0));
    const auto result = f.service->wait(seq);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->seq, seq);
    EXPECT_TRUE(result->error.empty());
    EXPECT_EQ(result->positions(0, 0), 2.0 + 3);
    EXPECT_EQ(result->normals.rows(), 4);
}

TEST(SolveService, a_storm_of_drags_coalesces_and_the_last_one_wins) {
    Fixture f(5ms);
    uint64_t last = 0;
    for (int i = 1; i <= 200; ++i)
        last = f.service->post("drag", target(i));
    const auto result = f.service->wait(last);
    EXPECT_EQ(result->seq, last);
    EXPECT_EQ(result->positions(0, 1), 200.0);
    EXPECT_LT(f.solves.load(), 50) << "requests were not coalesced";
    EXPECT_EQ(f.service->prepare_count(), 1) << "moving a handle must not prepare again";
}

TEST(SolveService, take_newer_never_returns_a_stale_result) {
    Fixture f;
    const uint64_t a = f.service->post("k", target(1));
    f.service->wait(a);
    EXPECT_TRUE(f.service->take_newer(0));
    EXPECT_FALSE(f.service->take_newer(a)) << "the same result is not newer than itself";
    const uint64_t b = f.service->post("k", target(2));
    f.service->wait(b);
    const auto r = f.service->take_newer(a);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->seq, b);
}

TEST(SolveService, a_new_structure_cancels_a_preparation_in_flight) {
    Fixture f;
    f.service->post("slow-structure", target(1));
    while (f.service->status().phase != SolveStatus::Phase::Preparing)
        std::this_thread::sleep_for(1ms);
    const uint64_t seq = f.service->post("fast", target(7));
    const auto result = f.service->wait(seq);
    EXPECT_EQ(result->seq, seq);
    EXPECT_EQ(result->structure_key, "fast");
    EXPECT_EQ(f.factory->cancelled_prepares.load(), 1);
}

TEST(SolveService, structures_are_cached_and_reused) {
    Fixture f;
    f.service->wait(f.service->post("a", target(1)));
    f.service->wait(f.service->post("b", target(1)));
    f.service->wait(f.service->post("a", target(2)));
    EXPECT_EQ(f.service->prepare_count(), 2);
}

TEST(SolveService, errors_are_reported_not_thrown) {
    Fixture f;
    auto r = f.service->wait(f.service->post("broken", target(1)));
    EXPECT_NE(r->error.find("not positive definite"), std::string::npos) << r->error;
    EXPECT_EQ(r->positions.size(), 0);
    r = f.service->wait(f.service->post("ok", MatrixXd(0, 3)));
    EXPECT_NE(r->error.find("no targets"), std::string::npos);
    r = f.service->wait(f.service->post("ok", target(3)));
    EXPECT_TRUE(r->error.empty()) << "the service recovers after an error";
}

TEST(SolveService, the_ui_thread_is_not_blocked_while_a_long_preparation_runs) {
    Fixture f;
    f.service->post("slow-big", target(1));
    while (f.service->status().phase != SolveStatus::Phase::Preparing)
        std::this_thread::sleep_for(1ms);
    // A frame loop: post a drag, poll for a result, read the status. None may wait on the
    // preparation (2 s); the bound is generous for a loaded machine, two orders below it.
    std::chrono::duration<double, std::milli> worst{0};
    for (int frame = 0; frame < 50; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        f.service->post("slow-big", target(frame));
        f.service->take_newer(0);
        f.service->status();
        worst = std::max(worst, std::chrono::duration<double, std::milli>(
                                    std::chrono::steady_clock::now() - start));
        std::this_thread::sleep_for(2ms);
    }
    EXPECT_LT(worst.count(), 20.0);
    EXPECT_EQ(f.service->status().phase, SolveStatus::Phase::Preparing);
}

TEST(SolveService, shuts_down_cleanly_with_work_in_flight) {
    for (int i = 0; i < 5; ++i) {
        Fixture f(2ms);
        f.service->post("slow-x", target(1));
        for (int k = 0; k < 20; ++k)
            f.service->post("drag", target(k));
        std::this_thread::sleep_for(std::chrono::milliseconds(i));
        const auto start = std::chrono::steady_clock::now();
        f.service.reset();  // must neither hang nor crash
        EXPECT_LT(std::chrono::steady_clock::now() - start, 1500ms);
    }
}

TEST(SolveService, commits_are_never_dropped_and_come_in_order) {
    Fixture f(2ms);
    std::vector<uint64_t> commits;
    for (int i = 0; i < 10; ++i) {
        f.service->post("k", target(100 + i));  // previews in between may be dropped
        commits.push_back(f.service->post_commit("k", target(i)));
    }
    f.service->wait(commits.back());
    std::vector<std::shared_ptr<const SolveResult>> results;
    while (results.size() < commits.size()) {
        auto more = f.service->take_commits();
        results.insert(results.end(), more.begin(), more.end());
        if (more.empty())
            std::this_thread::sleep_for(1ms);
    }
    ASSERT_EQ(results.size(), commits.size());
    for (size_t i = 0; i < commits.size(); ++i) {
        EXPECT_EQ(results[i]->seq, commits[i]);
        EXPECT_TRUE(results[i]->commit);
        EXPECT_EQ(results[i]->positions(0, 1), double(i));
    }
}

TEST(SolveService, a_preview_does_not_cancel_a_commits_preparation) {
    Fixture f;
    const uint64_t c = f.service->post_commit("slow-commit", target(5));
    while (f.service->status().phase != SolveStatus::Phase::Preparing)
        std::this_thread::sleep_for(1ms);
    f.service->post("other", target(1));
    f.service->wait(c);
    auto commits = f.service->take_commits();
    ASSERT_EQ(commits.size(), 1u);
    EXPECT_TRUE(commits[0]->error.empty()) << commits[0]->error;
    EXPECT_EQ(f.factory->cancelled_prepares.load(), 0);
}
