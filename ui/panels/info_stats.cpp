#include "ui/panels/info_stats.h"

#include <algorithm>
#include <cassert>
#include <cstdarg>
#include <cstdio>
#include <deque>
#include <filesystem>

namespace lapedit::ui {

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

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

std::string format(const char* fmt, ...) {
    char text[256];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    return text;
}

// The genus, or why there is none; before the orientation check it says what it assumes.
std::string genus_text(const MeshStatistics& s) {
    if (s.genus)
        return std::to_string(*s.genus) + (s.detailed ? "" : " (if orientable)");
    if (s.components == 0)
        return "-";
    if (s.non_manifold_edges > 0 || s.non_manifold_vertices > 0)
        return "- (non-manifold)";
    if (s.detailed && !s.orientable)
        return "- (non-orientable)";
    if (s.components > 1)
        return "- (" + std::to_string(s.components) + " components)";
    return "-";
}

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
    s.edges = ne;
    s.isolated_vertices = static_cast<int>(t.isolated_vertices.size());
    s.non_manifold_edges = static_cast<int>(t.non_manifold_edges.size());
    s.non_manifold_vertices = static_cast<int>(t.non_manifold_vertices.size());
    s.euler_characteristic = mesh.euler_characteristic();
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

const char* phase_name(SolveStatus::Phase phase) {
    switch (phase) {
        case SolveStatus::Phase::Idle:
            return "idle";
        case SolveStatus::Phase::Preparing:
            return "preparing";
        case SolveStatus::Phase::Solving:
            return "solving";
    }
    return "?";
}

std::string progress_text(const SolveStatus& status, bool busy,
                          std::chrono::steady_clock::time_point now, double busy_seconds) {
    char text[64];
    if (status.phase != SolveStatus::Phase::Idle) {
        const double seconds =
            std::max(0.0, std::chrono::duration<double>(now - status.since).count());
        std::snprintf(text, sizeof text, "%s... %.1f s", phase_name(status.phase), seconds);
        return text;
    }
    if (!busy)
        return {};
    if (busy_seconds < 0)
        return "working...";
    std::snprintf(text, sizeof text, "working... %.1f s", busy_seconds);
    return text;
}

std::vector<InfoRow> mesh_rows(const MeshStatistics& s, const std::string& mesh_path) {
    std::vector<InfoRow> rows;
    if (!mesh_path.empty())
        rows.push_back({"Mesh", std::filesystem::path(mesh_path).filename().string()});
    rows.insert(rows.end(), {
                                {"Vertices", std::to_string(s.vertices)},
                                {"Faces", std::to_string(s.faces)},
                                {"Edges", std::to_string(s.edges)},
                                {"Components", std::to_string(s.components)},
                                {"Boundary loops", std::to_string(s.boundary_loops)},
                                {"Euler char. V-E+F", std::to_string(s.euler_characteristic)},
                                {"Genus", genus_text(s)},
                                {"Isolated vertices", std::to_string(s.isolated_vertices)},
                                {"Non-manifold edges", std::to_string(s.non_manifold_edges)},
                                {"Non-manifold vertices", std::to_string(s.non_manifold_vertices)},
                            });
    return rows;
}

std::vector<InfoRow> detail_rows(const MeshStatistics& s) {
    const char* orientation = !s.orientable             ? "non-orientable"
                              : s.consistently_oriented ? "consistent"
                                                        : "orientable, faces flipped";
    return {{"Orientation", orientation},
            {"Boundary loops", std::to_string(s.boundary_loops)},
            {"Genus", genus_text(s)}};
}

std::vector<InfoRow> bounds_rows(const MatrixXd& V, double rest_diagonal) {
    Vector3d lo, hi;
    bounding_box(V, lo, hi);
    const Vector3d size = hi - lo;
    return {{"Bounds min", format("%.4g %.4g %.4g", lo.x(), lo.y(), lo.z())},
            {"Bounds max", format("%.4g %.4g %.4g", hi.x(), hi.y(), hi.z())},
            {"Size", format("%.4g x %.4g x %.4g", size.x(), size.y(), size.z())},
            {"Diagonal", format("%.4g (rest %.4g)", size.norm(), rest_diagonal)}};
}

std::vector<InfoRow> editing_rows(const EditorView& view,
                                  std::chrono::steady_clock::time_point now) {
    const Document& doc = view.doc();
    const Editor& editor = view.editor;
    const auto handles = std::count_if(doc.anchors.begin(), doc.anchors.end(), [](const Anchor& a) {
        return a.kind == AnchorKind::Handle;
    });
    const auto fixed = static_cast<std::ptrdiff_t>(doc.anchors.size()) - handles;
    std::vector<InfoRow> rows;
    rows.push_back(
        {"Anchors", format("%zu (%td handles, %td fixed)", doc.anchors.size(), handles, fixed)});
    rows.push_back({"Region of interest", doc.roi.empty()
                                              ? std::string("whole mesh")
                                              : std::to_string(doc.roi.size()) + " vertices"});
    rows.push_back({"Method", std::string(to_string(doc.deform.method)) +
                                  (doc.deform.hard ? ", hard constraints" : "")});
    const SolveStatus status = editor.solve_status();
    if (status.phase == SolveStatus::Phase::Idle) {
        rows.push_back({"Solver", editor.busy() ? "idle, results pending" : "idle"});
    } else {
        const double seconds =
            std::max(0.0, std::chrono::duration<double>(now - status.since).count());
        rows.push_back({"Solver", format("%s %.1f s", phase_name(status.phase), seconds)});
    }
    // A structure found in the solver's cache is not prepared again: its prepare time is 0.
    const double prepare = editor.last_prepare_ms(), solve = editor.last_solve_ms();
    rows.push_back({"Last prepare", prepare > 0 ? format("%.1f ms", prepare)
                                                : std::string(solve > 0 ? "cached" : "-")});
    rows.push_back({"Last solve", solve > 0 ? format("%.2f ms", solve) : std::string("-")});
    // Always a row (the layout stays put): the current state's problem, or "none".
    const std::string problem = editor.problem();
    rows.push_back({"Problem", problem.empty() ? std::string("none") : problem});
    if (!editor.last_energies().empty()) {
        rows.push_back(
            {"ARAP energy", format("%.4g (%zu iterations)", editor.last_energies().back(),
                                   editor.last_energies().size())});
    }
    rows.push_back({"Frame", format("%.1f ms (%.0f fps)", view.frame_ms,
                                    view.frame_ms > 0 ? 1000.0 / view.frame_ms : 0.0)});
    return rows;
}

StatusLine status_line(const EditorView& view, const UiState& ui,
                       std::chrono::steady_clock::time_point now, double busy_seconds) {
    StatusLine line;
    line.progress =
        progress_text(view.editor.solve_status(), view.editor.busy(), now, busy_seconds);
    line.file = view.mesh_path.empty() ? std::string("(generated mesh)")
                                       : std::filesystem::path(view.mesh_path).filename().string();
    if (view.unsaved)
        line.file += "*";
    // The document's current problem first: it stays while it holds and clears with the next
    // command that succeeds; ui.status holds the app's own messages.
    line.problem = view.editor.problem();
    line.status = line.problem.empty() ? ui.status : line.problem;
    line.frame = format("%.1f ms", view.frame_ms);
    return line;
}

const MeshStatistics& MeshStatisticsCache::get(const Mesh& mesh) {
    const Topology* t = &mesh.topology();
    if (t != topology_ || mesh.num_vertices() != vertices_ || mesh.num_faces() != faces_ ||
        t->num_edges() != edges_) {
        stats_ = mesh_statistics(mesh);
        topology_ = t;
        vertices_ = mesh.num_vertices();
        faces_ = mesh.num_faces();
        edges_ = t->num_edges();
    }
    return stats_;
}

}  // namespace lapedit::ui
