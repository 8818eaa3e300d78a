// Time for the first 100 eigenpairs of the symmetric Laplacian (shift-invert Lanczos over the
// Factorization), standard and generalized, on icosphere(5) and libcgal-demo's homer.off.
// Run: build/tests/bench/bench_spectral (needs tests/fetch_cgal_meshes.sh build/cgal-data).
#include <string>

#include <benchmark/benchmark.h>

#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/spectral.h"

using namespace lapedit;

namespace {

const Mesh& bench_mesh(int which) {
    static const Mesh sphere = icosphere(5);
    static const Mesh homer = read_mesh(std::string(LAPEDIT_CGAL_MESHES) + "/homer.off");
    return which == 0 ? sphere : homer;
}

// Arguments: mesh (0 icosphere(5), 1 homer), generalized (0/1), count.
void BM_laplacian_eigenpairs(benchmark::State& state) {
    const Mesh& mesh = bench_mesh(static_cast<int>(state.range(0)));
    SpectralOptions options;
    options.generalized = state.range(1) != 0;
    options.count = static_cast<int>(state.range(2));
    SpectralResult result;
    for (auto _ : state) {
        result = laplacian_eigenpairs(mesh, options);
        benchmark::DoNotOptimize(result.values.data());
    }
    state.SetLabel(std::string(state.range(0) == 0 ? "icosphere(5)" : "homer") + " " +
                   (options.generalized ? "generalized" : "standard") + " " +
                   to_string(result.method));
    state.counters["vertices"] = mesh.num_vertices();
    state.counters["restarts"] = result.iterations;
    state.counters["solves"] = result.operations;
    state.counters["lambda_max"] = result.values(result.values.size() - 1);
}

}  // namespace

BENCHMARK(BM_laplacian_eigenpairs)
    ->ArgsProduct({{0, 1}, {0, 1}, {100}})
    ->Args({0, 1, 20})
    ->Args({1, 1, 20})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
