#include "engine/edit/selection.h"

#include <algorithm>

#include "engine/geometry/mesh/vertex_mask.h"

namespace lapedit {

namespace {

std::vector<char> mask_of(int n, const std::vector<int>& ids) {
    std::vector<char> mask(n, 0);
    for (const int v : ids) {
        if (v >= 0 && v < n)
            mask[v] = 1;
    }
    return mask;
}

// Calls f(w) for the vertices one ring from v: on a polygon mesh every other corner of the
// polygons around v (a quad's diagonal corners too, both of them, as the polygon operators
// couple them), else the Topology's neighbours. A corner may come more than once.
template <typename F>
void for_each_neighbor(const Mesh& mesh, int v, F&& f) {
    if (mesh.has_polygons()) {
        const PolygonFaces& P = mesh.polygons();
        for (const int p : P.polygons_of(v)) {
            for (const int w : P.polygon(p)) {
                if (w != v)
                    f(w);
            }
        }
        return;
    }
    for (const int w : mesh.topology().neighbors(v))
        f(w);
}

void sort_unique(std::vector<int>& ids) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

}  // namespace

std::vector<int> combine_selection(const std::vector<int>& selection, std::vector<int> ids,
                                   SelectOp op) {
    sort_unique(ids);
    if (op == SelectOp::Set)
        return ids;
    std::vector<int> current = selection;
    sort_unique(current);
    std::vector<int> out;
    if (op == SelectOp::Add) {
        std::set_union(current.begin(), current.end(), ids.begin(), ids.end(),
                       std::back_inserter(out));
    } else {
        std::set_difference(current.begin(), current.end(), ids.begin(), ids.end(),
                            std::back_inserter(out));
    }
    return out;
}

std::vector<int> grow_selection(const Mesh& mesh, const std::vector<int>& selection) {
    std::vector<char> mask = mask_of(mesh.num_vertices(), selection);
    for (const int v : selection) {
        if (v < 0 || v >= mesh.num_vertices())
            continue;
        for_each_neighbor(mesh, v, [&](int w) { mask[w] = 1; });
    }
    return ids_of(mask);
}

std::vector<int> shrink_selection(const Mesh& mesh, const std::vector<int>& selection) {
    const std::vector<char> mask = mask_of(mesh.num_vertices(), selection);
    std::vector<char> kept = mask;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (mask[v])
            for_each_neighbor(mesh, v, [&](int w) { kept[v] &= mask[w]; });
    }
    return ids_of(kept);
}

std::vector<int> connected_part(const Mesh& mesh, const std::vector<int>& region,
                                const std::vector<int>& seeds) {
    const int n = mesh.num_vertices();
    std::vector<char> inside = region.empty() ? std::vector<char>(n, 1) : mask_of(n, region);
    std::vector<char> reached(n, 0);
    std::vector<int> stack;
    for (const int v : seeds) {
        if (v >= 0 && v < n && inside[v] && !reached[v]) {
            reached[v] = 1;
            stack.push_back(v);
        }
    }
    const Topology& t = mesh.topology();
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (const int w : t.neighbors(v)) {
            if (inside[w] && !reached[w]) {
                reached[w] = 1;
                stack.push_back(w);
            }
        }
    }
    return ids_of(reached);
}

std::vector<int> invert_selection(const Mesh& mesh, const std::vector<int>& selection) {
    std::vector<char> mask = mask_of(mesh.num_vertices(), selection);
    for (char& m : mask)
        m = !m;
    return ids_of(mask);
}

}  // namespace lapedit
