// The polygon Laplacian of Bunge, Herholz, Kazhdan and Botsch 2020 against analytic answers:
// the virtual vertex, the triangle case, linear precision and the stencil of a planar quad
// grid, the quad sphere's mean curvature and spectrum, and triangle meshes bit for bit.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/geometry/operators/spectral.h"

namespace lapedit {
namespace {

bool same_bits(const SparseMatrix& a, const SparseMatrix& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros())
        return false;
    for (int k = 0; k < a.outerSize(); ++k) {
        SparseMatrix::InnerIterator i(a, k), j(b, k);
        for (; i && j; ++i, ++j) {
            if (i.row() != j.row() || std::memcmp(&i.value(), &j.value(), sizeof(double)) != 0)
                return false;
        }
        if (i || j)
            return false;
    }
    return true;
}

WeightOptions polygon_laplacian_with(Weights weights, PolygonOperator polygons) {
    WeightOptions o;
    o.weights = weights;
    o.polygons = polygons;
    return o;
}

TEST(VirtualVertex, regular_polygons_take_the_centroid_and_weights_are_affine) {
    for (int n = 3; n <= 8; ++n) {
        MatrixXd X(n, 3);
        for (int i = 0; i < n; ++i)
            X.row(i) << 2 + std::cos(2 * M_PI * i / n), -1 + std::sin(2 * M_PI * i / n), 5;
        const VectorXd w = virtual_vertex_weights(X);
        EXPECT_NEAR(w.sum(), 1.0, 1e-14);
        for (int i = 0; i < n; ++i)
            EXPECT_NEAR(w[i], 1.0 / n, 1e-13) << n;
    }
    // A non-planar, irregular quad: the weights give the point minimizing the squared areas
    // (its gradient is zero).
    MatrixXd X(4, 3);
    X << 0, 0, 0, 2, 0, 0.3, 2.5, 1.5, 0, 0, 1, -0.2;
    const VectorXd w = virtual_vertex_weights(X);
    EXPECT_NEAR(w.sum(), 1.0, 1e-14);
    const Vector3d x = X.transpose() * w;
    const auto energy = [&](const Vector3d& p) {
        double e = 0;
        for (int i = 0; i < 4; ++i) {
            const Vector3d a = X.row(i).transpose(), b = X.row((i + 1) % 4).transpose();
            e += 0.25 * (a - p).cross(b - p).squaredNorm();
        }
        return e;
    };
    for (int k = 0; k < 3; ++k) {
        Vector3d h = Vector3d::Zero();
        h[k] = 1e-5;
        EXPECT_NEAR((energy(x + h) - energy(x - h)) / 2e-5, 0.0, 1e-8);
    }
}

TEST(PolygonLaplacian, a_triangle_element_is_the_cotangent_matrix) {
    MatrixXd X(3, 3);
    X << 0, 0, 0, 3, 0.5, 0.2, 0.7, 2, -0.4;  // obtuse-free, not right
    const MatrixXd L = polygon_laplacian_element(X);
    const Mesh triangle(X, (MatrixXi(1, 3) << 0, 1, 2).finished());
    const MatrixXd cot = MatrixXd(symmetric_laplacian(triangle));
    EXPECT_LE((L - cot).cwiseAbs().maxCoeff(), 1e-13 * cot.cwiseAbs().maxCoeff()) << L << "\n"
                                                                                  << cot;
}

// A 6 by 5 quad grid with its interior vertices moved in the plane: planar, irregular quads.
Mesh irregular_planar_quads() {
    Mesh mesh = quad_grid(6, 5, 3.0, 2.5);
    MatrixXd V = mesh.positions();
    for (int j = 1; j < 5; ++j) {
        for (int i = 1; i < 6; ++i) {
            const int v = j * 7 + i;
            V(v, 0) += 0.12 * std::sin(3.1 * v);
            V(v, 1) += 0.1 * std::cos(1.7 * v);
        }
    }
    mesh.set_positions(V);
    return mesh;
}

TEST(PolygonLaplacian, planar_quads_reproduce_linear_functions) {
    const Mesh mesh = irregular_planar_quads();
    ASSERT_TRUE(mesh.has_polygons());
    const SparseMatrix L = symmetric_laplacian(mesh);
    const VectorXd f = 2.0 * mesh.positions().col(0) - 3.0 * mesh.positions().col(1) +
                       VectorXd::Constant(mesh.num_vertices(), 1.0);
    const VectorXd Lf = L * f;
    const VectorXd L1 = L * VectorXd::Ones(mesh.num_vertices());
    EXPECT_LE(L1.cwiseAbs().maxCoeff(), 1e-13);
    std::vector<char> boundary(mesh.num_vertices(), 0);
    for (const auto& loop : mesh.topology().boundary_loops) {
        for (const int v : loop)
            boundary[v] = 1;
    }
    int interior = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (boundary[v])
            continue;
        ++interior;
        EXPECT_NEAR(Lf[v], 0.0, 1e-12) << v;
    }
    EXPECT_EQ(interior, 20);
    // Symmetric, and the normalized form has the same null space.
    EXPECT_LE((MatrixXd(L) - MatrixXd(L.transpose())).cwiseAbs().maxCoeff(), 0.0);
    const VectorXd Nf = normalized_laplacian(mesh) * f;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!boundary[v])
            EXPECT_NEAR(Nf[v], 0.0, 1e-12) << v;
    }
    // The fan triangulation reproduces them too, with other weights.
    const SparseMatrix Lfan =
        symmetric_laplacian(mesh, polygon_laplacian_with(Weights::Cotangent, PolygonOperator::Fan));
    EXPECT_GT((MatrixXd(L) - MatrixXd(Lfan)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(PolygonLaplacian, the_regular_grid_stencil) {
    // Square cells of side h: a corner couples with every other corner of its cells by 1/4, so
    // an interior vertex has 1/2 to its 4 edge neighbours (two cells each), 1/4 to its 4
    // diagonal ones and 3 on the diagonal; its mass is h² (a quarter of each of its cells).
    const double h = 0.25;
    const Mesh mesh = quad_grid(4, 4, 4 * h, 4 * h);
    const SparseMatrix L = symmetric_laplacian(mesh);
    const int v = 2 * 5 + 2;  // the centre
    for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
            const int u = v + dj * 5 + di;
            const double expected = di == 0 && dj == 0 ? 3.0 : (di == 0 || dj == 0) ? -0.5 : -0.25;
            EXPECT_NEAR(L.coeff(v, u), expected, 1e-14) << di << " " << dj;
        }
    }
    EXPECT_EQ(L.col(v).nonZeros(), 9);
    for (const MassType type : {MassType::Barycentric, MassType::MixedVoronoi}) {
        const VectorXd A = vertex_areas(mesh, type);
        EXPECT_NEAR(A[v], h * h, 1e-15);
        EXPECT_NEAR(A[0], h * h / 4, 1e-15);
        EXPECT_NEAR(A.sum(), 1.0, 1e-14);
    }
    // The umbrella: the 4 polygon edges, no diagonal.
    const SparseMatrix U = symmetric_laplacian(
        mesh, polygon_laplacian_with(Weights::Uniform, PolygonOperator::Polygon));
    EXPECT_EQ(U.coeff(v, v), 4.0);
    EXPECT_EQ(U.col(v).nonZeros(), 5);
    EXPECT_EQ(U.coeff(v, v + 6), 0.0);
    EXPECT_EQ(U.coeff(v, v + 1), -1.0);
    // The fan's umbrella has one diagonal per cell.
    const SparseMatrix Ufan =
        symmetric_laplacian(mesh, polygon_laplacian_with(Weights::Uniform, PolygonOperator::Fan));
    EXPECT_EQ(Ufan.coeff(v, v), 6.0);
}

