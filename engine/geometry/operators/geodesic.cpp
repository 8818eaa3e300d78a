#include "engine/geometry/operators/geodesic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

namespace {

// |a − b| without overflow or underflow of the squares (meshes of any scale); the plain norm
// wherever its squares are representable, so ordinary meshes keep their bits.
double edge_length(const MatrixXd& V, int a, int b) {
    const Vector3d d = (V.row(a) - V.row(b)).transpose();
    const double l = d.norm();
    return std::isfinite(l) && l > 1e-150 ? l : d.stableNorm();
}

// Dijkstra from `sources`, stopping once the nearest unsettled vertex is farther than `cutoff`:
// every vertex within the cutoff is settled by then with its exact distance, so a small region
// of a large mesh costs the region, not the mesh. Farther vertices hold an upper bound or +inf.
VectorXd dijkstra(const Mesh& mesh, const std::vector<int>& sources, double cutoff) {
    const Topology& t = mesh.topology();
    const PolygonFaces* polygons = mesh.has_polygons() ? &mesh.polygons() : nullptr;
    const MatrixXd& V = mesh.positions();
    VectorXd dist =
        VectorXd::Constant(mesh.num_vertices(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (const int s : sources) {
        dist[s] = 0.0;
        queue.emplace(0.0, s);
    }
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > cutoff)
            break;
        if (d > dist[v])
            continue;  // stale entry: a shorter path was found after it was queued
        const auto relax = [&](int u) {
            const double du = d + edge_length(V, v, u);
            if (du < dist[u]) {
                dist[u] = du;
                queue.emplace(du, u);
            }
        };
        if (polygons) {
            // Every corner pair of a polygon: distances do not depend on which way a fan ran.
            for (const int p : polygons->polygons_of(v)) {
                for (const int u : polygons->polygon(p)) {
                    if (u != v)
                        relax(u);
                }
            }
        } else {
            for (const int u : t.neighbors(v))
                relax(u);
        }
    }
    return dist;
}

}  // namespace

VectorXd dijkstra_distances(const Mesh& mesh, const std::vector<int>& sources) {
    if (sources.empty()) {
        throw InvalidInputException("dijkstra_distances: no source vertex given");
    }
    check_vertex_ids(mesh, sources, "dijkstra_distances");
    return dijkstra(mesh, sources, std::numeric_limits<double>::infinity());
}

std::vector<int> vertices_within(const Mesh& mesh, int center, double radius) {
    if (!(radius > 0)) {
        throw InvalidInputException("vertices_within: radius must be positive, got " +
                                    std::to_string(radius));
    }
    check_vertex_ids(mesh, std::vector<int>{center}, "vertices_within");
    const VectorXd dist = dijkstra(mesh, {center}, radius);
    std::vector<int> inside;
    for (int v = 0; v < dist.size(); ++v) {
        if (dist[v] <= radius)
            inside.push_back(v);
    }
    return inside;
}

Region region_from_vertices(const Mesh& mesh, std::vector<int> vertices) {
    check_vertex_ids(mesh, vertices, "region_from_vertices");
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::vector<char> in(mesh.num_vertices(), 0), ring(mesh.num_vertices(), 0);
    for (const int v : vertices)
        in[v] = 1;
    for (const int v : vertices) {
        for (const int u : mesh.topology().neighbors(v)) {
            if (!in[u])
                ring[u] = 1;
        }
    }
    Region region;
    region.inside = std::move(vertices);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (ring[v])
            region.ring.push_back(v);
    }
    return region;
}

Region geodesic_region(const Mesh& mesh, int center, double radius) {
    return region_from_vertices(mesh, vertices_within(mesh, center, radius));
}

}  // namespace lapedit
