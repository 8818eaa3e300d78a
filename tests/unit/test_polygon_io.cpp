// Polygon meshes keep their faces: the Mesh's polygons, the readers and writers of OFF, OBJ and
// PLY (same faces, order and corner order), STL's triangulation, refused repeated corners, and
// the polygon files of Debian's assimp-testmodels.

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/mesh.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;

std::string polygon_io_error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Exception& e) {
        return e.what();
    }
    return "";
}

bool polygon_io_contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// Writes `mesh` as `ext` and reads it back.
Mesh round_trip(const Mesh& mesh, const std::string& ext) {
    const std::string path = test::temp_dir() + "/round_trip" + ext;
    write_mesh(mesh, path);
    return read_mesh(path);
}

// A triangle, a quad and a pentagon sharing edges, plus an isolated vertex (id 8).
Mesh mixed_mesh() {
    MatrixXd V(9, 3);
    V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0.2, 1.5, 2, 0, 0.5, -1, 0, 9, 9, 9;
    return polygon_mesh(V, {0, 3, 7, 12}, {0, 7, 1, 0, 1, 4, 3, 1, 2, 5, 6, 4});
}

TEST(PolygonMesh, keeps_its_faces_beside_the_fan_triangles) {
    const Mesh mesh = mixed_mesh();
    ASSERT_TRUE(mesh.has_polygons());
    EXPECT_EQ(mesh.num_polygons(), 3);
    EXPECT_EQ(mesh.num_faces(), 1 + 2 + 3);
    const PolygonFaces& p = mesh.polygons();
    EXPECT_EQ(p.triangle_offsets, (std::vector<int>{0, 1, 3, 6}));
    EXPECT_EQ(p.triangle_polygon, (std::vector<int>{0, 1, 1, 2, 2, 2}));
    // Fan: corner 0 with each consecutive pair.
    EXPECT_EQ(mesh.faces().row(1), Eigen::RowVector3i(0, 1, 4));
    EXPECT_EQ(mesh.faces().row(2), Eigen::RowVector3i(0, 4, 3));
    EXPECT_EQ(mesh.faces().row(5), Eigen::RowVector3i(1, 6, 4));
    // Polygon edges have no diagonals: 3 + 4 + 5 sides, 2 shared (0-1, 1-4).
    EXPECT_EQ(p.edges.rows(), 10);
    for (int e = 0; e < p.edges.rows(); ++e) {
        EXPECT_FALSE(p.edges(e, 0) == 0 && p.edges(e, 1) == 4) << "the quad's diagonal";
        EXPECT_FALSE(p.edges(e, 0) == 1 && p.edges(e, 1) == 6) << "a pentagon diagonal";
    }
    // The topology (of the triangles) has the diagonals; the Euler characteristic is the same.
    EXPECT_EQ(mesh.topology().num_edges(), 10 + 1 + 2);
    EXPECT_EQ(mesh.euler_characteristic(), 8 - 10 + 3);
    // Copies share the polygons, and new positions keep them.
    Mesh moved = mesh;
    MatrixXd V = mesh.positions();
    V.col(0) *= 2.0;
    moved.set_positions(V);
    EXPECT_EQ(lapedit::test::face_corner_lists(moved), lapedit::test::face_corner_lists(mesh));
}

