// Deformation timings: bi-Laplacian and ARAP precompute (once per constraint structure) and
// per-frame solve / per-iteration cost. Prints figures; gates nothing.
// Run: build/tests/bench/bench_deformation [--benchmark_filter=Arap]

#include <map>
#include <numeric>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"

using namespace lapedit;

namespace {

// 0: icosphere(5) (10242 vertices), 1: icosphere(6) (40962), 2: homer.off (libcgal-demo).
const Mesh* bench_mesh(int id, benchmark::State& state) {
    static std::map<int, Mesh> cache;
    if (auto it = cache.find(id); it != cache.end())
        return &it->second;
    try {
        Mesh m = id == 0   ? icosphere(5)
                 : id == 1 ? icosphere(6)
                           : read_mesh(std::string(LAPEDIT_CGAL_MESHES) + "/homer.off");
        return &cache.emplace(id, std::move(m)).first->second;
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return nullptr;
    }
}

const char* mesh_name(int id) {
    return id == 0 ? "icosphere5" : id == 1 ? "icosphere6" : "homer";
}

// Ten handles spread over the vertex ids; the first one pulled out by a tenth of the size.
struct Constraints {
    std::vector<int> handles;
    MatrixXd targets;
};

Constraints spread_handles(const Mesh& mesh) {
    Constraints c;
    for (int k = 0; k < 10; ++k)
        c.handles.push_back(k * (mesh.num_vertices() / 10));
    c.targets.resize(10, 3);
    for (int k = 0; k < 10; ++k)
        c.targets.row(k) = mesh.positions().row(c.handles[k]);
    c.targets.row(0) *= 1.0 + 0.1 * mesh.bounding_box_diagonal() / c.targets.row(0).norm();
    return c;
}

// A geodesic ROI of a fifth of the diagonal around vertex 0, with that vertex as the handle.
std::vector<int> local_roi(const Mesh& mesh) {
    return vertices_within(mesh, 0, 0.2 * mesh.bounding_box_diagonal());
}

void BM_BilaplacianPrecompute(benchmark::State& state) {
    const Mesh* mesh = bench_mesh(static_cast<int>(state.range(0)), state);
    if (!mesh)
        return;
    const bool with_roi = state.range(1) != 0;
    const Constraints c = spread_handles(*mesh);
    const std::vector<int> roi = with_roi ? local_roi(*mesh) : std::vector<int>{};
    const std::vector<int> handles = with_roi ? std::vector<int>{0} : c.handles;
    for (auto _ : state) {
        BilaplacianData data;
        bilaplacian_precompute(*mesh, handles, roi, {}, data);
        benchmark::DoNotOptimize(data.system.unknown.data());
    }
    state.SetLabel(std::string(mesh_name(state.range(0))) + (with_roi ? " roi " : " whole ") +
                   std::to_string(roi.empty() ? mesh->num_vertices() : roi.size()) + " vertices");
}

void BM_BilaplacianSolve(benchmark::State& state) {
    const Mesh* mesh = bench_mesh(static_cast<int>(state.range(0)), state);
    if (!mesh)
        return;
    const bool with_roi = state.range(1) != 0;
    const Constraints c = spread_handles(*mesh);
    const std::vector<int> roi = with_roi ? local_roi(*mesh) : std::vector<int>{};
    const std::vector<int> handles = with_roi ? std::vector<int>{0} : c.handles;
    const MatrixXd targets = with_roi ? MatrixXd(c.targets.topRows(1)) : c.targets;
    BilaplacianData data;
    bilaplacian_precompute(*mesh, handles, roi, {}, data);
    for (auto _ : state)
        benchmark::DoNotOptimize(bilaplacian_solve(data, targets).data());
    state.SetLabel(std::string(mesh_name(state.range(0))) + (with_roi ? " roi" : " whole"));
}

void BM_ArapPrecompute(benchmark::State& state) {
    const Mesh* mesh = bench_mesh(static_cast<int>(state.range(0)), state);
    if (!mesh)
        return;
    const Constraints c = spread_handles(*mesh);
    for (auto _ : state) {
        ArapData data;
        arap_precompute(*mesh, c.handles, {}, {}, data);
        benchmark::DoNotOptimize(data.rotations.data());
    }
    state.SetLabel(mesh_name(state.range(0)));
}

// One frame of 10 iterations, warm-started; counters: ms per iteration (from the solve's own
// per-iteration timings).
void BM_ArapFrame(benchmark::State& state) {
    const Mesh* mesh = bench_mesh(static_cast<int>(state.range(0)), state);
    if (!mesh)
        return;
    const Constraints c = spread_handles(*mesh);
    ArapOptions options;
    options.threads = static_cast<int>(state.range(1));
    ArapData data;
    arap_precompute(*mesh, c.handles, {}, options, data);
    double seconds = 0;
    int count = 0;
    for (auto _ : state) {
        const ArapResult r = arap_solve(data, c.targets, 10);
        seconds += std::accumulate(r.iteration_seconds.begin(), r.iteration_seconds.end(), 0.0);
        count += static_cast<int>(r.iteration_seconds.size());
    }
    state.counters["ms_per_iteration"] = 1e3 * seconds / std::max(count, 1);
    state.SetLabel(std::string(mesh_name(state.range(0))) + " threads " +
                   std::to_string(options.threads));
}

// The global step alone: one back-substitution for x, y and z.
void BM_ArapGlobalStep(benchmark::State& state) {
    const Mesh* mesh = bench_mesh(static_cast<int>(state.range(0)), state);
    if (!mesh)
        return;
    const Constraints c = spread_handles(*mesh);
    ArapData data;
    arap_precompute(*mesh, c.handles, {}, {}, data);
    arap_solve(data, c.targets, 1);
    for (auto _ : state) {
        benchmark::DoNotOptimize(
            min_quad_with_fixed_solve(data.system, data.rhs, data.known_values).data());
    }
    state.SetLabel(mesh_name(state.range(0)));
}

}  // namespace

BENCHMARK(BM_BilaplacianPrecompute)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BilaplacianSolve)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapPrecompute)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapFrame)->ArgsProduct({{0, 1, 2}, {1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArapGlobalStep)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
