#include "engine/geometry/mesh/mesh.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <numeric>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/checks.h"

namespace lapedit {
namespace {

//! Union-find with path halving; small and local to the topology pass.
struct DisjointSets {
    explicit DisjointSets(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        return x;
    }
    void unite(int a, int b) { parent[find(a)] = find(b); }
    std::vector<int> parent;
};

void check_finite(const MatrixXd& V, const char* who) {
    for (int i = 0; i < V.rows(); ++i) {
        for (int k = 0; k < V.cols(); ++k) {
            if (!std::isfinite(V(i, k))) {
                throw InvalidInputException(std::string(who) + ": vertex " + std::to_string(i) +
                                            " has a non-finite coordinate");
            }
        }
    }
}

// CSR of the faces around each vertex.
void vertex_faces(int n, const MatrixXi& F, std::vector<int>& offsets, std::vector<int>& faces) {
    offsets.assign(n + 1, 0);
    for (int f = 0; f < F.rows(); ++f) {
        for (int k = 0; k < 3; ++k)
            ++offsets[F(f, k) + 1];
    }
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    faces.resize(offsets[n]);
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int f = 0; f < F.rows(); ++f) {
        for (int k = 0; k < 3; ++k)
            faces[fill[F(f, k)]++] = f;
    }
}

}  // namespace

