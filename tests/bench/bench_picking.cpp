// Picking figures: one pick must stay well under 5 ms on a 400K-vertex mesh (icosphere(7) has
// 164K vertices, icosphere(8) 655K). Run: build/tests/bench/bench_picking
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/geometry/mesh/shapes.h"
#include "engine/render/picking.h"

namespace {

using lapedit::Picker;
using lapedit::Ray;

std::vector<Ray> camera_rays(int count) {
    std::mt19937 rng(3);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(-1.1, 1.1);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Eigen::Vector3d eye(normal(rng), normal(rng), normal(rng));
        eye = 3.0 * eye.normalized();
        const Eigen::Vector3d aim(uniform(rng), uniform(rng), uniform(rng));
        rays.push_back({eye, (aim - eye).normalized()});
    }
    return rays;
}

const lapedit::Mesh& sphere(int subdivisions) {
    static const lapedit::Mesh meshes[] = {lapedit::icosphere(7), lapedit::icosphere(8)};
    return meshes[subdivisions - 7];
}

void BM_Pick(benchmark::State& state) {
    const lapedit::Mesh& mesh = sphere(static_cast<int>(state.range(0)));
    const Picker picker(mesh);
    const std::vector<Ray> rays = camera_rays(4096);
    size_t i = 0, hits = 0;
    for (auto _ : state) {
        const auto hit = picker.pick(rays[i++ % rays.size()]);
        hits += hit.has_value();
        benchmark::DoNotOptimize(hit);
    }
    state.counters["vertices"] = mesh.num_vertices();
    state.counters["hit_fraction"] = double(hits) / double(state.iterations());
}
BENCHMARK(BM_Pick)->Arg(7)->Arg(8)->Unit(benchmark::kMicrosecond);

// The 400K-vertex figure itself: a torus of 800 x 500 = 400,000 vertices (R 1, r 0.35).
void BM_Pick400K(benchmark::State& state) {
    static const lapedit::Mesh mesh = lapedit::torus(800, 500);
    const Picker picker(mesh);
    const std::vector<Ray> rays = camera_rays(4096);
    size_t i = 0, hits = 0;
    for (auto _ : state) {
        const auto hit = picker.pick(rays[i++ % rays.size()]);
        hits += hit.has_value();
        benchmark::DoNotOptimize(hit);
    }
    state.counters["vertices"] = mesh.num_vertices();
    state.counters["hit_fraction"] = double(hits) / double(state.iterations());
}
BENCHMARK(BM_Pick400K)->Unit(benchmark::kMicrosecond);

void BM_Build(benchmark::State& state) {
    const lapedit::Mesh& mesh = sphere(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        Picker picker(mesh);
        benchmark::DoNotOptimize(picker.num_nodes());
    }
    state.counters["vertices"] = mesh.num_vertices();
}
BENCHMARK(BM_Build)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_Refit(benchmark::State& state) {
    const lapedit::Mesh& mesh = sphere(static_cast<int>(state.range(0)));
    Picker picker(mesh);
    const lapedit::MatrixXd moved = 1.1 * mesh.positions();
    for (auto _ : state)
        picker.refit(moved);
    state.counters["vertices"] = mesh.num_vertices();
}
BENCHMARK(BM_Refit)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
