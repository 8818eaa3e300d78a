#include "engine/geometry/mesh/mesh_statistics.h"

#include <algorithm>
#include <cassert>
#include <deque>

namespace lapedit {

namespace {

// Index of the undirected edge {a, b} in Topology::edges. The edges are sorted
// lexicographically with edges(e, 0) < edges(e, 1), so those whose smaller end is u are
// contiguous and in the order of u's (ascending) neighbours above u: no hash map needed.
class EdgeIndex {
public:
    explicit EdgeIndex(const Topology& t) : t_(t), start_(t.adjacency_offsets.size(), 0) {
        const int n = static_cast<int>(t.adjacency_offsets.size()) - 1;
        for (int v = 0; v < n; ++v) {
            const auto nb = t.neighbors(v);
            const auto above = std::upper_bound(nb.begin(), nb.end(), v);
            start_[v + 1] = start_[v] + static_cast<int>(nb.end() - above);
        }
    }
    int operator()(int a, int b) const {
        const int u = std::min(a, b), v = std::max(a, b);
        const auto nb = t_.neighbors(u);
        const auto above = std::upper_bound(nb.begin(), nb.end(), u);
        const int e = start_[u] + static_cast<int>(std::lower_bound(above, nb.end(), v) - above);
        assert(t_.edges(e, 0) == u && t_.edges(e, 1) == v);
        return e;
    }

private:
    const Topology& t_;
    std::vector<int> start_;
};

// Union-find with path halving, for the boundary loops.
int find_root(std::vector<int>& parent, int v) {
    while (parent[v] != v) {
        parent[v] = parent[parent[v]];
        v = parent[v];
    }
    return v;
}

}  // namespace

void bounding_box(const MatrixXd& V, Vector3d& lo, Vector3d& hi) {
    if (V.rows() == 0) {
        lo = hi = Vector3d::Zero();
        return;
    }
    lo = V.colwise().minCoeff().transpose();
    hi = V.colwise().maxCoeff().transpose();
}

MeshStatistics quick_statistics(const Mesh& mesh) {
    const Topology& t = mesh.topology();
    MeshStatistics s;
    s.vertices = mesh.num_vertices();
    s.faces = mesh.num_faces();
    s.polygons = mesh.num_polygons();
    s.edges = t.num_edges();
    s.isolated_vertices = static_cast<int>(t.isolated_vertices.size());
    // Each isolated vertex is a component of its own in the Topology.
    s.components = t.num_components - s.isolated_vertices;
    s.boundary_loops = static_cast<int>(t.boundary_loops.size());
    s.non_manifold_edges = static_cast<int>(t.non_manifold_edges.size());
    s.non_manifold_vertices = static_cast<int>(t.non_manifold_vertices.size());
    s.euler_characteristic = mesh.euler_characteristic();
    const int twice_genus = 2 - s.euler_characteristic - s.boundary_loops;
    if (s.components == 1 && t.is_manifold() && twice_genus >= 0 && twice_genus % 2 == 0)
        s.genus = twice_genus / 2;
    return s;
}

MeshStatistics mesh_statistics(const Mesh& mesh) {
    const Topology& t = mesh.topology();
    const MatrixXi& F = mesh.faces();
    const int nf = mesh.num_faces();
    const int ne = t.num_edges();

    MeshStatistics s;
    s.detailed = true;
    s.vertices = mesh.num_vertices();
    s.faces = nf;
    s.polygons = mesh.num_polygons();
    s.edges = ne;
    s.isolated_vertices = static_cast<int>(t.isolated_vertices.size());
    s.non_manifold_edges = static_cast<int>(t.non_manifold_edges.size());
    s.non_manifold_vertices = static_cast<int>(t.non_manifold_vertices.size());
    s.euler_characteristic = mesh.euler_characteristic();
    s.duplicate_faces = static_cast<int>(duplicate_faces(mesh.faces()).size());
    if (mesh.has_polygons()) {
        const PolygonFaces& polygons = mesh.polygons();
        for (int p = 0; p < polygons.num_polygons(); ++p) {
            const int degree = polygons.degree(p);
            (degree == 3 ? s.triangles : degree == 4 ? s.quads : s.larger_polygons) += 1;
        }
    } else {
        s.triangles = mesh.num_faces();
    }
    bounding_box(mesh.positions(), s.bbox_min, s.bbox_max);

    // Components that have faces, in order of first face.
    std::vector<int> index_of(t.num_components, -1);
    std::vector<ComponentStatistics> comps;
    const auto component_of = [&](int v) { return index_of[t.component[v]]; };
    for (int f = 0; f < nf; ++f) {
        int& i = index_of[t.component[F(f, 0)]];
        if (i < 0) {
            i = static_cast<int>(comps.size());
            comps.emplace_back();
        }
        ++comps[i].faces;
    }
    for (int v = 0; v < s.vertices; ++v) {
        if (component_of(v) >= 0)
            ++comps[component_of(v)].vertices;
    }
    for (int e = 0; e < ne; ++e)
        ++comps[component_of(t.edges(e, 0))].edges;
    // Boundary loops as connected pieces of the boundary edges, whatever the faces'
    // orientation (Topology::boundary_loops follows half-edges, so a boundary along which
    // the faces are not consistently oriented, as on a Moebius strip, comes out in pieces).
    std::vector<int> parent(s.vertices);
    for (int v = 0; v < s.vertices; ++v)
        parent[v] = v;
    std::vector<char> on_boundary(s.vertices, 0);
    for (int e = 0; e < ne; ++e) {
        if (t.edge_face_count[e] != 1)
            continue;
        const int a = t.edges(e, 0), b = t.edges(e, 1);
        on_boundary[a] = on_boundary[b] = 1;
        parent[find_root(parent, a)] = find_root(parent, b);
    }
    for (int v = 0; v < s.vertices; ++v) {
        if (on_boundary[v] && find_root(parent, v) == v) {
            ++comps[component_of(v)].boundary_loops;
            ++s.boundary_loops;
        }
    }
    for (const int e : t.non_manifold_edges)
        comps[component_of(t.edges(e, 0))].manifold = false;
    for (const int v : t.non_manifold_vertices) {
        if (component_of(v) >= 0)
            comps[component_of(v)].manifold = false;
    }

    // Orientation: each face's three edges with the direction the face walks them (true when
    // from the smaller id to the larger), and for each two-face edge its two faces.
    const EdgeIndex edge_index(t);
    std::vector<int> face_edge(3 * static_cast<size_t>(nf));
    std::vector<char> face_dir(3 * static_cast<size_t>(nf));
    std::vector<int> edge_faces(2 * static_cast<size_t>(ne), -1);
    for (int f = 0; f < nf; ++f) {
        for (int k = 0; k < 3; ++k) {
            const int a = F(f, k), b = F(f, (k + 1) % 3);
            const int e = edge_index(a, b);
            face_edge[3 * f + k] = e;
            face_dir[3 * f + k] = a < b;
            if (t.edge_face_count[e] == 2)
                edge_faces[2 * e + (edge_faces[2 * e] < 0 ? 0 : 1)] = f;
        }
    }
    const auto direction = [&](int f, int e) {
        for (int k = 0; k < 3; ++k) {
            if (face_edge[3 * f + k] == e)
                return face_dir[3 * f + k] != 0;
        }
        return false;
    };
    // Breadth-first over faces across two-face edges: flip[g] is whether face g must be
    // reversed to agree with the first face of its component. Two faces agree on an edge when
    // they walk it in opposite directions.
    std::vector<signed char> flip(nf, -1);
    std::deque<int> queue;
    for (int seed = 0; seed < nf; ++seed) {
        if (flip[seed] >= 0)
            continue;
        ComponentStatistics& c = comps[component_of(F(seed, 0))];
        flip[seed] = 0;
        queue.push_back(seed);
        while (!queue.empty()) {
            const int f = queue.front();
            queue.pop_front();
            for (int k = 0; k < 3; ++k) {
                const int e = face_edge[3 * f + k];
                if (t.edge_face_count[e] != 2)
                    continue;
                const int g = edge_faces[2 * e] == f ? edge_faces[2 * e + 1] : edge_faces[2 * e];
                const bool same_direction = (face_dir[3 * f + k] != 0) == direction(g, e);
                if (same_direction)
                    c.consistently_oriented = false;
                const signed char want = static_cast<signed char>(flip[f] ^ same_direction);
                if (flip[g] < 0) {
                    flip[g] = want;
                    queue.push_back(g);
                } else if (flip[g] != want) {
                    c.orientable = false;
                }
            }
        }
    }

    for (ComponentStatistics& c : comps) {
        c.euler_characteristic = c.vertices - c.edges + c.faces;
        const int twice_genus = 2 - c.euler_characteristic - c.boundary_loops;
        if (c.manifold && c.orientable && twice_genus >= 0 && twice_genus % 2 == 0)
            c.genus = twice_genus / 2;
        s.orientable = s.orientable && c.orientable;
        s.consistently_oriented = s.consistently_oriented && c.consistently_oriented;
    }
    std::stable_sort(comps.begin(), comps.end(),
                     [](const ComponentStatistics& a, const ComponentStatistics& b) {
                         return a.faces > b.faces;
                     });
    s.components = static_cast<int>(comps.size());
    if (comps.size() == 1)
        s.genus = comps.front().genus;
    s.per_component = std::move(comps);
    return s;
}

}  // namespace lapedit