TEST(PolygonLaplacian, quad_sphere_mean_curvature_tends_to_one_over_r) {
    const double r = 2.0;
    std::vector<double> errors, means;
    for (const int n : {4, 8, 16, 32}) {
        const Mesh sphere = quad_sphere(n, r);
        ASSERT_TRUE(sphere.has_polygons());
        const VectorXd H = mean_curvature(sphere);
        double worst = 0, sum = 0;
        for (int v = 0; v < H.size(); ++v) {
            worst = std::max(worst, std::abs(H[v] - 1.0 / r));
            sum += std::abs(H[v] - 1.0 / r);
        }
        errors.push_back(worst * r);
        means.push_back(sum / H.size() * r);
        std::printf("quad sphere n=%d (%d quads): |H - 1/r| r max %.3e, mean %.3e", n,
                    sphere.num_polygons(), errors.back(), means.back());
        if (errors.size() > 1) {
            std::printf(" (rates %.2f, %.2f)", std::log2(errors[errors.size() - 2] / errors.back()),
                        std::log2(means[means.size() - 2] / means.back()));
        }
        std::printf("\n");
    }
    for (std::size_t k = 1; k < errors.size(); ++k) {
        EXPECT_LT(errors[k], errors[k - 1]);
        EXPECT_LT(means[k], means[k - 1]);
    }
    // The worst vertex (a cube corner, 3 quads) converges at first order.
    EXPECT_GT(std::log2(errors[2] / errors[3]), 0.8);
    EXPECT_LT(errors.back(), 0.02);
}