Topology compute_topology(int n, const MatrixXi& F) {
    Topology t;
    const int m = static_cast<int>(F.rows());

    // Undirected edges with their face counts: sort the 3m (min, max) keys once.
    std::vector<int64_t> keys;
    keys.reserve(3 * static_cast<size_t>(m));
    for (int f = 0; f < m; ++f) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            keys.push_back(int64_t(std::min(a, b)) * n + std::max(a, b));
        }
    }
    std::sort(keys.begin(), keys.end());
    std::vector<int64_t> unique_keys;
    for (size_t i = 0; i < keys.size();) {
        size_t j = i;
        while (j < keys.size() && keys[j] == keys[i])
            ++j;
        unique_keys.push_back(keys[i]);
        t.edge_face_count.push_back(static_cast<int>(j - i));
        i = j;
    }
    t.edges.resize(static_cast<Eigen::Index>(unique_keys.size()), 2);
    for (size_t e = 0; e < unique_keys.size(); ++e) {
        t.edges(e, 0) = static_cast<int>(unique_keys[e] / n);
        t.edges(e, 1) = static_cast<int>(unique_keys[e] % n);
        if (t.edge_face_count[e] > 2)
            t.non_manifold_edges.push_back(static_cast<int>(e));
    }

    // CSR adjacency from the edge list (already sorted, so each row comes out ascending).
    t.adjacency_offsets.assign(n + 1, 0);
    for (int e = 0; e < t.num_edges(); ++e) {
        ++t.adjacency_offsets[t.edges(e, 0) + 1];
        ++t.adjacency_offsets[t.edges(e, 1) + 1];
    }
    std::partial_sum(t.adjacency_offsets.begin(), t.adjacency_offsets.end(),
                     t.adjacency_offsets.begin());
    t.adjacency.resize(t.adjacency_offsets[n]);
    std::vector<int> fill(t.adjacency_offsets.begin(), t.adjacency_offsets.end() - 1);
    for (int e = 0; e < t.num_edges(); ++e) {
        t.adjacency[fill[t.edges(e, 0)]++] = t.edges(e, 1);
        t.adjacency[fill[t.edges(e, 1)]++] = t.edges(e, 0);
    }
    for (int v = 0; v < n; ++v) {
        std::sort(t.adjacency.begin() + t.adjacency_offsets[v],
                  t.adjacency.begin() + t.adjacency_offsets[v + 1]);
        if (t.valence(v) == 0)
            t.isolated_vertices.push_back(v);
    }

    // Connected components over the faces.
    DisjointSets sets(n);
    for (int f = 0; f < m; ++f) {
        sets.unite(F(f, 0), F(f, 1));
        sets.unite(F(f, 1), F(f, 2));
    }
    t.component.assign(n, -1);
    std::vector<int> root_id(n, -1);
    for (int v = 0; v < n; ++v) {
        const int r = sets.find(v);
        if (root_id[r] < 0)
            root_id[r] = t.num_components++;
        t.component[v] = root_id[r];
    }

    // Non-manifold (bow-tie) vertices: the link of a manifold vertex is one path or one cycle.
    std::vector<int> vf_offsets, vf;
    vertex_faces(n, F, vf_offsets, vf);
    for (int v = 0; v < n; ++v) {
        const auto nbrs = t.neighbors(v);
        if (nbrs.size() < 2)
            continue;
        DisjointSets link(static_cast<int>(nbrs.size()));
        auto local = [&](int u) {
            return static_cast<int>(std::lower_bound(nbrs.begin(), nbrs.end(), u) - nbrs.begin());
        };
        for (int i = vf_offsets[v]; i < vf_offsets[v + 1]; ++i) {
            const int f = vf[i];
            int others[2], c = 0;
            for (int k = 0; k < 3; ++k) {
                if (F(f, k) != v)
                    others[c++] = F(f, k);
            }
            link.unite(local(others[0]), local(others[1]));
        }
        int pieces = 0;
        for (int i = 0; i < static_cast<int>(nbrs.size()); ++i)
            pieces += link.find(i) == i;
        if (pieces > 1)
            t.non_manifold_vertices.push_back(v);
    }

    // Boundary loops: walk the boundary edges (one face each), in face orientation where a
    // boundary half-edge leaves the vertex, so that a boundary along inconsistently oriented
    // faces (a Moebius strip) is still one loop.
    struct BoundaryStep {
        int to, edge;
        bool forward;  // the half-edge v -> to belongs to the edge's face
    };
    std::vector<std::vector<BoundaryStep>> steps(n);
    for (int f = 0; f < m; ++f) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            const int64_t key = int64_t(std::min(a, b)) * n + std::max(a, b);
            const int e = int(std::lower_bound(unique_keys.begin(), unique_keys.end(), key) -
                              unique_keys.begin());
            if (t.edge_face_count[e] == 1) {
                steps[a].push_back({b, e, true});
                steps[b].push_back({a, e, false});
            }
        }
    }
    std::vector<char> walked(unique_keys.size(), 0);
    // The next unwalked boundary edge from v, the last forward one first (at a bow tie this
    // makes one closed walk through the shared vertex); -1 when none is left.
    const auto step_from = [&](int v) {
        const BoundaryStep* pick = nullptr;
        for (const BoundaryStep& s : steps[v]) {
            if (!walked[s.edge] && (!pick || s.forward || !pick->forward))
                pick = &s;
        }
        if (!pick)
            return -1;
        walked[pick->edge] = 1;
        return pick->to;
    };
    for (int start = 0; start < n; ++start) {
        for (;;) {
            std::vector<int> loop;
            int v = start;
            int next = step_from(v);
            if (next < 0)
                break;
            while (next >= 0) {
                loop.push_back(v);
                v = next;
                if (v == start)
                    break;
                next = step_from(v);
            }
            t.boundary_loops.push_back(std::move(loop));
        }
    }
    return t;
}

