// Every mesh libcgal-demo ships opens and deforms, the multi-component ones with an anchor per
// component: holes, several components, isolated vertices, degenerate faces, non-manifold ones.
// Each is read and deformed by least squares; the smaller ones by hard constraints, the
// bi-Laplacian and ARAP as well.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

std::vector<std::string> cgal_mesh_files() {
    std::vector<std::string> files;
    const std::filesystem::path dir = std::filesystem::path(test::cgal_mesh_path(""));
    if (!std::filesystem::is_directory(dir))
        return files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".off" || ext == ".ply" || ext == ".stl"))
            files.push_back(entry.path().filename().string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

// One fixed anchor per connected component (its lowest vertex id) and one handle: the vertex of
// the largest component farthest from that component's anchor. Targets: the fixed anchors at
// rest, the handle moved by 5 % of the bounding-box diagonal along z.
struct Controls {
    std::vector<int> anchors;  // fixed ones first, the handle last
    MatrixXd targets;          // #anchors by 3
    double diagonal = 0;
};

Controls controls_for(const Mesh& mesh) {
    const Topology& topology = mesh.topology();
    const MatrixXd& V = mesh.positions();
    std::vector<int> first(topology.num_components, -1), size(topology.num_components, 0);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const int c = topology.component[v];
        if (first[c] < 0)
            first[c] = v;
        ++size[c];
    }
    const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    int handle = -1;
    double farthest = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const double d = (V.row(v) - V.row(first[largest])).norm();
        if (topology.component[v] == largest && d > farthest) {
            farthest = d;
            handle = v;
        }
    }
    Controls c;
    c.anchors = first;
    c.diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    if (handle >= 0)
        c.anchors.push_back(handle);
    c.targets.resize(static_cast<Eigen::Index>(c.anchors.size()), 3);
    for (size_t i = 0; i < c.anchors.size(); ++i)
        c.targets.row(static_cast<Eigen::Index>(i)) = V.row(c.anchors[i]);
    if (handle >= 0)
        c.targets(c.targets.rows() - 1, 2) += 0.05 * c.diagonal;
    return c;
}

// The deformed mesh is finite, its handle moved, and a fixed anchor stayed near its target.
void expect_deformed(const std::string& what, const Mesh& mesh, const Controls& c,
                     const MatrixXd& X, double tolerance) {
    ASSERT_EQ(X.rows(), mesh.num_vertices()) << what;
    ASSERT_TRUE(X.allFinite()) << what;
    const int handle = c.anchors.back();
    EXPECT_GT((X.row(handle) - mesh.positions().row(handle)).norm(), 0.01 * c.diagonal) << what;
    EXPECT_LT((X.row(c.anchors[0]) - c.targets.row(0)).norm(), tolerance * c.diagonal) << what;
}

}  // namespace

TEST(CgalMeshes, every_mesh_opens_and_deforms_with_an_anchor_per_component) {
    const std::vector<std::string> files = cgal_mesh_files();
    // tests/fetch_cgal_meshes.sh unpacks 143 (138 OFF, 3 PLY, 2 STL); a missing folder fails.
    ASSERT_GE(files.size(), 140u) << "libcgal-demo meshes missing: run tests/fetch_cgal_meshes.sh";
    int several_components = 0, all_methods = 0;
    std::vector<std::string> point_sets;
    for (const std::string& name : files) {
        SCOPED_TRACE(name);
        const Mesh mesh = read_mesh(test::cgal_mesh_path(name));
        ASSERT_GT(mesh.num_vertices(), 0);
        if (mesh.num_faces() == 0) {
            // A point cloud (b9.ply): it opens, but there is no surface to deform.
            point_sets.push_back(name);
            continue;
        }
        const Controls c = controls_for(mesh);
        ASSERT_GE(c.anchors.size(), 2u);
        if (mesh.topology().num_components > 1)
            ++several_components;

        EditingOptions options;
        options.restore_anchors = true;
        expect_deformed("least squares", mesh, c,
                        least_squares_editing(mesh, c.anchors, c.targets, options), 1e-9);
        if (mesh.num_vertices() > 6000)
            continue;
        ++all_methods;
        HardEditingData hard;
        hard_editing_precompute(mesh, c.anchors, options, hard);
        expect_deformed("hard", mesh, c, hard_editing_solve(hard, c.targets), 1e-9);
        expect_deformed("bi-Laplacian", mesh, c, bilaplacian_deform(mesh, c.anchors, {}, c.targets),
                        1e-9);
        ArapOptions arap;
        arap.iterations = 3;
        expect_deformed("ARAP", mesh, c,
                        arap_deform(mesh, c.anchors, {}, c.targets, arap).positions, 1e-9);
    }
    // The set has meshes of several components (the case an anchor per component is for).
    EXPECT_GT(several_components, 0);
    EXPECT_GT(all_methods, 100);
    EXPECT_LE(point_sets.size(), 2u) << point_sets.front();
}
