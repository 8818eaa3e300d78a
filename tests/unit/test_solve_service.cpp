// SolveService with a fake solver factory: no CHOLMOD, no geometry, so the same file also builds
// under ThreadSanitizer (tests/tsan: test_solve_service_tsan). Waits are on conditions with a
// generous deadline, never on a sleep being long enough, so a loaded machine or TSan's slowdown
// does not make them flaky.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/solve_service.h"
#include "engine/geometry/core/exceptions.h"

using namespace lapedit;
using namespace std::chrono_literals;

namespace {

// The fakes' structures by name: a StructureKey whose `roi` spells the name (the SolveService
// only compares keys).
StructureKey K(const std::string& name) {
    StructureKey key;
    key.roi.assign(name.begin(), name.end());
    return key;
}

std::string name_of(const StructureKey& key) {
    return std::string(key.roi.begin(), key.roi.end());
}

// Far longer than any test needs; reached only when the code under test is broken.
constexpr auto kDeadline = 60s;

// What the fakes did, owned by the test so it can be read after the service is gone.
struct Counters {
    std::atomic<int> prepares{0}, cancelled_prepares{0}, finished_prepares{0}, solves{0};
    std::atomic<bool> preparing{false};  // a prepare() call is running now
    std::atomic<bool> solving{false};    // a solve() call is running now
    std::atomic<bool> release{false};    // lets a "slow"/"stubborn" preparation, a "held" solve end
};

// Waits until `release` is set (or kDeadline passes).
void wait_for_release(const Counters& c) {
    const auto deadline = std::chrono::steady_clock::now() + kDeadline;
    while (!c.release && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(1ms);
    }
}

// A fake method: positions = targets' first row broadcast to 4 vertices, plus the key's length
// in x, so a result tells which structure and which targets made it. Keys starting with "held"
// solve until the test releases them.
struct FakeSolver : PreparedSolver {
    FakeSolver(std::string key, std::chrono::milliseconds solve_time, Counters* counters)
        : key_(std::move(key)), solve_time_(solve_time), counters_(counters) {}
    MatrixXd solve(const MatrixXd& targets, const MatrixXd*, const SolveValues&) override {
        counters_->solving = true;
        std::this_thread::sleep_for(solve_time_);
        if (key_.rfind("held", 0) == 0) {
            wait_for_release(*counters_);
        }
        ++counters_->solves;
        counters_->solving = false;
        if (targets.rows() == 0) {
            throw InvalidInputException("FakeSolver: no targets");
        }
        MatrixXd X = targets.row(0).replicate(4, 1);
        X.col(0).array() += static_cast<double>(key_.size());
        return X;
    }
    // Keys "mb<N>:..." hold N megabytes (for the cache's byte bound).
    std::int64_t bytes() const override {
        return key_.rfind("mb", 0) == 0 ? std::stoll(key_.substr(2)) << 20 : 0;
    }
    std::string key_;
    std::chrono::milliseconds solve_time_;
    Counters* counters_;
};

// A solver over anchors (keys named "grow", "slowgrow"): it changes them as a correction
// would, up to kMaxChangedAnchors changed since its factorization. Its result says which
// factorization answered: x of the first vertex is the anchor count, y the factored count.
struct GrowSolver : PreparedSolver {
    explicit GrowSolver(std::vector<int> anchors) : factored(anchors), anchors(anchors) {}
    static int changes(std::vector<int> a, std::vector<int> b) {
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        std::vector<int> d;
        std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(),
                                      std::back_inserter(d));
        return static_cast<int>(d.size());
    }
    MatrixXd solve(const MatrixXd&, const MatrixXd*, const SolveValues&) override {
        MatrixXd X = MatrixXd::Zero(4, 3);
        X(0, 0) = static_cast<double>(anchors.size());
        X(0, 1) = static_cast<double>(factored.size());
        return X;
    }
    bool adopt(const StructureKey& key) override {
        if (changes(factored, key.anchors) > kMaxChangedAnchors)
            return false;
        anchors = key.anchors;
        return true;
    }
    int changed_anchors() const override { return changes(factored, anchors); }
    std::vector<int> factored, anchors;
};