Mesh::Mesh(MatrixXd V, MatrixXi F) : V_(std::move(V)), F_(std::move(F)) {
    if (V_.cols() != 3 && V_.rows() > 0) {
        throw InvalidInputException("Mesh: positions must be #V by 3, got " +
                                    std::to_string(V_.cols()) + " columns");
    }
    if (F_.cols() != 3 && F_.rows() > 0) {
        throw InvalidInputException("Mesh: faces must be #F by 3, got " +
                                    std::to_string(F_.cols()) + " columns");
    }
    V_.conservativeResize(V_.rows(), 3);
    F_.conservativeResize(F_.rows(), 3);
    check_finite(V_, "Mesh");
    const int n = num_vertices();
    for (int f = 0; f < F_.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            if (F_(f, k) < 0 || F_(f, k) >= n) {
                throw InvalidInputException("Mesh: face " + std::to_string(f) +
                                            " refers to vertex " + std::to_string(F_(f, k)) +
                                            ", valid ids are 0.." + std::to_string(n - 1));
            }
        }
        if (F_(f, 0) == F_(f, 1) || F_(f, 1) == F_(f, 2) || F_(f, 0) == F_(f, 2)) {
            throw InvalidInputException(
                "Mesh: face " + std::to_string(f) + " is degenerate (repeats vertex " +
                std::to_string(F_(f, 0) == F_(f, 1) ? F_(f, 1) : F_(f, 2)) + ")");
        }
    }
    topology_ = std::make_shared<const Topology>(compute_topology(n, F_));
}

namespace {

// The polygons' own checks, before the triangles' (which would name a fan triangle): offsets,
// degrees, vertex ids, repeated corners, the triangle map's shape. Returns V for the
// constructor.
void check_polygons(const MatrixXd& V, const PolygonFaces& polygons, int num_triangles) {
    const auto n = static_cast<int>(V.rows());
    const auto& off = polygons.offsets;
    const auto& tri = polygons.triangle_offsets;
    const int np = static_cast<int>(off.size()) - 1;
    if (np < 0 || off[0] != 0 || off.back() != static_cast<int>(polygons.corners.size()) ||
        static_cast<int>(tri.size()) != np + 1 || tri[0] != 0 || tri.back() != num_triangles ||
        static_cast<int>(polygons.triangle_polygon.size()) != num_triangles) {
        throw InvalidInputException(
            "Mesh: the polygon offsets do not match the corners and the triangles");
    }
    for (int p = 0; p < np; ++p) {
        const int degree = off[p + 1] - off[p];
        if (off[p + 1] > off.back() || degree < 3) {
            throw InvalidInputException("Mesh: face " + std::to_string(p) + " has " +
                                        std::to_string(degree) + " vertices, expected at least 3");
        }
        for (int k = off[p]; k < off[p + 1]; ++k) {
            if (polygons.corners[k] < 0 || polygons.corners[k] >= n) {
                throw InvalidInputException("Mesh: face " + std::to_string(p) +
                                            " refers to vertex " +
                                            std::to_string(polygons.corners[k]) +
                                            ", valid ids are 0.." + std::to_string(n - 1));
            }
        }
        if (const int r = repeated_corner(polygons.polygon(p)); r >= 0) {
            throw InvalidInputException("Mesh: face " + std::to_string(p) +
                                        " is degenerate (repeats vertex " + std::to_string(r) +
                                        ")");
        }
        if (tri[p + 1] < tri[p] || tri[p + 1] - tri[p] > degree - 2) {
            throw InvalidInputException("Mesh: face " + std::to_string(p) + " has " +
                                        std::to_string(tri[p + 1] - tri[p]) +
                                        " triangles, more than its fan");
        }
        for (int t = tri[p]; t < tri[p + 1]; ++t) {
            if (polygons.triangle_polygon[t] != p) {
                throw InvalidInputException("Mesh: triangle " + std::to_string(t) +
                                            " is not listed as polygon " + std::to_string(p) +
                                            "'s");
            }
        }
    }
}

}  // namespace

