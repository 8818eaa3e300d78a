// Degenerate faces are edited, not refused: intrinsic mollification (Sharp & Crane 2020, §4.5)
// when a mesh has a zero-area face, and bitwise the unmollified results when it has none.
#include <bit>
#include <cstdint>

#include <gtest/gtest.h>

#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/laplacian.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

bool bitwise_equal(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// One good triangle, and far from it a second component whose triangle is flat (its third
// corner on the line through the other two).
Mesh good_and_flat() {
    MatrixXd V(6, 3);
    V << 0, 0, 0, 1, 0, 0, 0.3, 0.8, 0,  //
        10, 0, 0, 12, 0, 0, 11, 0, 0;
    MatrixXi F(2, 3);
    F << 0, 1, 2, 3, 4, 5;
    return Mesh(V, F);
}

}  // namespace

TEST(Mollification, a_mesh_without_degenerate_faces_keeps_its_exact_cotangents) {
    const Mesh mesh = icosphere(2);
    EXPECT_FALSE(mollification(mesh).applied());
    EXPECT_EQ(mollification_note(mesh), "");
    // The extrinsic formula, evaluated here exactly as before mollification existed.
    const MatrixXd C = face_cotangents(mesh);
    const MatrixXd& V = mesh.positions();
    const MatrixXi& F = mesh.faces();
    for (int f = 0; f < mesh.num_faces(); ++f) {
        const Vector3d p[3] = {V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                               V.row(F(f, 2)).transpose()};
        const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
        for (int k = 0; k < 3; ++k) {
            const Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
            ASSERT_TRUE(bitwise_equal(C(f, k), a.dot(b) / twice_area)) << f << " " << k;
        }
        const double area = face_areas(mesh)[f];
        ASSERT_TRUE(bitwise_equal(area, 0.5 * twice_area));
    }
}

TEST(Mollification, a_flat_face_gets_finite_weights_and_a_note) {
    const Mesh mesh = good_and_flat();
    const Mollification m = mollification(mesh);
    EXPECT_EQ(m.degenerate_faces, 1);
    // The flat face's worst inequality has slack 0, so ε = δ exactly.
    EXPECT_DOUBLE_EQ(m.epsilon, m.delta);
    EXPECT_GT(m.delta, 0);
    EXPECT_NE(mollification_note(mesh).find("1 degenerate face:"), std::string::npos)
        << mollification_note(mesh);

    const MatrixXd C = face_cotangents(mesh);
    ASSERT_TRUE(C.allFinite());
    // The good face is changed only by ε ~ 1e-5 of the edge lengths.
    const double exact[3] = {(0.3 * 1 + 0.8 * 0) / 0.8,  // at corner 0: a=(1,0), b=(0.3,0.8)
                             ((-1) * (-0.7) + 0 * 0.8) / 0.8, (-0.3 * 0.7 + -0.8 * -0.8) / 0.8};
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(C(0, k), exact[k], 1e-3) << k;
    // The flat face: its middle corner's angle is about 180 degrees (a large negative
    // cotangent), the other two tiny angles (large positive ones); all finite.
    EXPECT_LT(C(1, 2), -10);
    EXPECT_GT(C(1, 0), 10);
    // Areas are positive everywhere, so a mass matrix is invertible; the Laplacian is symmetric
    // with zero row sums.
    const VectorXd A = vertex_areas(mesh);
    EXPECT_GT(A.minCoeff(), 0);
    EXPECT_NEAR(face_areas(mesh)[0], 0.4, 1e-4);
    const SparseMatrix L = symmetric_laplacian(mesh);
    EXPECT_NEAR((MatrixXd(L) - MatrixXd(L).transpose()).norm(), 0, 1e-12);
    EXPECT_LT((MatrixXd(L) * VectorXd::Ones(6)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(normalized_laplacian(mesh).toDense().allFinite());
}

TEST(Mollification, the_cgal_meshes_with_degenerate_faces_open_and_deform) {
    for (const std::string name : {"mpi.off", "degtri_sliding.off"}) {
        const std::string path = test::cgal_mesh_path(name);
        const Mesh mesh = read_mesh(path);
        EXPECT_TRUE(mollification(mesh).applied()) << name;
        const std::string out = test::temp_dir() + "/" + name;
        // Anchor vertex 0 fixed, move the last vertex: every component of these meshes is one.
        const int last = mesh.num_vertices() - 1;
        const Vector3d p = mesh.positions().row(last).transpose() + Vector3d(0, 0, 0.5);
        for (const std::string method : {"laplacian", "bilaplacian", "arap"}) {
            const auto r = test::lap_cli(
                {path, "-batch", "-method", method, "-anchor", "0",
                 std::to_string(mesh.positions()(0, 0)), std::to_string(mesh.positions()(0, 1)),
                 std::to_string(mesh.positions()(0, 2)), "-anchor", std::to_string(last),
                 std::to_string(p.x()), std::to_string(p.y()), std::to_string(p.z()),
                 "-output_mesh", out});
            ASSERT_EQ(r.code, 0) << name << " " << method << ": " << r.err;
            EXPECT_NE(r.out.find("note: "), std::string::npos) << r.out;
            const Mesh deformed = read_mesh(out);
            EXPECT_TRUE(deformed.positions().allFinite());
            EXPECT_GT((deformed.positions() - mesh.positions()).norm(), 1e-3) << name << method;
        }
    }
}