// Keys starting with "slow" factor until the test releases them or a newer structure cancels
// them (polling the flag like a real factory between its phases). Keys starting with "stubborn"
// ignore cancellation until released (a factorization inside CHOLMOD). "broken" throws.
struct FakeFactory : SolverFactory {
    FakeFactory(std::chrono::milliseconds solve_time, Counters* counters)
        : solve_time_(solve_time), counters_(counters) {}
    std::unique_ptr<PreparedSolver> prepare(const StructureKey& structure,
                                            const std::atomic<bool>& cancelled) override {
        const std::string key = name_of(structure);
        ++counters_->prepares;
        counters_->preparing = true;
        struct Done {
            Counters* c;
            ~Done() {
                c->preparing = false;
                ++c->finished_prepares;
            }
        } done{counters_};
        if (key == "grow" || key == "slowgrow") {
            if (key == "slowgrow")
                std::this_thread::sleep_for(20ms);
            return std::make_unique<GrowSolver>(structure.anchors);
        }
        if (key.rfind("slow", 0) == 0) {
            const auto deadline = std::chrono::steady_clock::now() + kDeadline;
            while (!counters_->release && std::chrono::steady_clock::now() < deadline) {
                if (cancelled) {
                    ++counters_->cancelled_prepares;
                    return nullptr;
                }
                std::this_thread::sleep_for(1ms);
            }
        }
        if (key.rfind("stubborn", 0) == 0) {
            wait_for_release(*counters_);
        }
        if (key == "broken") {
            throw SolverException("FakeFactory: matrix not positive definite");
        }
        if (key == "oom") {
            throw std::bad_alloc();
        }
        if (key == "odd") {
            throw 42;  // not a std::exception
        }
        return std::make_unique<FakeSolver>(key, solve_time_, counters_);
    }
    std::chrono::milliseconds solve_time_;
    Counters* counters_;
};

struct SolveServiceFixture {
    explicit SolveServiceFixture(std::chrono::milliseconds solve_time = 0ms, size_t cache_size = 4,
                                 std::int64_t cache_bytes = SolveService::default_cache_bytes) {
        service = std::make_unique<SolveService>(
            std::make_unique<FakeFactory>(solve_time, &counters),
            [](const MatrixXd& X) { return MatrixXd::Ones(X.rows(), 3); }, cache_size, cache_bytes);
    }
    Counters counters;                      // outlives the service (declared first)
    std::unique_ptr<SolveService> service;  // its worker is joined before counters go
};

MatrixXd target(double x) {
    return MatrixXd::Constant(1, 3, x);
}

// Polls `done` until it holds or kDeadline passes; true if it held.
bool eventually(const std::function<bool()>& done) {
    const auto deadline = std::chrono::steady_clock::now() + kDeadline;
    while (!done()) {
        if (std::chrono::steady_clock::now() > deadline) {
            return false;
        }
        std::this_thread::sleep_for(1ms);
    }
    return true;
}

// Sets c.release once `s` is being destroyed: wait() returns when the destructor has set its stop
// flag, and the destructor is then joining a worker that is held until the release, so `s` is
// still whole while wait() runs.
std::thread release_when_stopping(SolveService* s, Counters& c) {
    return std::thread([s, &c] {
        s->wait(UINT64_MAX);
        c.release = true;
    });
}

bool preparing(const SolveService& s) {
    return s.status().phase == SolveStatus::Phase::Preparing;
}

// Drains take_commits() until `count` results came (or kDeadline passed).
std::vector<std::shared_ptr<const SolveResult>> take_commits(SolveService& s, size_t count) {
    std::vector<std::shared_ptr<const SolveResult>> results;
    eventually([&] {
        auto more = s.take_commits();
        results.insert(results.end(), more.begin(), more.end());
        return results.size() >= count;
    });
    return results;
}

}  // namespace

