#include "engine/geometry/deform/membrane.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/mesh/checks.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/operators/interpolation.h"

namespace lapedit {
namespace {

// Uniform integer in [0, n) for 1 <= n <= 2^32 by rejection: the accepted 32-bit words are a
// whole number of copies of [0, n), so `r % n` is unbiased. Depends only on mt19937's output,
// which the standard specifies exactly.
std::uint32_t uniform_below(std::mt19937& generator, std::uint64_t n) {
    constexpr std::uint64_t range = std::uint64_t{1} << 32;
    const std::uint64_t limit = range - range % n;
    while (true) {
        const std::uint64_t r = generator();
        if (r < limit)
            return static_cast<std::uint32_t>(r % n);
    }
}

// The membrane through `fixed`, plus isolated vertices pinned where they are.
MembraneResult solve_membrane(const Mesh& mesh, const std::vector<int>& fixed,
                              const MatrixXd& fixed_positions, const WeightOptions& weights,
                              const std::string& who) {
    if (fixed.empty()) {
        throw InvalidInputException(who + ": no fixed vertex given");
    }
    check_vertex_ids(mesh, fixed, who.c_str());
    if (fixed_positions.rows() != static_cast<Eigen::Index>(fixed.size()) ||
        fixed_positions.cols() != 3) {
        throw InvalidInputException(who + ": expected " + std::to_string(fixed.size()) +
                                    " by 3 fixed positions, got " +
                                    std::to_string(fixed_positions.rows()) + " by " +
                                    std::to_string(fixed_positions.cols()));
    }
    if (!fixed_positions.allFinite()) {
        throw InvalidInputException(who + ": a fixed position is not finite");
    }
    std::vector<char> is_fixed(mesh.num_vertices(), 0);
    for (const int v : fixed) {
        if (is_fixed[v]) {
            throw InvalidInputException(who + ": vertex " + std::to_string(v) + " is fixed twice");
        }
        is_fixed[v] = 1;
    }
    require_anchor_per_component(mesh, fixed, who.c_str());
    if (const std::string refusal = membrane_fixed_refusal(mesh, fixed); !refusal.empty())
        throw InvalidInputException(who + ": " + refusal);

    std::vector<int> known = fixed;
    MatrixXd Y = fixed_positions;
    const std::vector<int>& isolated = mesh.topology().isolated_vertices;
    std::vector<int> pinned;
    for (const int v : isolated) {
        if (!is_fixed[v])
            pinned.push_back(v);
    }
    Y.conservativeResize(fixed.size() + pinned.size(), 3);
    for (size_t i = 0; i < pinned.size(); ++i) {
        known.push_back(pinned[i]);
        is_fixed[pinned[i]] = 1;
        Y.row(fixed.size() + i) = mesh.positions().row(pinned[i]);
    }

    HarmonicInterpolationData data;
    harmonic_interpolation_precompute(mesh, known, weights, data);
    MembraneResult result;
    result.positions = harmonic_interpolation_solve(data, Y);
    for (int v = 0; v < mesh.num_vertices(); ++v)
        (is_fixed[v] ? result.fixed : result.interpolated).push_back(v);
    return result;
}

}  // namespace

std::string membrane_fixed_refusal(const Mesh& mesh, std::span<const int> fixed) {
    if (fixed.empty())
        return "no fixed vertex given";
    const Topology& t = mesh.topology();
    // Per component: how many fixed vertices (capped at 2) and the first one.
    std::vector<int> count(t.num_components, 0), first(t.num_components, -1);
    for (const int v : fixed) {
        if (v < 0 || v >= mesh.num_vertices())
            continue;  // check_vertex_ids' error
        const int c = t.component[v];
        if (count[c] == 0)
            first[c] = v;
        count[c] = std::min(count[c] + 1, 2);
    }
    for (int c = 0; c < t.num_components; ++c) {
        if (count[c] != 1 || t.valence(first[c]) == 0)
            continue;  // none (another check's error), enough, or an isolated vertex: pinned
        return "only one fixed vertex (vertex " + std::to_string(first[c]) + ") in " +
               describe_component(mesh, c) +
               ": the membrane would put every vertex of it at that vertex; fix at least two";
    }
    return "";
}

MatrixXd membrane(const Mesh& mesh, const std::vector<int>& fixed, const MatrixXd& fixed_positions,
                  const WeightOptions& weights) {
    return solve_membrane(mesh, fixed, fixed_positions, weights, "membrane").positions;
}

std::vector<int> sample_vertices(const Mesh& mesh, int count, unsigned seed) {
    if (count < 0) {
        throw InvalidInputException("sample_vertices: count must not be negative, got " +
                                    std::to_string(count));
    }
    const int n = mesh.num_vertices();
    if (count >= n) {
        std::vector<int> all(n);
        for (int v = 0; v < n; ++v)
            all[v] = v;
        return all;
    }
    // Floyd's algorithm: every `count`-subset equally likely, O(count) draws, no #V-sized array.
    std::mt19937 generator(seed);
    std::set<int> chosen;
    for (int j = n - count; j < n; ++j) {
        const int t = static_cast<int>(uniform_below(generator, static_cast<std::uint64_t>(j) + 1));
        if (!chosen.insert(t).second)
            chosen.insert(j);
    }
    return {chosen.begin(), chosen.end()};
}

MembraneResult membrane_sampled(const Mesh& mesh, int count, unsigned seed,
                                const WeightOptions& weights) {
    const std::vector<int> fixed = sample_vertices(mesh, count, seed);
    MatrixXd positions(fixed.size(), 3);
    for (size_t i = 0; i < fixed.size(); ++i)
        positions.row(i) = mesh.positions().row(fixed[i]);
    return solve_membrane(mesh, fixed, positions, weights, "membrane_sampled");
}

MembraneResult membrane_in_region(const Mesh& mesh, int center, double radius,
                                  const WeightOptions& weights) {
    const std::string who = "membrane_in_region";
    const Region region = geodesic_region(mesh, center, radius);
    // The ring (and everything beyond it) is held; a disk without a ring fills its component.
    const Topology& t = mesh.topology();
    const bool has_ring = !region.ring.empty();
    if (!has_ring && t.valence(center) > 0) {
        throw InvalidInputException(
            who + ": the disk of radius " + std::to_string(radius) + " around vertex " +
            std::to_string(center) + " covers its whole connected component (" +
            std::to_string(region.inside.size()) +
            " vertices), so no boundary ring holds the membrane; use a smaller radius");
    }
    std::vector<char> inside(mesh.num_vertices(), 0);
    for (const int v : region.inside)
        inside[v] = 1;
    std::vector<int> fixed;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!inside[v])
            fixed.push_back(v);
    }
    if (fixed.empty()) {
        // Only possible for a mesh that is one isolated vertex: nothing to solve.
        MembraneResult result;
        result.positions = mesh.positions();
        result.fixed = region.inside;
        return result;
    }
    MatrixXd positions(fixed.size(), 3);
    for (size_t i = 0; i < fixed.size(); ++i)
        positions.row(i) = mesh.positions().row(fixed[i]);
    return solve_membrane(mesh, fixed, positions, weights, who);
}

}  // namespace lapedit
