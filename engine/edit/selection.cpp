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
    const Topology& t = mesh.topology();
    for (const int v : selection) {
        if (v < 0 || v >= mesh.num_vertices())
            continue;
        for (const int w : t.neighbors(v))
            mask[w] = 1;
    }
    return ids_of(mask);
}

std::vector<int> shrink_selection(const Mesh& mesh, const std::vector<int>& selection) {
    const std::vector<char> mask = mask_of(mesh.num_vertices(), selection);
    std::vector<char> kept = mask;
    const Topology& t = mesh.topology();
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!mask[v])
            continue;
        for (const int w : t.neighbors(v)) {
            if (!mask[w]) {
                kept[v] = 0;
                break;
            }
        }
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