TEST(SolveService, result_carries_positions_normals_and_sequence) {
    SolveServiceFixture f;
    const uint64_t seq = f.service->post(K("key"), target(2.0));
    const auto result = f.service->wait(seq);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->seq, seq);
    EXPECT_TRUE(result->error.empty());
    EXPECT_EQ(result->positions(0, 0), 2.0 + 3);
    EXPECT_EQ(result->normals.rows(), 4);
}

TEST(SolveService, a_storm_of_drags_coalesces_and_the_last_one_wins) {
    // 200 posts take well under a millisecond each even under TSan; with 20 ms per solve, 50
    // solves would need the posting loop to last a second.
    SolveServiceFixture f(20ms);
    uint64_t last = 0;
    for (int i = 1; i <= 200; ++i) {
        last = f.service->post(K("drag"), target(i));
    }
    const auto result = f.service->wait(last);
    EXPECT_EQ(result->seq, last);
    EXPECT_EQ(result->positions(0, 1), 200.0);
    EXPECT_LT(f.counters.solves.load(), 50) << "requests were not coalesced";
    EXPECT_EQ(f.service->prepare_count(), 1) << "moving a handle must not prepare again";
}

TEST(SolveService, take_newer_never_returns_a_stale_result) {
    SolveServiceFixture f;
    const uint64_t a = f.service->post(K("k"), target(1));
    f.service->wait(a);
    EXPECT_TRUE(f.service->take_newer(0));
    EXPECT_FALSE(f.service->take_newer(a)) << "the same result is not newer than itself";
    const uint64_t b = f.service->post(K("k"), target(2));
    f.service->wait(b);
    const auto r = f.service->take_newer(a);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->seq, b);
}

TEST(SolveService, a_new_structure_cancels_a_preparation_in_flight) {
    SolveServiceFixture f;
    f.service->post(K("slow-structure"), target(1));
    ASSERT_TRUE(eventually([&] { return preparing(*f.service); }));
    const uint64_t seq = f.service->post(K("fast"), target(7));
    const auto result = f.service->wait(seq);
    EXPECT_EQ(result->seq, seq);
    EXPECT_EQ(name_of(result->structure_key), "fast");
    EXPECT_EQ(f.counters.cancelled_prepares.load(), 1);
}

TEST(SolveService, structures_are_cached_and_reused) {
    SolveServiceFixture f;
    f.service->wait(f.service->post(K("a"), target(1)));
    f.service->wait(f.service->post(K("b"), target(1)));
    f.service->wait(f.service->post(K("a"), target(2)));
    EXPECT_EQ(f.service->prepare_count(), 2);
}

TEST(SolveService, the_cache_is_bounded_in_bytes_not_entries) {
    // Room for two 100 MB structures: preparing a third first evicts the least recent.
    SolveServiceFixture f(0ms, 4, std::int64_t(250) << 20);
    f.service->wait(f.service->post(K("mb100:a"), target(1)));
    f.service->wait(f.service->post(K("mb100:b"), target(1)));
    f.service->wait(f.service->post(K("mb100:c"), target(1)));
    EXPECT_EQ(f.service->prepare_count(), 3);
    f.service->wait(f.service->post(K("mb100:b"), target(2)));
    EXPECT_EQ(f.service->prepare_count(), 3) << "b is still cached";
    f.service->wait(f.service->post(K("mb100:a"), target(2)));
    EXPECT_EQ(f.service->prepare_count(), 4) << "a was evicted for c";
    // A structure larger than the whole bound is kept while it is the one in use.
    f.service->wait(f.service->post(K("mb900:big"), target(1)));
    f.service->wait(f.service->post(K("mb900:big"), target(2)));
    EXPECT_EQ(f.service->prepare_count(), 5);
    // Preparing another structure first makes room for one as large as the largest cached
    // (its size is unknown until built): the 900 MB one goes; the small ones then share the
    // cache up to the entry bound.
    for (const char* key : {"s1", "s2", "s3", "s1"})
        f.service->wait(f.service->post(K(key), target(1)));
    EXPECT_EQ(f.service->prepare_count(), 8) << "s1..s3 prepared once each";
    f.service->wait(f.service->post(K("mb900:big"), target(3)));
    EXPECT_EQ(f.service->prepare_count(), 9) << "big was evicted";
}

