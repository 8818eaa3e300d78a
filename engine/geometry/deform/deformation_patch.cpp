#include "engine/geometry/deform/deformation_patch.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/mesh/checks.h"

namespace lapedit {

DeformationPatch make_deformation_patch(const Mesh& mesh, const std::vector<int>& handles,
                                        const std::vector<int>& roi, int rings, const char* who) {
    const int n = mesh.num_vertices();
    check_vertex_ids(mesh, handles, who);
    check_distinct_ids(handles, who, "given as a handle");
    for (const int v : roi) {
        if (v < 0 || v >= n) {
            throw InvalidInputException(std::string(who) + ": region-of-interest vertex " +
                                        std::to_string(v) + " is out of range (the mesh has " +
                                        std::to_string(n) + " vertices)");
        }
    }

    DeformationPatch patch;
    patch.local.assign(n, -1);
    if (roi.empty()) {
        // Constants are in the kernel of every Laplacian-based energy: each component needs a
        // handle to fix its translation.
        require_anchor_per_component(mesh, handles, who);
        patch.whole_mesh = true;
        patch.vertices.resize(n);
        std::iota(patch.vertices.begin(), patch.vertices.end(), 0);
        std::iota(patch.local.begin(), patch.local.end(), 0);
        patch.layer_end = {n};
        return patch;
    }

    std::vector<int> layer(n, -1);  // 0 = ROI, r = ring r
    for (const int v : roi)
        layer[v] = 0;
    for (size_t i = 0; i < handles.size(); ++i) {
        if (layer[handles[i]] != 0) {
            throw InvalidInputException(std::string(who) + ": handle " + std::to_string(i) +
                                        " (vertex " + std::to_string(handles[i]) +
                                        ") is outside the region of interest");
        }
    }
    // A component lying wholly inside the ROI needs a handle, as with no ROI.
    std::vector<int> known = handles;
    for (int v = 0; v < n; ++v) {
        if (layer[v] != 0)
            known.push_back(v);
    }
    require_anchor_per_component(mesh, known, who);

    for (int v = 0; v < n; ++v) {
        if (layer[v] == 0)
            patch.vertices.push_back(v);
    }
    patch.layer_end.push_back(patch.size());
    const Topology& t = mesh.topology();
    for (int r = 1; r <= rings; ++r) {
        const int begin = r == 1 ? 0 : patch.layer_end[r - 2];
        const int end = patch.layer_end[r - 1];
        std::vector<int> ring;
        const auto visit = [&](int u) {
            if (layer[u] < 0) {
                layer[u] = r;
                ring.push_back(u);
            }
        };
        for (int k = begin; k < end; ++k) {
            const int v = patch.vertices[k];
            for (const int u : t.neighbors(v))
                visit(u);
            // The polygon operators couple every corner of a polygon (its diagonals too).
            if (mesh.has_polygons()) {
                for (const int p : mesh.polygons().polygons_of(v)) {
                    for (const int u : mesh.polygons().polygon(p))
                        visit(u);
                }
            }
        }
        std::sort(ring.begin(), ring.end());
        patch.vertices.insert(patch.vertices.end(), ring.begin(), ring.end());
        patch.layer_end.push_back(patch.size());
    }
    for (int k = 0; k < patch.size(); ++k)
        patch.local[patch.vertices[k]] = k;
    return patch;
}

bool deformation_patch_unchanged(const Mesh& mesh, const DeformationPatch& patch,
                                 const std::vector<int>& handles, int rings, const char* who) {
    std::vector<int> roi;
    if (!patch.whole_mesh)
        roi.assign(patch.vertices.begin(), patch.vertices.begin() + patch.roi_size());
    return make_deformation_patch(mesh, handles, roi, rings, who).vertices == patch.vertices;
}

void check_deformation_targets(const MatrixXd& targets, size_t num_handles, const char* who) {
    check_targets(targets, num_handles, who, "handle");
}

}  // namespace lapedit