Mesh::Mesh(MatrixXd V, MatrixXi F, PolygonFaces polygons) {
    check_polygons(V, polygons, static_cast<int>(F.rows()));
    *this = Mesh(std::move(V), std::move(F));
    const int np = polygons.num_polygons();
    bool all_triangles = true;
    for (int p = 0; p < np && all_triangles; ++p)
        all_triangles = polygons.degree(p) == 3;
    if (all_triangles)
        return;  // a triangle mesh: its faces are F
    // The polygon sides, unique and undirected (the wireframe's and the umbrella's edges).
    std::vector<std::pair<int, int>> sides;
    sides.reserve(polygons.corners.size());
    for (int p = 0; p < np; ++p) {
        const auto c = polygons.polygon(p);
        for (std::size_t k = 0; k < c.size(); ++k) {
            const int a = c[k], b = c[(k + 1) % c.size()];
            sides.emplace_back(std::min(a, b), std::max(a, b));
        }
    }
    std::sort(sides.begin(), sides.end());
    sides.erase(std::unique(sides.begin(), sides.end()), sides.end());
    polygons.edges.resize(static_cast<Eigen::Index>(sides.size()), 2);
    for (std::size_t e = 0; e < sides.size(); ++e) {
        polygons.edges(static_cast<Eigen::Index>(e), 0) = sides[e].first;
        polygons.edges(static_cast<Eigen::Index>(e), 1) = sides[e].second;
    }
    // The polygons around each vertex (a bridge's end lists its polygon once).
    const int n = num_vertices();
    polygons.vertex_polygon_offsets.assign(n + 1, 0);
    for (int p = 0; p < np; ++p) {
        for (const int v : polygons.polygon(p))
            ++polygons.vertex_polygon_offsets[v + 1];
    }
    std::partial_sum(polygons.vertex_polygon_offsets.begin(), polygons.vertex_polygon_offsets.end(),
                     polygons.vertex_polygon_offsets.begin());
    polygons.vertex_polygons.resize(polygons.corners.size());
    std::vector<int> fill(polygons.vertex_polygon_offsets.begin(),
                          polygons.vertex_polygon_offsets.end() - 1);
    for (int p = 0; p < np; ++p) {
        for (const int v : polygons.polygon(p)) {
            const int at = fill[v];
            if (at == polygons.vertex_polygon_offsets[v] || polygons.vertex_polygons[at - 1] != p)
                polygons.vertex_polygons[fill[v]++] = p;
        }
    }
    // Close the gaps a repeated corner left (compact the CSR in place).
    int write = 0;
    for (int v = 0; v < n; ++v) {
        const int begin = polygons.vertex_polygon_offsets[v];
        polygons.vertex_polygon_offsets[v] = write;
        for (int k = begin; k < fill[v]; ++k)
            polygons.vertex_polygons[write++] = polygons.vertex_polygons[k];
    }
    polygons.vertex_polygon_offsets[n] = write;
    polygons.vertex_polygons.resize(write);
    polygons_ = std::make_shared<const PolygonFaces>(std::move(polygons));
}

int repeated_corner(std::span<const int> c) {
    const std::size_t n = c.size();
    if (n == 3) {
        if (c[0] == c[1] || c[0] == c[2])
            return c[0];
        return c[1] == c[2] ? c[1] : -1;
    }
    for (std::size_t k = 0; k < n; ++k) {
        if (c[k] == c[(k + 1) % n])
            return c[k];
    }
    std::vector<int> sorted(c.begin(), c.end());
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end())
        return -1;
    // Repeats: each must be an end of a bridge (an edge run once each way).
    std::vector<std::pair<int, int>> directed(n);
    for (std::size_t k = 0; k < n; ++k)
        directed[k] = {c[k], c[(k + 1) % n]};
    std::sort(directed.begin(), directed.end());
    const auto twice = [&](int v) {
        const auto [lo, hi] = std::equal_range(sorted.begin(), sorted.end(), v);
        return hi - lo == 2;
    };
    // A bridge is run once each way, and both its ends appear twice (a spike's tip once).
    const auto has = [&](int a, int b) {
        return std::binary_search(directed.begin(), directed.end(), std::pair{a, b}) &&
               std::binary_search(directed.begin(), directed.end(), std::pair{b, a}) && twice(a) &&
               twice(b);
    };
    std::size_t bridges = 0;
    for (const auto& [a, b] : directed) {
        if (a < b && has(a, b))
            ++bridges;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        if (sorted[i] != sorted[i + 1])
            continue;
        const int r = sorted[i];
        if (i + 2 < n && sorted[i + 2] == r)
            return r;  // three times
        bool on_bridge = false;
        for (auto it = std::lower_bound(directed.begin(), directed.end(), std::pair{r, INT_MIN});
             it != directed.end() && it->first == r; ++it) {
            on_bridge = on_bridge || has(r, it->second);
        }
        if (!on_bridge)
            return r;
    }
    return n >= 2 * bridges + 3
               ? -1
               : sorted[std::adjacent_find(sorted.begin(), sorted.end()) - sorted.begin()];
}

