#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/normals.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"

using namespace lapedit;

namespace {

constexpr double pi = std::numbers::pi;

// Open cylinder of radius r around the z axis: nu vertices per ring, rings at z = 0, dz, ...,
// nv·dz. Faces counter-clockwise seen from outside. Straight: each quad (a, b, c, d) split
// along a-d, right triangles. Twisted: each ring turned half a step further than the one
// below, triangles (a, b, c) and (b, d, c) nearly equilateral, no quad planar.
Mesh open_cylinder(double r, int nu, int nv, double dz, bool twisted = false) {
    MatrixXd V(nu * (nv + 1), 3);
    for (int j = 0; j <= nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const double t = 2 * pi * (i + (twisted ? 0.5 * j : 0.0)) / nu;
            V.row(j * nu + i) << r * std::cos(t), r * std::sin(t), j * dz;
        }
    }
    MatrixXi F(2 * nu * nv, 3);
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) {
            const int a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
            if (twisted) {
                F.row(2 * (j * nu + i)) << a, b, c;
                F.row(2 * (j * nu + i) + 1) << b, d, c;
            } else {
                F.row(2 * (j * nu + i)) << a, b, d;
                F.row(2 * (j * nu + i) + 1) << a, d, c;
            }
        }
    }
    return Mesh(V, F);
}

Mesh flipped(const Mesh& m) {
    MatrixXi F = m.faces();
    F.col(1).swap(F.col(2));
    return Mesh(m.positions(), F);
}

std::vector<char> boundary_flags(const Mesh& m) {
    std::vector<char> flags(m.num_vertices(), 0);
    for (const auto& loop : m.topology().boundary_loops) {
        for (int v : loop)
            flags[v] = 1;
    }
    return flags;
}

// (1/k_i) Σ_j |v_i − v_j|², the mean squared length of the edges at each vertex.
VectorXd mean_squared_edge_length(const Mesh& m) {
    VectorXd h2 = VectorXd::Zero(m.num_vertices());
    for (int i = 0; i < m.num_vertices(); ++i) {
        for (int j : m.topology().neighbors(i)) {
            h2[i] += (m.positions().row(i) - m.positions().row(j)).squaredNorm();
        }
        if (m.topology().valence(i) > 0)
            h2[i] /= m.topology().valence(i);
    }
    return h2;
}

double max_relative_error(const VectorXd& value, double expected) {
    return ((value.array() - expected).abs() / std::abs(expected)).maxCoeff();
}

}  // namespace

TEST(MeanCurvature, sphere_of_radius_two_gives_one_half_at_every_vertex) {
    const Mesh m = icosphere(4, 2.0);
    const VectorXd H = mean_curvature(m);
    const VectorXd Hs = signed_mean_curvature(m);
    const double err = max_relative_error(H, 0.5);
    std::printf("icosphere(4, r=2): mean_curvature max relative error %.3e (mean %.6f)\n", err,
                H.mean());
    RecordProperty("sphere_max_relative_error", std::to_string(err));
    EXPECT_LT(err, 0.02);
    EXPECT_LT(max_relative_error(Hs, 0.5), 0.02);
    EXPECT_EQ((Hs - H).cwiseAbs().maxCoeff(), 0.0);  // all convex: same values, positive
    // The estimate converges: one level coarser is worse.
    EXPECT_GT(max_relative_error(mean_curvature(icosphere(3, 2.0)), 0.5), err);
}