TEST(PolygonLaplacian, quad_sphere_eigenvalues_tend_to_l_l_plus_1_over_r_squared) {
    const double r = 1.5;
    std::vector<double> worst_of;
    for (const int n : {6, 12}) {
        const Mesh sphere = quad_sphere(n, r);
        SpectralOptions o;
        o.count = 16;
        o.generalized = true;
        const SpectralResult s = laplacian_eigenpairs(sphere, o);
        EXPECT_NEAR(s.values[0], 0.0, 1e-9);
        double worst = 0;
        int k = 1;
        for (int l = 1; l <= 3; ++l) {
            const double exact = l * (l + 1) / (r * r);
            for (int m = 0; m < 2 * l + 1; ++m, ++k)
                worst = std::max(worst, std::abs(s.values[k] - exact) / exact);
        }
        worst_of.push_back(worst);
        std::printf("quad sphere n=%d: eigenvalues l=1..3 within %.3e (relative)\n", n, worst);
    }
    EXPECT_LT(worst_of[0], 0.1);
    EXPECT_LT(worst_of[1], 0.35 * worst_of[0]);  // about second order: a quarter per halving
}

TEST(PolygonLaplacian, triangle_meshes_are_bit_for_bit_the_triangle_operators) {
    // A triangle mesh has no polygons: the option changes nothing, and a mesh built from
    // triangles as polygons is the same mesh.
    for (const Mesh& mesh : {icosphere(2), grid(5, 4), torus(8, 6)}) {
        EXPECT_FALSE(mesh.has_polygons());
        std::vector<int> offsets, corners;
        face_lists(mesh, offsets, corners);
        const Mesh again = polygon_mesh(mesh.positions(), offsets, corners);
        EXPECT_FALSE(again.has_polygons());
        EXPECT_EQ(again.faces(), mesh.faces());
        for (const Weights weights : {Weights::Uniform, Weights::Cotangent}) {
            const SparseMatrix a = symmetric_laplacian(
                mesh, polygon_laplacian_with(weights, PolygonOperator::Polygon));
            const SparseMatrix b =
                symmetric_laplacian(mesh, polygon_laplacian_with(weights, PolygonOperator::Fan));
            EXPECT_TRUE(same_bits(a, b));
            EXPECT_TRUE(
                same_bits(normalized_laplacian(
                              mesh, polygon_laplacian_with(weights, PolygonOperator::Polygon)),
                          normalized_laplacian(
                              again, polygon_laplacian_with(weights, PolygonOperator::Fan))));
        }
        const VectorXd a = vertex_areas(mesh, MassType::MixedVoronoi, PolygonOperator::Polygon);
        const VectorXd b = vertex_areas(again, MassType::MixedVoronoi, PolygonOperator::Fan);
        EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * a.size()));
    }
    // The quad variants' fan triangulation is the triangle generator's, face for face, and the
    // fan operators are its operators bit for bit.
    const Mesh tris = bar(6), quads = quad_bar(6);
    EXPECT_EQ(quads.faces(), tris.faces());
    EXPECT_EQ(quads.positions(), tris.positions());
    EXPECT_TRUE(same_bits(symmetric_laplacian(quads, polygon_laplacian_with(Weights::Cotangent,
                                                                            PolygonOperator::Fan)),
                          symmetric_laplacian(tris)));
}

TEST(PolygonLaplacian, mixed_meshes_use_each_triangle_as_its_own_element) {
    // A quad and a triangle: the triangle's weights are its cotangents.
    MatrixXd V(5, 3);
    V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0.3, 0.1;
    const Mesh mesh = polygon_mesh(V, {0, 4, 7}, {0, 1, 2, 3, 1, 4, 2});
    const SparseMatrix W = weight_matrix(mesh);
    const Mesh triangle(V, (MatrixXi(1, 3) << 1, 4, 2).finished());
    const SparseMatrix Wt = weight_matrix(triangle);
    EXPECT_DOUBLE_EQ(W.coeff(1, 4), Wt.coeff(1, 4));
    EXPECT_DOUBLE_EQ(W.coeff(2, 4), Wt.coeff(2, 4));
    // Edge 1-2 is shared: the quad's 1/4... plus the triangle's.
    EXPECT_NEAR(W.coeff(1, 2), 0.25 + Wt.coeff(1, 2), 1e-14);
    EXPECT_NEAR(W.coeff(0, 2), 0.25, 1e-14);  // a diagonal of the unit square
    EXPECT_NEAR(W.coeff(1, 3), 0.25, 1e-14);
}

}  // namespace
}  // namespace lapedit
