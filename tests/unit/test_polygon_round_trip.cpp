// In → edit → out: a polygon mesh deformed and saved as OFF, OBJ and PLY reads back with the
// faces it was opened with (same polygons, order and corner order) and the deformed positions,
// for a non-planar quad patch, a mixed triangle / quad / pentagon mesh and the polygon files of
// Debian's assimp-testmodels (concave_polygon.obj, testmixed.obj, Cube.off).
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/mesh.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;

// The first vertex of the first polygon held, the corner of that polygon farthest from it
// moved along the polygon's normal by a tenth of the mesh's size: least squares, and ARAP where
// the mesh is a closed surface.
MatrixXd deformed(const Mesh& mesh) {
    const MatrixXd& V = mesh.positions();
    const std::span<const int> first = mesh.polygons().polygon(0);
    int far = first[1];
    for (const int c : first) {
        if ((V.row(c) - V.row(first[0])).norm() > (V.row(far) - V.row(first[0])).norm())
            far = c;
    }
    const double size = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    const std::vector<int> anchors = {first[0], far};
    MatrixXd T(2, 3);
    T.row(0) = V.row(first[0]);
    T.row(1) = V.row(far) + Eigen::RowVector3d(0.03, 0.05, 0.1) * size;
    return least_squares_editing(mesh, anchors, T, EditingOptions{});
}

void expect_round_trips(const Mesh& mesh, const std::string& name) {
    ASSERT_TRUE(mesh.has_polygons());
    Mesh edited = mesh;
    edited.set_positions(deformed(mesh));
    EXPECT_GT((edited.positions() - mesh.positions()).cwiseAbs().maxCoeff(), 1e-3)
        << name << ": the edit moved nothing";
    for (const char* ext : {".off", ".obj", ".ply"}) {
        SCOPED_TRACE(name + ext);
        const std::string path = test::temp_dir() + "/" + name + ext;
        write_mesh(edited, path);
        const Mesh back = read_mesh(path);
        ASSERT_TRUE(back.has_polygons());
        EXPECT_EQ(lapedit::test::face_corner_lists(back), lapedit::test::face_corner_lists(mesh));
        EXPECT_EQ(back.positions(), edited.positions());  // bit for bit
    }
}

TEST(PolygonRoundTrip, a_non_planar_quad_patch_and_a_mixed_mesh_keep_their_faces) {
    // A 3 by 2 grid of quads with one corner lifted (non-planar quads around it).
    expect_round_trips(lapedit::test::non_planar_quad_patch(), "non_planar");

    // A triangle, a quad and a pentagon sharing edges.
    MatrixXd W(8, 3);
    W << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0.2, 1.5, 2, 0, 0.5, -1, 0;
    const Mesh mixed = polygon_mesh(W, {0, 3, 7, 12}, {0, 7, 1, 0, 1, 4, 3, 1, 2, 5, 6, 4});
    ASSERT_EQ(mixed.polygons().degree(0), 3);
    ASSERT_EQ(mixed.polygons().degree(2), 5);
    expect_round_trips(mixed, "mixed");
}

TEST(PolygonRoundTrip, the_assimp_polygon_files_open_deform_and_save_with_their_faces) {
    const fs::path models = fs::path(LAPEDIT_BIN_DIR).parent_path() / "assimp-data" / "models";
    if (!fs::is_directory(models))
        FAIL() << "run tests/fetch_assimp_models.sh build/assimp-data";
    for (const char* file : {"OBJ/concave_polygon.obj", "OBJ/testmixed.obj", "OFF/Cube.off"}) {
        const Mesh mesh = read_mesh((models / file).string());
        expect_round_trips(mesh, fs::path(file).stem().string());
    }
    // The closed quad cube bent by ARAP too: its rotations over the quads' corner pairs.
    const Mesh cube = read_mesh((models / "OFF/Cube.off").string());
    const MatrixXd& V = cube.positions();
    MatrixXd T(2, 3);
    T.row(0) = V.row(0);
    T.row(1) = V.row(6) + Eigen::RowVector3d(0.2, 0.1, 0.0);
    const ArapResult r = arap_deform(cube, {0, 6}, {}, T, ArapOptions{});
    Mesh edited = cube;
    edited.set_positions(r.positions);
    const std::string path = test::temp_dir() + "/cube_arap.off";
    write_mesh(edited, path);
    const Mesh back = read_mesh(path);
    EXPECT_EQ(lapedit::test::face_corner_lists(back), lapedit::test::face_corner_lists(cube));
    EXPECT_EQ(back.positions(), r.positions);
    EXPECT_GT((r.positions - V).cwiseAbs().maxCoeff(), 0.05);
}

}  // namespace
}  // namespace lapedit