TEST(SolveService, errors_are_reported_not_thrown) {
    SolveServiceFixture f;
    auto r = f.service->wait(f.service->post(K("broken"), target(1)));
    EXPECT_NE(r->error.find("not positive definite"), std::string::npos) << r->error;
    EXPECT_EQ(r->positions.size(), 0);
    r = f.service->wait(f.service->post(K("ok"), MatrixXd(0, 3)));
    EXPECT_NE(r->error.find("no targets"), std::string::npos);
    r = f.service->wait(f.service->post(K("ok"), target(3)));
    EXPECT_TRUE(r->error.empty()) << "the service recovers after an error";
}

TEST(SolveService, out_of_memory_and_any_other_exception_become_the_requests_error) {
    // An exception that left the worker thread would end the process: std::bad_alloc and
    // anything else thrown must become an error of the request that caused it.
    SolveServiceFixture f;
    std::atomic<bool> called{false};
    SolveRequest request;
    request.structure_key = K("oom");
    request.targets = target(1);
    request.on_done = [&](const std::shared_ptr<const SolveResult>& r) {
        called = r->error == "out of memory";
    };
    const uint64_t seq = f.service->post_commit(std::move(request));
    auto r = f.service->wait(seq);
    EXPECT_EQ(r->error, "out of memory");
    EXPECT_TRUE(r->commit);
    r = f.service->wait(f.service->post(K("odd"), target(1)));
    EXPECT_EQ(r->error, "unknown error");
    r = f.service->wait(f.service->post(K("ok"), target(3)));
    EXPECT_TRUE(r->error.empty()) << "the service goes on";
    const auto commits = f.service->take_commits();
    ASSERT_EQ(commits.size(), 1u);
    EXPECT_EQ(commits[0]->seq, seq);
    EXPECT_TRUE(eventually([&] { return called.load(); })) << "on_done saw the error";
}

TEST(SolveService, a_commit_starts_where_its_initial_source_says_after_it_returns) {
    SolveServiceFixture f;
    std::atomic<bool> asked{false};
    SolveRequest request;
    request.structure_key = K("ok");
    request.targets = target(2);
    request.initial_source = [&] {
        asked = true;
        return std::make_shared<const MatrixXd>(MatrixXd::Zero(4, 3));
    };
    const auto r = f.service->wait(f.service->post_commit(std::move(request)));
    EXPECT_TRUE(asked);
    EXPECT_TRUE(r->error.empty());
}

TEST(SolveService, the_ui_thread_is_not_blocked_while_a_long_preparation_runs) {
    SolveServiceFixture f;
    f.service->post(K("slow-big"), target(1));
    ASSERT_TRUE(eventually([&] { return f.counters.preparing.load(); }));
    // A frame loop: post a drag, poll for a result, read the status. The preparation does not
    // end before the test releases it, so a frame that waited on it would never return; the
    // time bound leaves room for a thread descheduled on a loaded machine under TSan.
    std::chrono::duration<double, std::milli> worst{0};
    for (int frame = 0; frame < 50; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        f.service->post(K("slow-big"), target(frame));
        f.service->take_newer(0);
        f.service->status();
        worst = std::max(worst, std::chrono::duration<double, std::milli>(
                                    std::chrono::steady_clock::now() - start));
        ASSERT_TRUE(f.counters.preparing) << "frame " << frame << " ran after the preparation";
        std::this_thread::sleep_for(2ms);
    }
    EXPECT_LT(worst.count(), 250.0);
    EXPECT_TRUE(preparing(*f.service));
    EXPECT_EQ(f.counters.finished_prepares.load(), 0);
    EXPECT_FALSE(f.service->take_newer(0)) << "nothing can be published before the preparation";
}

