// Factor and solve timings of the sparse Cholesky backends, for the figures in docs/solvers.md.
// A program that prints numbers; it asserts nothing.
//
//   build/tests/bench/bench_factorization --benchmark_filter=solve
//
// Systems (from the mesh topology, tests/unit/spd_systems.h), on icospheres of subdivision
// 5, 7, 8 (10K, 164K, 655K vertices):
//   lap  uniform graph Laplacian D − W + 1e-2 I (1-ring pattern)
//   nrm  least-squares editing normal matrix LᵀL + SᵀS, L = I − D⁻¹W, 16 anchors (2-ring)
// Each figure is repeated; read the `_min` rows (other builds share the two cores).

#include <algorithm>
#include <map>
#include <memory>
#include <numeric>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/spd_systems.h"

using namespace lapedit;

namespace {

enum SystemKind { Laplacian = 0, Normal = 1 };

const SparseMatrix& system(int subdivisions, int kind) {
    static std::map<std::pair<int, int>, std::unique_ptr<SparseMatrix>> cache;
    auto& slot = cache[{subdivisions, kind}];
    if (!slot) {
        const Mesh m = icosphere(subdivisions);
        slot = std::make_unique<SparseMatrix>(
            kind == Laplacian
                ? test::graph_laplacian(m, 1e-2)
                : test::editing_normal_matrix(m, test::spread_ids(m.num_vertices(), 16), 1.0));
    }
    return *slot;
}

// One factorization per (backend, system), shared by the solve benchmarks.
const Factorization& factored(SolverBackend backend, int subdivisions, int kind) {
    static std::map<std::tuple<int, int, int>, std::unique_ptr<Factorization>> cache;
    auto& slot = cache[{static_cast<int>(backend), subdivisions, kind}];
    if (!slot) {
        slot = std::make_unique<Factorization>(backend);
        slot->compute(system(subdivisions, kind));
    }
    return *slot;
}

double min_of(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

void label(benchmark::State& state, SolverBackend backend, int s, int kind,
           const std::string& prefix = "") {
    const SparseMatrix& A = system(s, kind);
    state.SetLabel(prefix + to_string(backend) + (kind == Laplacian ? " lap" : " nrm") +
                   " n=" + std::to_string(A.rows()));
}

// args: backend, subdivisions, system kind
void BM_factor(benchmark::State& state) {
    const auto backend = static_cast<SolverBackend>(state.range(0));
    const int s = static_cast<int>(state.range(1)), kind = static_cast<int>(state.range(2));
    const SparseMatrix& A = system(s, kind);
    long long nnz = 0;
    for (auto _ : state) {
        Factorization f(backend);
        f.compute(A);
        nnz = f.factor_nonzeros();
        benchmark::DoNotOptimize(nnz);
    }
    state.counters["nnzL"] = static_cast<double>(nnz);
    label(state, backend, s, kind);
}

// Numeric factorization only (a new constraint weight, same pattern).
void BM_refactor(benchmark::State& state) {
    const auto backend = static_cast<SolverBackend>(state.range(0));
    const int s = static_cast<int>(state.range(1)), kind = static_cast<int>(state.range(2));
    const SparseMatrix& A = system(s, kind);
    Factorization f(backend);
    f.compute(A);
    for (auto _ : state)
        f.refactor(A);
    label(state, backend, s, kind);
}

// args: backend, subdivisions, system kind, kernel; 3 right-hand sides (x, y, z).
void BM_solve3(benchmark::State& state) {
    const auto backend = static_cast<SolverBackend>(state.range(0));
    const int s = static_cast<int>(state.range(1)), kind = static_cast<int>(state.range(2));
    const auto kernel = static_cast<SolveKernel>(state.range(3));
    const Factorization& f = factored(backend, s, kind);
    std::srand(1);
    const MatrixXd B = MatrixXd::Random(f.rows(), 3);
    for (auto _ : state) {
        MatrixXd X = f.solve(B, kernel);
        benchmark::DoNotOptimize(X.data());
    }
    // Forward and backward sweep each stream the factor once.
    state.counters["GB/s"] = benchmark::Counter(2.0 * static_cast<double>(f.factor_bytes()),
                                                benchmark::Counter::kIsIterationInvariantRate,
                                                benchmark::Counter::kIs1000);
    state.counters["MB_L"] = static_cast<double>(f.factor_bytes()) / 1e6;
    label(state, backend, s, kind, std::string(to_string(kernel)) + " ");
}

// Adding and removing a soft anchor by rank-1 update/downdate (CHOLMOD only).
void BM_update_diagonal(benchmark::State& state) {
    const int s = static_cast<int>(state.range(0)), kind = static_cast<int>(state.range(1));
    Factorization f(SolverBackend::Cholmod);
    f.compute(system(s, kind));
    const int row = f.rows() / 3;
    // The first update converts the supernodal factor to simplicial LDLᵀ once (O(nnz L)).
    f.update_diagonal(row, 1.0);
    f.update_diagonal(row, -1.0);
    for (auto _ : state) {
        f.update_diagonal(row, 1.0);
        f.update_diagonal(row, -1.0);
    }
    state.counters["per_update"] = benchmark::Counter(
        2.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
    label(state, SolverBackend::Cholmod, s, kind);
}

// Reference: read bandwidth of this machine (sum of a 512 MB array with independent partial
// sums, so the adds are not what limits it), 1 or 2 threads.
double sum_range(const double* a, size_t n) {
    double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        for (int k = 0; k < 8; ++k)
            s[k] += a[i + k];
    }
    for (; i < n; ++i)
        s[0] += a[i];
    return s[0] + s[1] + s[2] + s[3] + s[4] + s[5] + s[6] + s[7];
}

void BM_memory_read(benchmark::State& state) {
    const int threads = static_cast<int>(state.range(0));
    static std::vector<double> data(64 << 20, 1.0);
    for (auto _ : state) {
        std::vector<double> sums(threads, 0.0);
        std::vector<std::thread> pool;
        const size_t chunk = data.size() / threads;
        for (int t = 0; t < threads; ++t) {
            pool.emplace_back([&, t] { sums[t] = sum_range(data.data() + t * chunk, chunk); });
        }
        for (auto& th : pool)
            th.join();
        benchmark::DoNotOptimize(sums.data());
    }
    state.counters["GB/s"] = benchmark::Counter(static_cast<double>(data.size() * sizeof(double)),
                                                benchmark::Counter::kIsIterationInvariantRate,
                                                benchmark::Counter::kIs1000);
}

// What the parallel sweep pays per solve to start and join its worker thread.
void BM_thread_spawn(benchmark::State& state) {
    for (auto _ : state) {
        int x = 0;
        std::thread t([&] { benchmark::DoNotOptimize(x += 1); });
        t.join();
    }
}

void add_min(benchmark::internal::Benchmark* b) {
    b->Repetitions(5)->ReportAggregatesOnly(true)->ComputeStatistics("min", min_of);
    b->UseRealTime();
    b->Unit(benchmark::kMillisecond);
}

// SimplicialLLT (AMD) on the 655K normal matrix needs minutes and several GB: left out.
bool feasible(SolverBackend backend, int s, int kind) {
    return !(s == 8 && kind == Normal && backend == SolverBackend::SimplicialLLT);
}

void factor_args(benchmark::internal::Benchmark* b) {
    for (int s : {5, 7, 8}) {
        for (int kind : {Laplacian, Normal}) {
            for (SolverBackend backend : {SolverBackend::Cholmod, SolverBackend::SimplicialLLT}) {
                if (feasible(backend, s, kind))
                    b->Args({static_cast<int>(backend), s, kind});
            }
        }
    }
    // A 655K factorization takes minutes on this machine: fewer repetitions there.
    b->Repetitions(2)->ReportAggregatesOnly(true)->ComputeStatistics("min", min_of);
    b->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
}

void solve_args(benchmark::internal::Benchmark* b) {
    for (int s : {5, 7, 8}) {
        for (int kind : {Laplacian, Normal}) {
            for (SolverBackend backend : {SolverBackend::Cholmod, SolverBackend::SimplicialLLT}) {
                if (!feasible(backend, s, kind))
                    continue;
                for (SolveKernel kernel : {SolveKernel::Backend, SolveKernel::Serial,
                                           SolveKernel::Parallel, SolveKernel::Auto}) {
                    b->Args({static_cast<int>(backend), s, kind, static_cast<int>(kernel)});
                }
            }
        }
    }
    add_min(b);
}

}  // namespace

BENCHMARK(BM_thread_spawn)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->ComputeStatistics("min", min_of)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_memory_read)->Arg(1)->Arg(2)->Apply(add_min);
BENCHMARK(BM_factor)->Apply(factor_args);
BENCHMARK(BM_refactor)->Apply(factor_args);
BENCHMARK(BM_solve3)->Apply(solve_args);
BENCHMARK(BM_update_diagonal)->Args({5, Normal})->Args({7, Normal})->Apply(add_min);

BENCHMARK_MAIN();