TEST(PolygonMesh, all_triangles_is_a_triangle_mesh) {
    MatrixXd V(4, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
    const Mesh mesh = polygon_mesh(V, {0, 3, 6}, {0, 1, 2, 1, 3, 2});
    EXPECT_FALSE(mesh.has_polygons());
    EXPECT_EQ(mesh.num_polygons(), 2);
    MatrixXi F(2, 3);
    F << 0, 1, 2, 1, 3, 2;
    EXPECT_EQ(mesh.faces(), F);
}

TEST(PolygonMesh, a_repeated_corner_is_refused_naming_the_face) {
    MatrixXd V = MatrixXd::Random(6, 3);
    // Face 1 repeats vertex 2 non-adjacently, a spike 2 3 2 (3 appears once: no bridge); none
    // of its fan triangles (1 2 3) (1 3 2) (1 2 4) repeats a vertex.
    const std::string error = polygon_io_error_of([&] {
        polygon_mesh(V, {0, 3, 8}, {0, 1, 2, 1, 2, 3, 2, 4});
    });
    EXPECT_TRUE(polygon_io_contains(error, "face 1 is degenerate (repeats vertex 2)")) << error;
    EXPECT_TRUE(polygon_io_contains(polygon_io_error_of([&] {
                                        polygon_mesh(V, {0, 4}, {0, 1, 1, 2});
                                    }),
                                    "face 0 is degenerate (repeats vertex 1)"));
    EXPECT_EQ(repeated_corner(std::vector<int>{0, 1, 0}), 0);
    EXPECT_EQ(repeated_corner(std::vector<int>{0, 1, 1}), 1);
    EXPECT_EQ(repeated_corner(std::vector<int>{0, 1, 2, 3}), -1);
    // A double spike (a b a c): both edges are bridges, nothing is left of the polygon.
    EXPECT_EQ(repeated_corner(std::vector<int>{0, 1, 0, 2}), 0);
    EXPECT_EQ(repeated_corner(std::vector<int>{1, 2, 3, 2, 4}), 2);

    for (const char* ext : {".off", ".obj", ".ply"}) {
        SCOPED_TRACE(ext);
        std::string text;
        if (std::string(ext) == ".off")
            text = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0 1 2\n5 1 4 2 3 2\n";
        else if (std::string(ext) == ".obj")
            text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 2 5 3 4 3\n";
        else
            text =
                "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n3 0 1 2\n5 1 4 2 3 2\n";
        const std::string path = test::write_temp_file(std::string("repeat") + ext, text);
        const std::string error = polygon_io_error_of([&] { read_mesh(path); });
        EXPECT_TRUE(polygon_io_contains(error, path)) << error;
        EXPECT_TRUE(polygon_io_contains(error, "degenerate (repeats vertex")) << error;
        EXPECT_TRUE(std::string(ext) == ".ply" ? polygon_io_contains(error, "face 1")
                                               : polygon_io_contains(error, "face 1 is"))
            << error;
    }
}

TEST(PolygonMesh, a_polygon_with_a_hole_cut_open_along_a_bridge_is_kept) {
    // The square 0 1 2 3 around the square 4 5 6 7, joined by the bridge 0-4.
    MatrixXd V(8, 3);
    V << 0, 0, 0, 3, 0, 0, 3, 3, 0, 0, 3, 0, 1, 1, 0, 1, 2, 0, 2, 2, 0, 2, 1, 0;
    const std::vector<int> keyhole{0, 1, 2, 3, 0, 4, 5, 6, 7, 4};
    EXPECT_EQ(repeated_corner(keyhole), -1);
    const Mesh mesh = polygon_mesh(V, {0, 10}, keyhole);
    ASSERT_TRUE(mesh.has_polygons());
    EXPECT_EQ(lapedit::test::face_corner_lists(mesh), (std::vector<std::vector<int>>{keyhole}));
    // Corner 0 is a bridge end: the fan triangles that meet it again are left out.
    EXPECT_EQ(mesh.num_faces(), 8 - 2);
    EXPECT_EQ(lapedit::test::face_corner_lists(round_trip(mesh, ".obj")),
              lapedit::test::face_corner_lists(mesh));
}

TEST(PolygonIo, quads_mixed_degrees_and_a_non_planar_quad_round_trip_in_off_obj_ply) {
    for (const Mesh& mesh : {lapedit::test::non_planar_quad_patch(), mixed_mesh()}) {
        for (const char* ext : {".off", ".obj", ".ply"}) {
            SCOPED_TRACE(ext);
            const Mesh back = round_trip(mesh, ext);
            ASSERT_TRUE(back.has_polygons());
            EXPECT_EQ(lapedit::test::face_corner_lists(back),
                      lapedit::test::face_corner_lists(mesh));
            EXPECT_EQ(back.faces(), mesh.faces());
            EXPECT_EQ(back.positions(), mesh.positions());  // bit for bit, the non-planar z too
            EXPECT_EQ(back.polygons().triangle_offsets, mesh.polygons().triangle_offsets);
        }
    }
}

TEST(PolygonIo, the_file_text_lists_the_polygons_as_read) {
    const std::string off = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0.5\n4 0 1 2 3\n3 1 4 2\n";
    const Mesh mesh = read_mesh(test::write_temp_file("two.off", off));
    std::ostringstream text;
    write_off(mesh, text);
    EXPECT_EQ(text.str(), off);
    std::ostringstream obj;
    write_obj(mesh, obj);
    EXPECT_TRUE(polygon_io_contains(obj.str(), "f 1 2 3 4\nf 2 5 3\n")) << obj.str();
    std::ostringstream ply;
    write_ply(mesh, ply);
    EXPECT_TRUE(polygon_io_contains(ply.str(), "element face 2\n")) << ply.str();
    EXPECT_TRUE(polygon_io_contains(ply.str(), "4 0 1 2 3\n3 1 4 2\n")) << ply.str();
}

TEST(PolygonIo, stl_writes_the_fan_triangulation_and_says_so) {
    const Mesh mesh = lapedit::test::non_planar_quad_patch();
    const std::string dir = test::temp_dir();
    const std::string path = dir + "/quads.stl";
    write_mesh(mesh, path);
    const Mesh back = read_mesh(path);
    EXPECT_FALSE(back.has_polygons());
    EXPECT_EQ(back.num_faces(), 12);
    EXPECT_EQ(write_mesh_note(mesh, path),
              path +
                  ": STL holds triangles only; the 6 polygons are written as their 12 fan "
                  "triangles");
    EXPECT_EQ(write_mesh_note(mesh, dir + "/quads.obj"), "");
    std::ifstream in(path, std::ios::binary);
    std::string header(80, '\0');
    in.read(header.data(), 80);
    EXPECT_TRUE(polygon_io_contains(header, "polygons fan-triangulated")) << header;
}

TEST(PolygonIo, duplicate_polygons_are_removed_with_a_note) {
    // Quad 2 is quad 0 in the other orientation (its fan has the other diagonal).
    const std::string off =
        "OFF\n6 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n4 0 1 2 3\n4 1 4 5 2\n4 3 2 1 0\n";
    const Mesh mesh = read_mesh(test::write_temp_file("dup.off", off));
    EXPECT_EQ(mesh.num_polygons(), 2);
    ASSERT_EQ(mesh.read_notes().size(), 1u);
    EXPECT_TRUE(polygon_io_contains(mesh.read_notes()[0], "1 duplicate face removed"))
        << mesh.read_notes()[0];
    EXPECT_TRUE(polygon_io_contains(mesh.read_notes()[0], "first: face 2 of the file"))
        << mesh.read_notes()[0];
}

TEST(PolygonIo, triangle_files_read_and_write_as_before) {
    const std::string off = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n";
    const Mesh mesh = read_mesh(test::write_temp_file("tris.off", off));
    EXPECT_FALSE(mesh.has_polygons());
    std::ostringstream text;
    write_off(mesh, text);
    EXPECT_EQ(text.str(), off);
}

// Debian's assimp-testmodels

fs::path polygon_io_assimp_models() {
    return fs::path(LAPEDIT_BIN_DIR).parent_path() / "assimp-data" / "models";
}

TEST(PolygonAssimp, the_polygon_files_open_and_save_with_their_faces) {
    if (!fs::is_directory(polygon_io_assimp_models()))
        FAIL() << "run tests/fetch_assimp_models.sh build/assimp-data";
    struct Expect {
        const char* file;
        int polygons;
        int max_degree;
    };
    // concave_polygon.obj: one 66-corner LightWave polygon around a hole, cut open along the
    // bridge 31-32 (both corners appear twice). testmixed.obj: a cube's 6 quads among `l` lines
    // and `p` points (not faces). Cube.off and cube.ply: 6 quads.
    for (const Expect& e :
         {Expect{"OBJ/concave_polygon.obj", 1, 66}, Expect{"OBJ/testmixed.obj", 6, 4},
          Expect{"OFF/Cube.off", 6, 4}, Expect{"PLY/cube.ply", 6, 4}}) {
        SCOPED_TRACE(e.file);
        const Mesh mesh = read_mesh((polygon_io_assimp_models() / e.file).string());
        ASSERT_TRUE(mesh.has_polygons());
        EXPECT_EQ(mesh.num_polygons(), e.polygons);
        int degree = 0;
        for (int p = 0; p < mesh.num_polygons(); ++p)
            degree = std::max(degree, mesh.polygons().degree(p));
        EXPECT_EQ(degree, e.max_degree);
        for (const char* ext : {".off", ".obj", ".ply"}) {
            SCOPED_TRACE(ext);
            const Mesh back = round_trip(mesh, ext);
            EXPECT_EQ(lapedit::test::face_corner_lists(back),
                      lapedit::test::face_corner_lists(mesh));
            EXPECT_EQ(back.positions(), mesh.positions());
        }
    }
}

}  // namespace
}  // namespace lapedit