TEST(SolveService, shuts_down_cleanly_with_work_in_flight) {
    for (int i = 0; i < 5; ++i) {
        SolveServiceFixture f(2ms);
        f.service->post(K("slow-x"), target(1));
        for (int k = 0; k < 20; ++k) {
            f.service->post(K("drag"), target(k));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(i));
        const auto start = std::chrono::steady_clock::now();
        f.service.reset();  // must neither hang nor crash
        EXPECT_LT(std::chrono::steady_clock::now() - start, 1500ms);
    }
}

TEST(SolveService, destruction_waits_for_a_preparation_that_ignores_cancellation) {
    SolveServiceFixture f(1ms);
    f.service->post(K("stubborn"), target(1));
    ASSERT_TRUE(eventually([&] { return f.counters.preparing.load(); }));
    for (int k = 0; k < 20; ++k) {
        f.service->post(K("drag"), target(k));  // makes the stubborn preparation stale
    }
    std::thread releaser = release_when_stopping(f.service.get(), f.counters);
    f.service.reset();
    releaser.join();
    // The worker was joined, so the preparation had ended; its solver was not used and the
    // queued drags were not started.
    EXPECT_EQ(f.counters.finished_prepares.load(), 1);
    EXPECT_FALSE(f.counters.preparing);
    EXPECT_EQ(f.counters.solves.load(), 0);
}

TEST(SolveService, destruction_while_a_solve_runs_waits_for_it) {
    SolveServiceFixture f;
    f.service->post(K("held"), target(1));
    ASSERT_TRUE(eventually([&] { return f.counters.solving.load(); }));
    f.service->post(K("held"), target(2));  // queued behind the running solve
    std::thread releaser = release_when_stopping(f.service.get(), f.counters);
    f.service.reset();
    releaser.join();
    EXPECT_FALSE(f.counters.solving);
    EXPECT_EQ(f.counters.solves.load(), 1) << "the queued preview must not start after stop";
}

TEST(SolveService, commits_are_never_dropped_and_come_in_order) {
    SolveServiceFixture f(2ms);
    std::vector<uint64_t> commits;
    for (int i = 0; i < 10; ++i) {
        f.service->post(K("k"), target(100 + i));  // previews in between may be dropped
        commits.push_back(f.service->post_commit(K("k"), target(i)));
    }
    f.service->wait(commits.back());
    const auto results = take_commits(*f.service, commits.size());
    ASSERT_EQ(results.size(), commits.size());
    for (size_t i = 0; i < commits.size(); ++i) {
        EXPECT_EQ(results[i]->seq, commits[i]);
        EXPECT_TRUE(results[i]->commit);
        EXPECT_EQ(results[i]->positions(0, 1), double(i));
    }
}

TEST(SolveService, a_preview_does_not_cancel_a_commits_preparation) {
    SolveServiceFixture f;
    const uint64_t c = f.service->post_commit(K("slow-commit"), target(5));
    ASSERT_TRUE(eventually([&] { return preparing(*f.service); }));
    f.service->post(K("other"), target(1));
    // A wrong cancellation is already visible to the factory, which checks it first.
    f.counters.release = true;
    f.service->wait(c);
    auto commits = f.service->take_commits();
    ASSERT_EQ(commits.size(), 1u);
    EXPECT_TRUE(commits[0]->error.empty()) << commits[0]->error;
    EXPECT_EQ(commits[0]->positions(0, 1), 5.0);
    EXPECT_EQ(f.counters.cancelled_prepares.load(), 0);
}

