// The drag path of the vertex normals (VertexNormalsData: a local order, face normals, a
// gather per vertex on up to two threads) against a serial scatter written here, bitwise, and
// against the sphere's analytic normals.
#include <random>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/normals.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/mesh/subdivision.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// The definition, one face at a time in face order, as the editor computed it before.
MatrixXd serial_scatter(const Mesh& mesh, const MatrixXd& X) {
    const MatrixXi& F = mesh.faces();
    MatrixXd sum = MatrixXd::Zero(X.rows(), 3);
    for (int f = 0; f < F.rows(); ++f) {
        const Vector3d a = X.row(F(f, 0)).transpose(), b = X.row(F(f, 1)).transpose(),
                       c = X.row(F(f, 2)).transpose();
        const Vector3d n = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k)
            sum.row(F(f, k)) += n.transpose();
    }
    MatrixXd N(X.rows(), 3);
    for (int i = 0; i < X.rows(); ++i) {
        const Eigen::RowVector3d v = sum.row(i);
        const double length = v.norm();
        N.row(i) = length > 0.0 ? Eigen::RowVector3d(v / length) : v;
    }
    return N;
}

MatrixXd jittered(const MatrixXd& V, double amount, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amount, amount);
    MatrixXd X = V;
    for (int i = 0; i < X.rows(); ++i)
        X.row(i) += Eigen::RowVector3d(u(rng), u(rng), u(rng));
    return X;
}

}  // namespace

TEST(VertexNormalsData, equal_a_serial_scatter_bitwise_on_armadillo_at_any_thread_count) {
    // Armadillo's vertex order is close to random, its 1:4 subdivision's more so (midpoints
    // numbered by edge): the local order differs from the mesh's everywhere.
    const Mesh coarse = read_mesh(test::cgal_mesh_path("armadillo.off"));
    for (const Mesh& mesh : {coarse, midpoint_subdivision(coarse)}) {
        VertexNormalsData data;
        vertex_normals_precompute(mesh, data);
        ASSERT_GE(mesh.num_vertices(), 8192) << "large enough for the two-thread path";
        // Two frames through the same data (its scratch is reused), the second one moved more.
        for (const double amount : {1e-3, 5e-2}) {
            const MatrixXd X = jittered(mesh.positions(), amount * mesh.bounding_box_diagonal(),
                                        static_cast<unsigned>(mesh.num_vertices()));
            const MatrixXd expected = serial_scatter(mesh, X);
            EXPECT_EQ(vertex_normals(data, X, 1), expected) << mesh.num_vertices();
            EXPECT_EQ(vertex_normals(data, X, 2), expected) << mesh.num_vertices();
            EXPECT_EQ(vertex_normals(mesh, X), expected) << "the one-off pass too";
        }
    }
}

TEST(VertexNormalsData, are_the_radial_direction_on_a_sphere) {
    const double r = 2.5;
    const Mesh sphere = icosphere(5, r);  // 10242 vertices: two threads
    VertexNormalsData data;
    vertex_normals_precompute(sphere, data);
    const MatrixXd N = vertex_normals(data, sphere.positions(), 2);
    ASSERT_EQ(N.rows(), sphere.num_vertices());
    const MatrixXd radial = sphere.positions() / r;
    for (int v = 0; v < sphere.num_vertices(); ++v) {
        EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-14);
        // Icosphere vertices lie on the sphere, so the error is the faces' discretization
        // (area weights of the uneven triangles: up to 2.95e-3 measured at this level).
        EXPECT_LT((N.row(v) - radial.row(v)).norm(), 4e-3) << v;
    }
    // Positions scaled and shifted: the same directions.
    const MatrixXd moved = (2.0 * sphere.positions()).rowwise() + Eigen::RowVector3d(1, -2, 3);
    EXPECT_LT((vertex_normals(data, moved, 2) - N).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VertexNormalsData, give_isolated_and_cancelling_vertices_a_zero_row_and_check_input) {
    // Two faces, one vertex in none of them; then the faces folded flat onto each other.
    MatrixXd V(5, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 1, 1, 0;
    MatrixXi F(2, 3);
    F << 0, 1, 2, 1, 4, 2;
    const Mesh m(V, F);
    VertexNormalsData data;
    vertex_normals_precompute(m, data);
    const MatrixXd N = vertex_normals(data, V, 2);
    EXPECT_EQ(N, serial_scatter(m, V));
    EXPECT_EQ(N.row(3), Eigen::RowVector3d::Zero());
    EXPECT_EQ(N.row(0), Eigen::RowVector3d(0, 0, 1));
    MatrixXd folded = V;
    folded.row(4) << 0, 0, 0;  // face 1 becomes (1, 0, 0), (0, 0, 0), (0, 1, 0): normal −z
    const MatrixXd Nf = vertex_normals(data, folded, 1);
    EXPECT_EQ(Nf, serial_scatter(m, folded));
    EXPECT_EQ(Nf.row(1), Eigen::RowVector3d::Zero()) << "+z and −z of equal area cancel";
    EXPECT_THROW(vertex_normals(data, MatrixXd::Zero(4, 3)), InvalidInputException);
    EXPECT_THROW(vertex_normals(data, MatrixXd::Zero(5, 2)), InvalidInputException);
    EXPECT_THROW(vertex_normals(data, V, 3), InvalidInputException);
    VertexNormalsData empty;
    EXPECT_EQ(vertex_normals(empty, MatrixXd(0, 3)).rows(), 0);
}