Mesh polygon_mesh(MatrixXd V, std::vector<int> offsets, std::vector<int> corners) {
    PolygonFaces polygons;
    polygons.offsets = std::move(offsets);
    polygons.corners = std::move(corners);
    if (polygons.offsets.empty() || polygons.offsets.front() != 0 ||
        polygons.offsets.back() != static_cast<int>(polygons.corners.size())) {
        throw InvalidInputException("polygon_mesh: the offsets do not match the corners");
    }
    const int np = polygons.num_polygons();
    int triangles = 0;
    for (int p = 0; p < np; ++p) {
        if (polygons.degree(p) < 3 || polygons.offsets[p + 1] > polygons.offsets.back()) {
            throw InvalidInputException("polygon_mesh: face " + std::to_string(p) + " has " +
                                        std::to_string(polygons.degree(p)) +
                                        " vertices, expected at least 3");
        }
        triangles += polygons.degree(p) - 2;
    }
    MatrixXi F(triangles, 3);
    polygons.triangle_offsets.assign(1, 0);
    int row = 0;
    for (int p = 0; p < np; ++p) {
        const auto c = polygons.polygon(p);
        for (std::size_t k = 1; k + 1 < c.size(); ++k) {
            // At a bridge's end the fan meets corner 0 again: that triangle has no area.
            if (c[k] == c[0] || c[k + 1] == c[0] || c[k] == c[k + 1])
                continue;
            F.row(row++) << c[0], c[k], c[k + 1];
            polygons.triangle_polygon.push_back(p);
        }
        polygons.triangle_offsets.push_back(row);
    }
    F.conservativeResize(row, 3);
    return Mesh(std::move(V), std::move(F), std::move(polygons));
}

void face_lists(const Mesh& mesh, std::vector<int>& offsets, std::vector<int>& corners) {
    if (mesh.has_polygons()) {
        offsets = mesh.polygons().offsets;
        corners = mesh.polygons().corners;
        return;
    }
    offsets.resize(mesh.num_faces() + 1);
    corners.resize(3 * static_cast<std::size_t>(mesh.num_faces()));
    for (int f = 0; f <= mesh.num_faces(); ++f)
        offsets[f] = 3 * f;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k)
            corners[3 * f + k] = mesh.faces()(f, k);
    }
}

void Mesh::set_positions(const MatrixXd& V) {
    if (V.rows() != V_.rows() || V.cols() != 3) {
        throw InvalidInputException("Mesh::set_positions: expected " + std::to_string(V_.rows()) +
                                    " by 3, got " + std::to_string(V.rows()) + " by " +
                                    std::to_string(V.cols()));
    }
    check_finite(V, "Mesh::set_positions");
    V_ = V;
}

double Mesh::bounding_box_diagonal() const {
    if (V_.rows() == 0)
        return 0.0;
    const Eigen::RowVector3d extent = V_.colwise().maxCoeff() - V_.colwise().minCoeff();
    const double d = extent.norm();
    // The squares overflow beyond ~1e154 and underflow below ~1e-154: a norm that cannot.
    return std::isfinite(d) && d > 1e-150 ? d : extent.stableNorm();
}