// The UI thread posts previews and commits across three structures (cache of two, so some are
// prepared again) and polls take_newer/take_commits/status every frame while the worker
// publishes, and a replay-like thread blocks in wait(). Every result read must be complete and
// belong to the request of its sequence number; TSan checks the hand-over itself.
TEST(SolveService, the_ui_polls_while_the_worker_publishes) {
    SolveServiceFixture f(0ms, 2);
    const std::vector<std::string> keys = {"a", "bb", "ccc"};
    std::map<uint64_t, std::pair<std::string, double>> posted;  // seq -> key, target
    std::vector<uint64_t> commit_seqs;
    std::atomic<uint64_t> last_commit{0};
    std::atomic<bool> done{false};
    std::atomic<int> waiter_bad{0}, waiter_calls{0};

    std::thread waiter([&] {
        while (!done) {
            const uint64_t s = last_commit;
            if (s == 0) {
                std::this_thread::yield();
                continue;
            }
            const auto r = f.service->wait(s);
            ++waiter_calls;
            // Read the whole result, as replay would: x - y is the key's length for every row.
            if (!r || r->seq < s || !r->error.empty() || r->positions.rows() != 4 ||
                ((r->positions.col(0) - r->positions.col(1)).array() !=
                 double(name_of(r->structure_key).size()))
                    .any()) {
                ++waiter_bad;
            }
        }
    });

    uint64_t seen = 0;
    int bad_result = 0, bad_order = 0, bad_status = 0, newer = 0, prepares = 0;
    std::vector<std::shared_ptr<const SolveResult>> commits;
    auto check = [&](const SolveResult& r) {
        const auto it = posted.find(r.seq);
        if (it == posted.end() || name_of(r.structure_key) != it->second.first ||
            !r.error.empty() || r.positions.rows() != 4 || r.normals.rows() != 4 ||
            r.positions(3, 1) != it->second.second ||
            r.positions(3, 0) != it->second.second + double(name_of(r.structure_key).size())) {
            ++bad_result;
        }
    };
    for (int frame = 0; frame < 1500; ++frame) {
        const std::string& key = keys[(frame / 100) % keys.size()];
        const double x = frame;
        const bool commit = frame % 25 == 24;
        const uint64_t seq =
            commit ? f.service->post_commit(K(key), target(x)) : f.service->post(K(key), target(x));
        posted[seq] = {key, x};
        if (commit) {
            commit_seqs.push_back(seq);
            last_commit = seq;
        }
        if (const auto r = f.service->take_newer(seen)) {
            if (r->seq <= seen) {
                ++bad_order;
            }
            seen = r->seq;
            ++newer;
            check(*r);
        }
        for (const auto& r : f.service->take_commits()) {
            commits.push_back(r);
        }
        const SolveStatus s = f.service->status();
        if (s.phase != SolveStatus::Phase::Idle && s.seq > seq) {
            ++bad_status;  // the worker cannot be on a request not posted yet
        }
        const int p = f.service->prepare_count();
        if (p < prepares) {
            ++bad_status;
        }
        prepares = p;
        if (frame % 4 == 0) {
            std::this_thread::sleep_for(100us);
        }
    }
    const uint64_t last = f.service->post(K(keys[0]), target(-1));
    posted[last] = {keys[0], -1};
    const auto final_result = f.service->wait(last);
    done = true;
    waiter.join();

    ASSERT_TRUE(final_result);
    EXPECT_EQ(final_result->seq, last);
    check(*final_result);
    EXPECT_EQ(bad_order, 0);
    EXPECT_EQ(bad_status, 0);
    EXPECT_GT(newer, 0);
    EXPECT_EQ(waiter_bad.load(), 0);
    EXPECT_GT(waiter_calls.load(), 0);
    const auto rest = take_commits(*f.service, commit_seqs.size() - commits.size());
    commits.insert(commits.end(), rest.begin(), rest.end());
    ASSERT_EQ(commits.size(), commit_seqs.size());
    for (size_t i = 0; i < commits.size(); ++i) {
        EXPECT_EQ(commits[i]->seq, commit_seqs[i]);
        EXPECT_TRUE(commits[i]->commit);
        check(*commits[i]);
    }
    EXPECT_EQ(bad_result, 0);
    EXPECT_GT(f.service->prepare_count(), 3) << "the cache of two must have evicted";
}

