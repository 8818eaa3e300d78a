// Ascii STL loading: an ordinary file against one crafted so that every corner has the same
// hash under a typical hash-combine (h ^= bits + golden + (h << 6) + (h >> 2) per coordinate),
// which makes hash-table welding quadratic (docs/robustness.md, "Cases tried"); with the
// ordered weld both take about the same time. Prints the ratio crafted / ordinary.
// Run: build/tests/bench/bench_stl_weld [triangles] (default 40000, about 5 MB each).
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io_detail.h"

namespace {

std::uint64_t old_hash(const double k[3]) {
    std::uint64_t h = 0;
    for (int i = 0; i < 3; ++i)
        h ^= std::bit_cast<std::uint64_t>(k[i]) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h;
}

// A corner whose z makes old_hash() equal `target` (x, y random), or false.
bool colliding_corner(std::mt19937_64& rng, std::uint64_t target, double c[3]) {
    std::uniform_real_distribution<double> u(-1, 1);
    c[0] = u(rng);
    c[1] = u(rng);
    std::uint64_t h = 0;
    for (int i = 0; i < 2; ++i)
        h ^= std::bit_cast<std::uint64_t>(c[i]) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    // h ^ (b + K + (h << 6) + (h >> 2)) == target  <=>  b = (h ^ target) - K - (h << 6) - (h >> 2)
    const std::uint64_t b = (h ^ target) - 0x9e3779b97f4a7c15ull - (h << 6) - (h >> 2);
    c[2] = std::bit_cast<double>(b);
    // Within the ±1e300 the readers accept, so that the whole file is read and welded.
    return std::isfinite(c[2]) && std::abs(c[2]) <= 1e300 && c[2] != 0 && old_hash(c) == target;
}

std::string stl(int triangles, bool crafted) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::string text = "solid s\n";
    char line[128];
    for (int t = 0; t < triangles; ++t) {
        text += "facet normal 0 0 0\nouter loop\n";
        for (int k = 0; k < 3; ++k) {
            double c[3] = {u(rng), u(rng), u(rng)};
            if (crafted) {
                while (!colliding_corner(rng, 0x1234567890abcdefull, c)) {
                }
            }
            std::snprintf(line, sizeof line, "vertex %.17g %.17g %.17g\n", c[0], c[1], c[2]);
            text += line;
        }
        text += "endloop\nendfacet\n";
    }
    return text + "endsolid s\n";
}

double seconds_to_load(const std::string& text) {
    const auto start = std::chrono::steady_clock::now();
    try {
        (void)lapedit::io_detail::parse_stl(text, "bench.stl");
    } catch (const lapedit::Exception& e) {
        // Crafted z values are huge: the Mesh may refuse them after the weld; the weld is timed.
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
    const int triangles = argc > 1 ? std::atoi(argv[1]) : 40000;
    const std::string ordinary = stl(triangles, false), crafted = stl(triangles, true);
    const double a = seconds_to_load(ordinary), b = seconds_to_load(crafted);
    std::printf(
        "bench_stl_weld: %d triangles; ordinary %.1f MB %.3f s, same-hash %.1f MB %.3f s, "
        "ratio %.2f\n",
        triangles, ordinary.size() / 1e6, a, crafted.size() / 1e6, b, b / a);
    return 0;
}