TEST(MeanCurvature, flipping_the_faces_flips_the_sign_only) {
    const Mesh m = icosphere(3, 2.0);
    const Mesh f = flipped(m);
    EXPECT_LT((mean_curvature(f) - mean_curvature(m)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((signed_mean_curvature(f) + mean_curvature(m)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(signed_mean_curvature(f).maxCoeff(), 0.0);
}

TEST(MeanCurvature, scales_as_one_over_length) {
    const Mesh m1 = torus(24, 12);
    Mesh m3 = m1;
    m3.set_positions(3.0 * m1.positions());
    EXPECT_LT((mean_curvature(m3) * 3.0 - mean_curvature(m1)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(MeanCurvature, planar_mesh_is_flat_inside_and_zero_on_the_boundary) {
    // A jittered grid in a tilted plane.
    const int n = 10;
    Mesh m = grid(n, n);
    MatrixXd V = m.positions();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.25 / n, 0.25 / n);
    const Vector3d a = Vector3d(1, 2, 2) / 3.0, b = Vector3d(2, 1, -2) / 3.0;
    const std::vector<char> boundary = boundary_flags(m);
    for (int v = 0; v < V.rows(); ++v) {
        double x = V(v, 0), y = V(v, 1);
        if (!boundary[v]) {
            x += u(rng);
            y += u(rng);
        }
        V.row(v) = (x * a + y * b + Vector3d(0.5, 0.5, 0.5)).transpose();
    }
    m.set_positions(V);
    const VectorXd H = mean_curvature(m);
    const VectorXd Hs = signed_mean_curvature(m);
    for (int v = 0; v < m.num_vertices(); ++v) {
        if (boundary[v]) {
            EXPECT_EQ(H[v], 0.0);  // documented: no value on the boundary
            EXPECT_EQ(Hs[v], 0.0);
        } else {
            EXPECT_LT(std::abs(H[v]), 1e-12);
            EXPECT_LT(std::abs(Hs[v]), 1e-12);
        }
    }
}

TEST(MeanCurvature, open_cylinder_gives_one_over_twice_the_radius_inside) {
    // r = 0.5, so H = 1/(2r) = 1. The straight cylinder is exact: its right triangles unroll
    // to a rectangular lattice, so only the two ring neighbours (weight dz/c, c the chord 2r
    // sin(φ/2), φ = 2π/nu) have nonzero weight, the Voronoi area is c·dz, and
    // H = 2(dz/c)·r(1 − cos φ) / (2c·dz) = 2r sin²(φ/2) / c² = 1/(2r) for any nu and dz.
    // The twisted one is a genuine approximation.
    const double r = 0.5;
    const int nu = 64, nv = 20;
    const double chord = 2 * r * std::sin(pi / nu);
    struct Case {
        const char* name;
        Mesh mesh;
        double tolerance;
    } cases[] = {{"straight", open_cylinder(r, nu, nv, 1.7 * chord), 1e-12},
                 {"twisted", open_cylinder(r, nu, nv, std::sqrt(0.75) * chord, true), 0.01}};
    for (const auto& [name, m, tolerance] : cases) {
        SCOPED_TRACE(name);
        const VectorXd H = mean_curvature(m);
        const VectorXd Hs = signed_mean_curvature(m);
        const std::vector<char> boundary = boundary_flags(m);
        double worst = 0;
        int interior = 0;
        for (int v = 0; v < m.num_vertices(); ++v) {
            if (boundary[v]) {
                EXPECT_EQ(H[v], 0.0);
                continue;
            }
            ++interior;
            worst = std::max(worst, std::abs(H[v] - 1.0));
            EXPECT_EQ(Hs[v], H[v]);  // convex, faces outwards
        }
        EXPECT_EQ(interior, nu * (nv - 1));
        std::printf("open cylinder (%s) r=0.5, %d per ring: max relative error %.3e\n", name, nu,
                    worst);
        EXPECT_LT(worst, tolerance);
    }
}

TEST(MeanCurvature, torus_matches_the_analytic_mean_curvature_with_its_sign) {
    // On the torus ((R + r cos v) cos u, (R + r cos v) sin u, r sin v),
    // H = (R + 2r cos v) / (2r (R + r cos v)). With r > R/2 it is negative on the inner side.
    const double R = 1.0, r = 0.6;
    const int nu = 160, nv = 80;
    const Mesh m = torus(nu, nv, R, r);
    const VectorXd Hs = signed_mean_curvature(m);
    const VectorXd H = mean_curvature(m);
    double worst = 0;
    int negative = 0;
    for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
            const double v = 2 * pi * j / nv;
            const double expected = (R + 2 * r * std::cos(v)) / (2 * r * (R + r * std::cos(v)));
            const int id = i * nv + j;
            worst = std::max(worst, std::abs(Hs[id] - expected));
            EXPECT_NEAR(H[id], std::abs(Hs[id]), 1e-15);
            negative += expected < -0.05 && Hs[id] < 0;
        }
    }
    std::printf("torus R=1 r=0.6 (%d by %d): max abs error of signed H %.3e (H in [-0.42, 1.04])\n",
                nu, nv, worst);
    EXPECT_LT(worst, 0.02);
    EXPECT_GT(negative, 0);
}

TEST(MeanCurvature, isolated_vertex_gets_zero_and_zero_area_faces_are_mollified) {
    const Mesh s = icosphere(2);
    MatrixXd V(s.num_vertices() + 1, 3);
    V << s.positions(), Eigen::RowVector3d(3, 0, 0);
    const Mesh m(V, s.faces());
    const int iso = s.num_vertices();
    EXPECT_EQ(mean_curvature(m)[iso], 0.0);
    EXPECT_EQ(signed_mean_curvature(m)[iso], 0.0);
    EXPECT_EQ(naive_mean_curvature(m)[iso], 0.0);
    EXPECT_EQ(laplacian_curvature(m, Weights::Cotangent)[iso], 0.0);
    EXPECT_EQ(vertex_normals(m).row(iso).norm(), 0.0);

    Mesh g = grid(4, 4);  // face 17 is (10, 16, 15)
    MatrixXd G = g.positions();
    G.row(15) = 0.5 * (G.row(10) + G.row(16));
    g.set_positions(G);
    // A zero-area face is mollified (Sharp & Crane 2020), not refused: every curvature is
    // finite, and away from the flat face the flat grid stays flat.
    for (auto* fn : {&mean_curvature, &signed_mean_curvature}) {
        const VectorXd H = fn(g);
        EXPECT_TRUE(H.allFinite());
        EXPECT_NEAR(H[6], 0.0, 1e-3);  // an interior vertex away from the flat face
    }
    EXPECT_TRUE(laplacian_curvature(g, Weights::Cotangent).allFinite());
    EXPECT_NO_THROW(naive_mean_curvature(g));  // umbrella weights need no angles
}

TEST(NaiveCurvature, scales_with_the_squared_edge_length_not_with_the_curvature) {
    // δ_i = v_i − mean_j v_j. On a sphere of radius r, v_i·v_j = r² − |v_i − v_j|²/2, so the
    // normal component δ_i·(v_i/r) is exactly h_i²/(2r), h_i² the mean squared edge length at
    // v_i: |δ_i| >= h_i²/(2r), the rest being the tangential drift of uneven spacing.
    for (double radius : {1.0, 2.0}) {
        for (int s : {2, 3, 4}) {
            SCOPED_TRACE("r = " + std::to_string(radius) + ", s = " + std::to_string(s));
            const Mesh m = icosphere(s, radius);
            const VectorXd ratio =
                naive_mean_curvature(m).cwiseQuotient(mean_squared_edge_length(m) / (2 * radius));
            EXPECT_GE(ratio.minCoeff(), 1.0 - 1e-12);
        }
    }
    // Halving the edge length (one subdivision) roughly quarters it, while H stays 1/r. (Not
    // exactly: the drift along the seams of the base icosahedron is O(h), not O(h²).)
    const VectorXd n3 = naive_mean_curvature(icosphere(3));
    const VectorXd n4 = naive_mean_curvature(icosphere(4));
    const VectorXd n5 = naive_mean_curvature(icosphere(5));
    std::printf("naive mean: s=3 %.4e, s=4 %.4e, s=5 %.4e (ratios %.4f, %.4f)\n", n3.mean(),
                n4.mean(), n5.mean(), n4.mean() / n3.mean(), n5.mean() / n4.mean());
    EXPECT_NEAR(n4.mean() / n3.mean(), 0.25, 0.05);
    EXPECT_NEAR(n5.mean() / n4.mean(), 0.25, 0.05);
    // It is not even uniform on the sphere, where mean_curvature is (documented drift).
    EXPECT_GT(n4.maxCoeff() / n4.minCoeff(), 2.0);
    const VectorXd H4 = mean_curvature(icosphere(4));
    EXPECT_LT(H4.maxCoeff() / H4.minCoeff(), 1.001);
    // Scaling the mesh by 2 doubles it, where the curvature halves.
    const VectorXd n3_r2 = naive_mean_curvature(icosphere(3, 2.0));
    EXPECT_LT((n3_r2 - 2.0 * n3).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LaplacianCurvature, uniform_is_half_the_naive_estimate) {
    const Mesh m = torus(30, 14);
    EXPECT_LT((2.0 * laplacian_curvature(m, Weights::Uniform) - naive_mean_curvature(m))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
}

TEST(LaplacianCurvature, cotangent_is_area_times_curvature_over_weight_sum) {
    // |D⁻¹(D − W)V|_i / 2 = |(D − W)V|_i / (2 d_i) = 2 A_i H_i / (2 d_i).
    for (const Mesh& m : {icosphere(3, 2.0), torus(40, 20, 1.0, 0.6)}) {
        const VectorXd lc = laplacian_curvature(m, Weights::Cotangent);
        const VectorXd d = MatrixXd(weight_matrix(m)).rowwise().sum();
        const VectorXd expected = vertex_areas(m).cwiseProduct(mean_curvature(m)).cwiseQuotient(d);
        EXPECT_LT((lc - expected).cwiseAbs().maxCoeff(), 1e-12 * lc.cwiseAbs().maxCoeff());
    }
    // On a regular mesh A_i / d_i ≈ h²/4 (exactly for equilateral triangles): so about H·h²/4.
    const double radius = 2.0;
    for (int s : {3, 4}) {
        const Mesh m = icosphere(s, radius);
        const VectorXd scaled = laplacian_curvature(m, Weights::Cotangent)
                                    .cwiseQuotient(mean_squared_edge_length(m) / 4.0);
        // Measured: within [0.949, 1.0] of H·h²/4 on icosphere(2..6), no tangential drift.
        EXPECT_LT(max_relative_error(scaled, 1.0 / radius), 0.06) << "s = " << s;
    }
}

TEST(VertexNormals, are_unit_radial_on_a_sphere_and_up_on_a_grid) {
    const Mesh s = icosphere(3, 1.5);
    const MatrixXd N = vertex_normals(s);
    ASSERT_EQ(N.rows(), s.num_vertices());
    ASSERT_EQ(N.cols(), 3);
    for (int v = 0; v < s.num_vertices(); ++v) {
        EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-14);
        EXPECT_GT(N.row(v).dot(s.positions().row(v).normalized()), 0.9999);
    }
    EXPECT_LT((vertex_normals(flipped(s)) + N).cwiseAbs().maxCoeff(), 1e-14);

    const Mesh g = grid(3, 2);
    const MatrixXd Ng = vertex_normals(g);
    const MatrixXd Nf = face_normals(g);
    for (int v = 0; v < g.num_vertices(); ++v) {
        EXPECT_LT((Ng.row(v) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);
    }
    for (int f = 0; f < g.num_faces(); ++f) {
        EXPECT_LT((Nf.row(f) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);
    }
}

TEST(VertexNormals, weight_faces_by_area) {
    // A vertex shared by a large face in the plane z = 0 and a small one in the plane x = 0.
    MatrixXd V(5, 3);
    V << 0, 0, 0,  //
        2, 0, 0,   // big face (0, 1, 2) of area 2, normal +z
        0, 2, 0,   //
        0, 0, -1,  // small face (0, 3, 4) of area 0.5 in x = 0, normal +x
        0, 1, 0;
    MatrixXi F(2, 3);
    F << 0, 1, 2, 0, 3, 4;
    const Mesh m(V, F);
    const MatrixXd Nf = face_normals(m);
    EXPECT_LT((Nf.row(0) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);
    EXPECT_LT((Nf.row(1) - Eigen::RowVector3d(1, 0, 0)).norm(), 1e-15);
    const Eigen::RowVector3d expected = Eigen::RowVector3d(0.5, 0, 2).normalized();
    EXPECT_LT((vertex_normals(m).row(0) - expected).norm(), 1e-15);
}

TEST(Normals, at_other_positions_equal_those_of_a_rebuilt_mesh_bitwise) {
    const Mesh sphere = icosphere(3);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    MatrixXd V = sphere.positions();
    for (int i = 0; i < V.rows(); ++i)
        V.row(i) += Eigen::RowVector3d(u(rng), u(rng), u(rng));
    V.row(5) = V.row(6);  // a degenerate face or two on the way
    Mesh moved = sphere;
    moved.set_positions(V);
    const MatrixXd expected = vertex_normals(moved);
    EXPECT_EQ(vertex_normals(sphere, V), expected);
    EXPECT_GT((expected - vertex_normals(sphere)).norm(), 1e-3) << "the positions matter";
    EXPECT_THROW(vertex_normals(sphere, MatrixXd::Zero(3, 3)), InvalidInputException);
}