// Two threads post at once (the UI and, say, a command runner): sequence numbers are unique,
// every commit is solved once, in the order of its sequence number, with its own targets.
TEST(SolveService, posts_from_two_threads_get_unique_sequences_and_every_commit) {
    SolveServiceFixture f(0ms);
    struct Posted {
        std::vector<std::pair<uint64_t, double>> previews, commits;
    };
    Posted left, right;
    auto poster = [&](Posted& out, const std::string& key, double base) {
        for (int i = 0; i < 300; ++i) {
            const double x = base + i;
            if (i % 10 == 9) {
                out.commits.emplace_back(f.service->post_commit(K(key), target(x)), x);
            } else {
                out.previews.emplace_back(f.service->post(K(key), target(x)), x);
            }
        }
    };
    std::thread t1(poster, std::ref(left), "left", 0.0);
    std::thread t2(poster, std::ref(right), "right", 1000.0);
    t1.join();
    t2.join();

    std::set<uint64_t> seqs;
    std::map<uint64_t, double> commit_target;
    for (const Posted* p : {&left, &right}) {
        for (const auto& [s, x] : p->previews) {
            seqs.insert(s);
        }
        for (const auto& [s, x] : p->commits) {
            seqs.insert(s);
            commit_target[s] = x;
        }
    }
    EXPECT_EQ(seqs.size(), 600u) << "sequence numbers must be unique";
    f.service->wait(*seqs.rbegin());
    const auto results = take_commits(*f.service, commit_target.size());
    ASSERT_EQ(results.size(), commit_target.size());
    auto expected = commit_target.begin();
    for (const auto& r : results) {
        EXPECT_EQ(r->seq, expected->first);
        ASSERT_TRUE(r->error.empty()) << r->error;
        EXPECT_EQ(r->positions(0, 1), expected->second);
        ++expected;
    }
}

// Commits are collected on one thread in a tight loop while another posts them and the worker
// publishes them: each arrives once, in order, with its own targets.
TEST(SolveService, commits_are_taken_while_the_worker_publishes_them) {
    SolveServiceFixture f;
    constexpr int kCommits = 300;
    std::vector<std::shared_ptr<const SolveResult>> taken;
    std::thread collector([&] {
        const auto deadline = std::chrono::steady_clock::now() + kDeadline;
        while (taken.size() < size_t(kCommits) && std::chrono::steady_clock::now() < deadline) {
            for (auto& r : f.service->take_commits()) {
                taken.push_back(std::move(r));
            }
        }
    });
    std::vector<uint64_t> seqs;
    for (int i = 0; i < kCommits; ++i) {
        seqs.push_back(f.service->post_commit(K("k"), target(i)));
        f.service->post(K("k"), target(-i));
    }
    collector.join();
    ASSERT_EQ(taken.size(), seqs.size());
    for (int i = 0; i < kCommits; ++i) {
        EXPECT_EQ(taken[i]->seq, seqs[i]);
        ASSERT_TRUE(taken[i]->error.empty()) << taken[i]->error;
        EXPECT_EQ(taken[i]->positions(0, 1), double(i));
    }
}