double Mesh::mean_edge_length() const {
    const Topology& t = topology();
    if (t.num_edges() == 0)
        return 0.0;
    double sum = 0.0;
    for (int e = 0; e < t.num_edges(); ++e) {
        const Eigen::RowVector3d edge = V_.row(t.edges(e, 0)) - V_.row(t.edges(e, 1));
        const double l = edge.norm();
        sum += std::isfinite(l) && l > 1e-150 ? l : edge.stableNorm();
    }
    return sum / t.num_edges();
}

int Mesh::euler_characteristic() const {
    const Topology& t = topology();
    const int referenced = num_vertices() - static_cast<int>(t.isolated_vertices.size());
    return referenced - t.num_edges() + num_faces();
}

std::vector<int> duplicate_faces(const MatrixXi& F) {
    // Sort (sorted corners, face id) once; within a run of equal corners, all but the first
    // face (the lowest id) repeat it.
    struct Key {
        std::array<int, 3> corners;
        int face;
    };
    std::vector<Key> keys(static_cast<std::size_t>(F.rows()));
    for (int f = 0; f < F.rows(); ++f) {
        std::array<int, 3> c = {F(f, 0), F(f, 1), F(f, 2)};
        std::sort(c.begin(), c.end());
        keys[f] = {c, f};
    }
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        return a.corners != b.corners ? a.corners < b.corners : a.face < b.face;
    });
    std::vector<int> duplicates;
    for (std::size_t i = 1; i < keys.size(); ++i) {
        if (keys[i].corners == keys[i - 1].corners)
            duplicates.push_back(keys[i].face);
    }
    std::sort(duplicates.begin(), duplicates.end());
    return duplicates;
}

void check_vertex_ids(const Mesh& mesh, std::span<const int> ids, const char* who) {
    for (const int id : ids) {
        if (id < 0 || id >= mesh.num_vertices()) {
            throw InvalidInputException(std::string(who) + ": vertex id " + std::to_string(id) +
                                        " is out of range (the mesh has " +
                                        std::to_string(mesh.num_vertices()) + " vertices, ids 0.." +
                                        std::to_string(mesh.num_vertices() - 1) + ")");
        }
    }
}

void check_distinct_ids(std::span<const int> ids, const char* who, const char* what) {
    std::vector<int> sorted(ids.begin(), ids.end());
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end()) {
        throw InvalidInputException(std::string(who) + ": vertex " + std::to_string(*dup) + " is " +
                                    what + " twice");
    }
}

std::optional<int> component_without(const Mesh& mesh, std::span<const int> fixed,
                                     bool isolated_too) {
    const Topology& t = mesh.topology();
    std::vector<char> held(t.num_components, 0), counts(t.num_components, isolated_too ? 1 : 0);
    for (const int v : fixed)
        held[t.component[v]] = 1;
    for (int f = 0; f < mesh.num_faces(); ++f)
        counts[t.component[mesh.faces()(f, 0)]] = 1;
    for (int c = 0; c < t.num_components; ++c) {
        if (counts[c] && !held[c])
            return c;
    }
    return std::nullopt;
}

std::string describe_component(const Mesh& mesh, int c) {
    const Topology& t = mesh.topology();
    const auto example = std::find(t.component.begin(), t.component.end(), c) - t.component.begin();
    const auto size = std::count(t.component.begin(), t.component.end(), c);
    return "connected component " + std::to_string(c) + " (" + std::to_string(size) +
           " vertices, e.g. vertex " + std::to_string(example) + ")";
}

void check_targets(const MatrixXd& targets, size_t count, const char* who, const char* what) {
    if (targets.rows() != static_cast<Eigen::Index>(count) || targets.cols() != 3) {
        throw InvalidInputException(std::string(who) + ": expected " + std::to_string(count) +
                                    " by 3 " + what + " targets, got " +
                                    std::to_string(targets.rows()) + " by " +
                                    std::to_string(targets.cols()));
    }
    if (!targets.allFinite())
        throw InvalidInputException(std::string(who) + ": the " + what +
                                    " targets must be finite (one is NaN or infinite)");
}

}  // namespace lapedit