// Anchors added one by one past the correction's bound: the structure at half the bound is
// factored in the background and taken over where the bound is passed, corrected to that
// request's anchors; never a preparation on the worker after the first. Where it takes over
// depends on the requests alone: the same factorizations answer however fast the background
// one is (grow: at once; slowgrow: 20 ms, so requests posted at once wait for it).
TEST(SolveService, anchors_past_the_correction_bound_take_over_a_background_factorization) {
    for (const char* name : {"grow", "slowgrow"}) {
        SCOPED_TRACE(name);
        SolveServiceFixture f;
        StructureKey key = K(name);
        const int count = 2 * kMaxChangedAnchors + 6;
        uint64_t last = 0;
        for (int i = 0; i < count; ++i) {
            key.anchors.push_back(i);
            last = f.service->post_commit(key, target(i));
            f.service->post(key, target(i));  // a drag between the clicks
        }
        const auto result = f.service->wait(last);
        ASSERT_TRUE(result);
        ASSERT_TRUE(result->error.empty()) << result->error;
        // Factored at 1, then in the background at 17 (taken at 34), 34 (taken at 50), 50
        // (taken at 67) and 67 (still running or unused): the last answer is 50's.
        EXPECT_EQ(result->positions(0, 0), count);
        EXPECT_EQ(result->positions(0, 1), 50);
        EXPECT_EQ(f.service->prepare_count(), 1);
        EXPECT_EQ(f.service->background_count(), 4);
        const SolvePathCounts paths = f.service->path_counts();
        EXPECT_EQ(paths.commits(StructurePath::Prepared), 1);
        EXPECT_EQ(paths.commits(StructurePath::Swapped), 3);
        EXPECT_EQ(paths.commits(StructurePath::Prepared) + paths.commits(StructurePath::Corrected) +
                      paths.commits(StructurePath::Swapped),
                  count);
        f.service.reset();  // joins the last background factorization
        EXPECT_EQ(f.counters.prepares, 5);
    }
}

namespace {

// A factory whose analyse() blocks until released, and records what it was asked.
struct GatedAnalysis : SolverFactory {
    struct State {
        std::mutex mutex;
        std::condition_variable cv;
        bool entered = false, released = false, ended = false;
        StructureKey key;
        int calls = 0;
    };
    std::shared_ptr<State> state = std::make_shared<State>();
    std::unique_ptr<PreparedSolver> prepare(const StructureKey&,
                                            const std::atomic<bool>&) override {
        return nullptr;
    }
    void analyse(const StructureKey& key, const std::atomic<bool>& cancelled) override {
        std::unique_lock lock(state->mutex);
        state->key = key;
        ++state->calls;
        state->entered = true;
        state->cv.notify_all();
        state->cv.wait(lock, [&] { return state->released; });
        EXPECT_TRUE(cancelled);  // the service went while it waited
        state->ended = true;
        state->cv.notify_all();
    }
};

TEST(SolveServiceOpen, analyses_a_least_squares_key_with_a_placeholder_and_never_blocks) {
    auto factory = std::make_unique<GatedAnalysis>();
    const auto state = factory->state;
    {
        SolveService service(std::move(factory), nullptr);
        StructureKey key;
        key.method = EditingMethod::LeastSquares;
        service.open(key);
        std::unique_lock lock(state->mutex);
        ASSERT_TRUE(
            state->cv.wait_for(lock, std::chrono::seconds(30), [&] { return state->entered; }));
        EXPECT_EQ(state->key.anchors, std::vector<int>{0});
        EXPECT_EQ(state->key.method, EditingMethod::LeastSquares);
    }  // destroyed while the analysis is blocked: the destructor does not wait for it
    std::unique_lock lock(state->mutex);
    EXPECT_FALSE(state->ended);
    state->released = true;
    state->cv.notify_all();
    ASSERT_TRUE(state->cv.wait_for(lock, std::chrono::seconds(30), [&] { return state->ended; }));
    EXPECT_EQ(state->calls, 1);
}

TEST(SolveServiceOpen, other_methods_are_not_analysed) {
    auto factory = std::make_unique<GatedAnalysis>();
    const auto state = factory->state;
    state->released = true;
    SolveService service(std::move(factory), nullptr);
    for (const EditingMethod m : {EditingMethod::Hard, EditingMethod::Bilaplacian,
                                  EditingMethod::Arap, EditingMethod::Roi}) {
        StructureKey key;
        key.method = m;
        service.open(key);
    }
    EXPECT_EQ(service.wait_opened(), 0.0);
    std::lock_guard lock(state->mutex);
    EXPECT_EQ(state->calls, 0);
}

}  // namespace
