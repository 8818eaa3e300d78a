#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/laplacian.h"

using namespace lapedit;

namespace {

// Reference cotangent weights computed differently from the code under test: each corner's
// cotangent from the side lengths alone, cot = (a² + b² − c²) / (4·area) with c the opposite
// side and the area from Heron's formula (in its stable form). Returns w_ij for i < j.
std::map<std::pair<int, int>, double> reference_cotangent_weights(const Mesh& m) {
    std::map<std::pair<int, int>, double> w;
    for (int f = 0; f < m.num_faces(); ++f) {
        int v[3];
        double len[3];  // len[k] = side opposite corner k
        for (int k = 0; k < 3; ++k)
            v[k] = m.faces()(f, k);
        for (int k = 0; k < 3; ++k) {
            len[k] = (m.positions().row(v[(k + 1) % 3]) - m.positions().row(v[(k + 2) % 3])).norm();
        }
        double s[3] = {len[0], len[1], len[2]};
        std::sort(s, s + 3);  // s[2] >= s[1] >= s[0]
        const double area = 0.25 * std::sqrt((s[2] + (s[1] + s[0])) * (s[0] - (s[2] - s[1])) *
                                             (s[0] + (s[2] - s[1])) * (s[2] + (s[1] - s[0])));
        for (int k = 0; k < 3; ++k) {
            const double a = len[(k + 1) % 3], b = len[(k + 2) % 3], c = len[k];
            const double cot = (a * a + b * b - c * c) / (4.0 * area);
            const int i = v[(k + 1) % 3], j = v[(k + 2) % 3];
            w[std::minmax(i, j)] += cot / 2.0;
        }
    }
    return w;
}

double reference_total_area(const Mesh& m) {
    double total = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
        const Vector3d a = row3(m.positions(), m.faces()(f, 0));
        const Vector3d b = row3(m.positions(), m.faces()(f, 1));
        const Vector3d c = row3(m.positions(), m.faces()(f, 2));
        // Half the parallelogram spanned from corner b, not a, to differ from the code.
        total += 0.5 * (a - b).cross(c - b).norm();
    }
    return total;
}

// A grid with an extra vertex nobody references (id #V).
Mesh with_isolated_vertex(const Mesh& m) {
    MatrixXd V(m.num_vertices() + 1, 3);
    V << m.positions(), Eigen::RowVector3d(5.0, 5.0, 5.0);
    return Mesh(V, m.faces());
}

// A planar mesh with obtuse triangles and negative weights: grid sheared by x += shear·y,
// interior vertices jittered, then placed in a tilted plane through p0 with axes u, v.
Mesh sheared_planar_grid(int n, double shear, double jitter, unsigned seed) {
    const Mesh g = grid(n, n);
    MatrixXd V = g.positions();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter / n, jitter / n);
    for (int v = 0; v < V.rows(); ++v) {
        const int i = v % (n + 1), j = v / (n + 1);
        if (i > 0 && i < n && j > 0 && j < n) {
            V(v, 0) += u(rng);
            V(v, 1) += u(rng);
        }
        V(v, 0) += shear * V(v, 1);
    }
    // The helper is only useful if no triangle folded over.
    for (int f = 0; f < g.num_faces(); ++f) {
        const Eigen::Vector2d p = V.row(g.faces()(f, 0)).head<2>().transpose();
        const Eigen::Vector2d q = V.row(g.faces()(f, 1)).head<2>().transpose() - p;
        const Eigen::Vector2d r = V.row(g.faces()(f, 2)).head<2>().transpose() - p;
        if (!(q.x() * r.y() - q.y() * r.x() > 0))
            ADD_FAILURE() << "face " << f << " folded over";
    }
    const Vector3d p0(0.3, -0.2, 1.0), a = Vector3d(1, 2, 2) / 3.0,
                                       b = Vector3d(2, 1, -2) / 3.0;  // orthonormal
    MatrixXd P(V.rows(), 3);
    for (int v = 0; v < V.rows(); ++v)
        P.row(v) = (p0 + V(v, 0) * a + V(v, 1) * b).transpose();
    return Mesh(P, g.faces());
}

std::vector<char> laplacian_boundary_flags(const Mesh& m) {
    std::vector<char> flags(m.num_vertices(), 0);
    for (const auto& loop : m.topology().boundary_loops) {
        for (int v : loop)
            flags[v] = 1;
    }
    return flags;
}

MatrixXd dense(const SparseMatrix& A) {
    return MatrixXd(A);
}

struct NamedMesh {
    const char* name;
    Mesh mesh;
};

std::vector<NamedMesh> kernel_meshes() {
    return {{"icosphere", icosphere(2)},
            {"grid", grid(6, 4, 1.5, 1.0)},
            {"torus", torus(20, 10)},
            {"sheared grid", sheared_planar_grid(6, 0.8, 0.3, 1)},
            {"icosphere + isolated vertex", with_isolated_vertex(icosphere(1))}};
}

}  // namespace

TEST(Laplacian, to_string_names_the_weights) {
    EXPECT_STREQ(to_string(Weights::Uniform), "uniform");
    EXPECT_STREQ(to_string(Weights::Cotangent), "cotangent");
}

TEST(Laplacian, constants_are_in_the_kernel_of_both_forms_and_weights) {
    for (const auto& [name, m] : kernel_meshes()) {
        for (Weights w : {Weights::Uniform, Weights::Cotangent}) {
            SCOPED_TRACE(std::string(name) + " / " + to_string(w));
            const VectorXd one = VectorXd::Ones(m.num_vertices());
            EXPECT_LT((symmetric_laplacian(m, {w}) * one).lpNorm<Eigen::Infinity>(), 1e-12);
            EXPECT_LT((normalized_laplacian(m, {w}) * one).lpNorm<Eigen::Infinity>(), 1e-12);
            EXPECT_EQ(weight_matrix(m, {w}).diagonal().cwiseAbs().maxCoeff(), 0.0);
        }
    }
}

TEST(Laplacian, isolated_vertex_has_an_all_zero_row_and_column_in_every_form) {
    const Mesh m = with_isolated_vertex(icosphere(1));
    const int iso = m.num_vertices() - 1;
    ASSERT_EQ(m.topology().isolated_vertices, std::vector<int>{iso});
    for (Weights w : {Weights::Uniform, Weights::Cotangent}) {
        SCOPED_TRACE(to_string(w));
        for (const SparseMatrix& L :
             {weight_matrix(m, {w}), symmetric_laplacian(m, {w}), normalized_laplacian(m, {w})}) {
            const MatrixXd D = dense(L);
            EXPECT_EQ(D.row(iso).cwiseAbs().sum(), 0.0);
            EXPECT_EQ(D.col(iso).cwiseAbs().sum(), 0.0);
        }
        // The other vertices are unaffected by the extra one.
        const MatrixXd with = dense(symmetric_laplacian(m, {w}));
        const MatrixXd without = dense(symmetric_laplacian(icosphere(1), {w}));
        EXPECT_LT((with.topLeftCorner(iso, iso) - without).cwiseAbs().maxCoeff(), 1e-15);
    }
}

TEST(Laplacian, symmetric_form_is_symmetric_positive_semidefinite_with_a_one_dimensional_kernel) {
    const std::vector<NamedMesh> meshes = {{"icosphere", icosphere(2)},
                                           {"torus", torus(12, 8)},
                                           {"sheared grid", sheared_planar_grid(6, 0.8, 0.3, 2)}};
    for (const auto& [name, m] : meshes) {
        for (Weights w : {Weights::Uniform, Weights::Cotangent}) {
            SCOPED_TRACE(std::string(name) + " / " + to_string(w));
            const MatrixXd L = dense(symmetric_laplacian(m, {w}));
            EXPECT_EQ((L - L.transpose()).cwiseAbs().maxCoeff(), 0.0);
            Eigen::SelfAdjointEigenSolver<MatrixXd> eig(L, Eigen::EigenvaluesOnly);
            ASSERT_EQ(eig.info(), Eigen::Success);
            EXPECT_GE(eig.eigenvalues()[0], -1e-10);
            EXPECT_LT(std::abs(eig.eigenvalues()[0]), 1e-10);  // the constants
            EXPECT_GT(eig.eigenvalues()[1], 1e-6);             // connected: nothing else
        }
    }
}

TEST(Laplacian, weights_and_quadratic_form_match_an_independent_edge_sum) {
    // A sphere with moved vertices, so the weights are all different (some negative).
    Mesh m = icosphere(2);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.08, 0.08);
    MatrixXd V = m.positions();
    for (int i = 0; i < V.rows(); ++i) {
        for (int k = 0; k < 3; ++k)
            V(i, k) += u(rng);
    }
    m.set_positions(V);
    const auto ref = reference_cotangent_weights(m);
    ASSERT_EQ(ref.size(), static_cast<size_t>(m.topology().num_edges()));

    const MatrixXd W = dense(weight_matrix(m));
    bool some_negative = false;
    for (const auto& [e, w] : ref) {
        EXPECT_NEAR(W(e.first, e.second), w, 1e-12);
        EXPECT_EQ(W(e.first, e.second), W(e.second, e.first));
        some_negative |= w < 0;
    }
    EXPECT_TRUE(some_negative) << "the perturbation should create obtuse pairs";
    EXPECT_EQ(weight_matrix(m).nonZeros(), 2 * m.topology().num_edges());

    const SparseMatrix Lc = symmetric_laplacian(m, {Weights::Cotangent});
    const SparseMatrix Lu = symmetric_laplacian(m, {Weights::Uniform});
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 5; ++trial) {
        VectorXd x(m.num_vertices());
        for (int i = 0; i < x.size(); ++i)
            x[i] = g(rng);
        double cot_sum = 0, uniform_sum = 0;
        for (const auto& [e, w] : ref) {
            const double d = x[e.first] - x[e.second];
            cot_sum += w * d * d;
            uniform_sum += d * d;
        }
        EXPECT_NEAR(x.dot(Lc * x), cot_sum, 1e-10 * std::abs(cot_sum));
        EXPECT_NEAR(x.dot(Lu * x), uniform_sum, 1e-12 * uniform_sum);
    }
}

TEST(Laplacian, normalized_form_is_identity_minus_inverse_degree_times_weights_by_hand) {
    // A 4 by 3 rectangle split along the diagonal 1-2: two 3-4-5 right triangles.
    //   2 ---- 3      triangle (0,1,2): right angle at 0, cot at 1 = 4/3, cot at 2 = 3/4
    //   |  \   |      triangle (1,3,2): right angle at 3, cot at 1 = 3/4, cot at 2 = 4/3
    //   0 ---- 1
    MatrixXd V(4, 3);
    V << 0, 0, 0, 4, 0, 0, 0, 3, 0, 4, 3, 0;
    MatrixXi F(2, 3);
    F << 0, 1, 2, 1, 3, 2;
    const Mesh m(V, F);
    MatrixXd W = MatrixXd::Zero(4, 4);
    auto set = [&](int i, int j, double w) { W(i, j) = W(j, i) = w; };
    set(0, 1, 3.0 / 8);  // cot(angle at 2) / 2
    set(0, 2, 2.0 / 3);  // cot(angle at 1) / 2
    set(1, 2, 0.0);      // two right angles
    set(1, 3, 2.0 / 3);
    set(2, 3, 3.0 / 8);
    const VectorXd d = W.rowwise().sum();
    const MatrixXd expected = MatrixXd::Identity(4, 4) - d.cwiseInverse().asDiagonal() * W;
    EXPECT_LT((dense(weight_matrix(m)) - W).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((dense(normalized_laplacian(m)) - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT(
        (dense(symmetric_laplacian(m)) - (MatrixXd(d.asDiagonal()) - W)).cwiseAbs().maxCoeff(),
        1e-15);

    // Uniform: vertices 1 and 2 have three neighbours, 0 and 3 two.
    MatrixXd U(4, 4);
    U << 1, -0.5, -0.5, 0,                //
        -1.0 / 3, 1, -1.0 / 3, -1.0 / 3,  //
        -1.0 / 3, -1.0 / 3, 1, -1.0 / 3,  //
        0, -0.5, -0.5, 1;
    EXPECT_LT((dense(normalized_laplacian(m, {Weights::Uniform})) - U).cwiseAbs().maxCoeff(),
              1e-15);
}

TEST(Laplacian, normalized_form_has_unit_diagonal_and_rows_summing_to_zero) {
    const Mesh m = sheared_planar_grid(8, 0.8, 0.3, 3);
    for (Weights w : {Weights::Uniform, Weights::Cotangent}) {
        SCOPED_TRACE(to_string(w));
        const MatrixXd L = dense(normalized_laplacian(m, {w}));
        EXPECT_LT((L.diagonal() - VectorXd::Ones(m.num_vertices())).cwiseAbs().maxCoeff(), 1e-15);
        EXPECT_LT(L.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12);
        // −w_ij / d_i: compare with the symmetric form's entries, row by row.
        const MatrixXd S = dense(symmetric_laplacian(m, {w}));
        for (int i = 0; i < L.rows(); ++i) {
            EXPECT_LT((L.row(i) - S.row(i) / S(i, i)).cwiseAbs().maxCoeff(), 1e-14);
        }
    }
}

TEST(Laplacian, cotangent_weight_sums_are_positive_even_with_negative_weights) {
    // Each face adds sin α / (2 sin β sin γ) > 0 to the weight sum of its corner with angle α.
    const Mesh m = sheared_planar_grid(8, 1.5, 0.15, 4);
    const MatrixXd W = dense(weight_matrix(m));
    EXPECT_LT(W.minCoeff(), -0.1);
    VectorXd expected = VectorXd::Zero(m.num_vertices());
    for (int f = 0; f < m.num_faces(); ++f) {
        Vector3d p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = row3(m.positions(), m.faces()(f, k));
        double angle[3];
        for (int k = 0; k < 3; ++k) {
            const Vector3d a = (p[(k + 1) % 3] - p[k]).normalized();
            const Vector3d b = (p[(k + 2) % 3] - p[k]).normalized();
            angle[k] = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
        }
        for (int k = 0; k < 3; ++k) {
            expected[m.faces()(f, k)] += std::sin(angle[k]) / (2.0 * std::sin(angle[(k + 1) % 3]) *
                                                               std::sin(angle[(k + 2) % 3]));
        }
    }
    const VectorXd sums = W.rowwise().sum();
    EXPECT_GT(sums.minCoeff(), 0.0);
    EXPECT_LT((sums - expected).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NO_THROW(normalized_laplacian(m));
}

TEST(Laplacian, equilateral_triangle_edges_get_half_the_cotangent_of_60_degrees) {
    // In a tilted plane, so nothing depends on the axes.
    const Vector3d o(1, 2, 3), a = Vector3d(1, 2, 2) / 3.0, b = Vector3d(2, 1, -2) / 3.0;
    MatrixXd V(4, 3);
    V.row(0) = o.transpose();
    V.row(1) = (o + 2.0 * a).transpose();
    V.row(2) = (o + a + std::sqrt(3.0) * b).transpose();
    V.row(3) = (o + 3.0 * a + std::sqrt(3.0) * b).transpose();  // second triangle on edge 1-2
    MatrixXi F1(1, 3), F2(2, 3);
    F1 << 0, 1, 2;
    F2 << 0, 1, 2, 1, 3, 2;
    const double half_cot60 = 1.0 / (2.0 * std::sqrt(3.0));

    const MatrixXd W1 = dense(weight_matrix(Mesh(V, F1)));
    for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {0, 2}})
        EXPECT_NEAR(W1(i, j), half_cot60, 1e-15);
    const MatrixXd C = face_cotangents(Mesh(V, F1));
    EXPECT_LT((C.array() - 1.0 / std::sqrt(3.0)).abs().maxCoeff(), 1e-15);

    // A rhombus of two equilateral triangles: the shared edge has two terms.
    const MatrixXd W2 = dense(weight_matrix(Mesh(V, F2)));
    EXPECT_NEAR(W2(1, 2), 2 * half_cot60, 1e-15);
    EXPECT_NEAR(W2(0, 1), half_cot60, 1e-15);
    EXPECT_NEAR(W2(1, 3), half_cot60, 1e-15);
    EXPECT_EQ(W2(0, 3), 0.0);
}

TEST(Laplacian, face_cotangents_of_a_3_4_5_and_an_obtuse_triangle) {
    MatrixXd V(4, 3);
    V << 0, 0, 0, 4, 0, 0, 0, 3, 0,  // right angle at 0
        2, 1, 0;
    MatrixXi F(2, 3);
    F << 0, 1, 2,  //
        0, 1, 3;   // (0,0), (4,0), (2,1): 2·atan(1/2) at 0 and 1, obtuse at 3
    const MatrixXd C = face_cotangents(Mesh(V, F));
    EXPECT_NEAR(C(0, 0), 0.0, 1e-15);
    EXPECT_NEAR(C(0, 1), 4.0 / 3.0, 1e-15);
    EXPECT_NEAR(C(0, 2), 3.0 / 4.0, 1e-15);
    EXPECT_NEAR(C(1, 0), 2.0, 1e-15);  // cot(atan(1/2)) = 2
    EXPECT_NEAR(C(1, 1), 2.0, 1e-15);
    EXPECT_NEAR(C(1, 2), -0.75, 1e-15);  // cot(π − 2·atan(1/2)) = −(4 − 1)/(2·2)
}

TEST(Laplacian, cotangent_reproduces_linear_functions_at_interior_vertices_of_a_planar_mesh) {
    const Mesh m = sheared_planar_grid(10, 0.8, 0.35, 5);
    const std::vector<char> boundary = laplacian_boundary_flags(m);
    // f = a·x + b·y + c·z + d is linear on the tilted plane.
    const VectorXd f =
        m.positions() * Vector3d(0.7, -1.3, 2.1) + VectorXd::Constant(m.num_vertices(), 0.4);
    for (Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const VectorXd Ls = symmetric_laplacian(m, {w}) * f;
        const VectorXd Ln = normalized_laplacian(m, {w}) * f;
        double worst_s = 0, worst_n = 0;
        for (int v = 0; v < m.num_vertices(); ++v) {
            if (boundary[v])
                continue;
            worst_s = std::max(worst_s, std::abs(Ls[v]));
            worst_n = std::max(worst_n, std::abs(Ln[v]));
        }
        if (w == Weights::Cotangent) {
            EXPECT_LT(worst_s, 1e-12);
            EXPECT_LT(worst_n, 1e-12);
        } else {
            // The umbrella operator has no linear precision on an irregular mesh.
            EXPECT_GT(worst_n, 1e-3);
        }
    }
}

TEST(Laplacian, cotangent_laplacian_of_a_right_isosceles_grid_is_the_five_point_stencil) {
    const int n = 6;
    const Mesh m = grid(n, n, 1.5, 1.5);  // square cells: right isosceles triangles
    const MatrixXd L = dense(symmetric_laplacian(m));
    const MatrixXd W = dense(weight_matrix(m));
    auto id = [&](int i, int j) { return j * (n + 1) + i; };
    for (int j = 1; j < n; ++j) {
        for (int i = 1; i < n; ++i) {
            VectorXd expected = VectorXd::Zero(m.num_vertices());
            expected[id(i, j)] = 4;
            expected[id(i - 1, j)] = expected[id(i + 1, j)] = -1;
            expected[id(i, j - 1)] = expected[id(i, j + 1)] = -1;
            EXPECT_LT((L.row(id(i, j)).transpose() - expected).cwiseAbs().maxCoeff(), 1e-14);
            // The diagonals of the cells are edges with two right angles opposite.
            EXPECT_NEAR(W(id(i, j), id(i + 1, j + 1)), 0.0, 1e-15);
            EXPECT_NEAR(W(id(i, j), id(i - 1, j - 1)), 0.0, 1e-15);
        }
    }
    // The zero weights are stored: the pattern is the edge set.
    EXPECT_EQ(weight_matrix(m).nonZeros(), 2 * m.topology().num_edges());
}

TEST(Laplacian, dirichlet_energy_of_z_on_the_unit_sphere) {
    // For f = z on the unit sphere ∫|∇f|² = ∫(1 − z²) dA = 4π − 4π/3 = 8π/3. With
    // w = (cot α + cot β)/2, fᵀ(D − W)f = Σ_edges w (f_i − f_j)² is exactly ∫|∇f_h|² of the
    // piecewise linear interpolant, so the Dirichlet energy ½∫|∇f|² is ½ fᵀ(D − W)f = 4π/3.
    const Mesh m = icosphere(4);
    const VectorXd z = m.positions().col(2);
    const double energy = 0.5 * z.dot(symmetric_laplacian(m) * z);
    EXPECT_NEAR(energy, 4.0 * M_PI / 3.0, 0.01 * 4.0 * M_PI / 3.0);
    RecordProperty("dirichlet_energy_relative_error",
                   std::to_string(std::abs(energy / (4.0 * M_PI / 3.0) - 1.0)));
    // x, y and z together: ∫|∇x|² + |∇y|² + |∇z|² = ∫ 2 dA = 8π. On a triangle the gradients
    // of the coordinates form the projection onto its plane (trace 2), so on any mesh
    // trace(Vᵀ(D − W)V) is exactly twice the total area.
    const double all = (m.positions().transpose() * symmetric_laplacian(m) * m.positions()).trace();
    EXPECT_NEAR(all, 8.0 * M_PI, 0.01 * 8.0 * M_PI);
    Mesh t = torus(20, 9);
    MatrixXd V = t.positions();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (int i = 0; i < V.rows(); ++i) {
        for (int k = 0; k < 3; ++k)
            V(i, k) += u(rng);
    }
    t.set_positions(V);
    const double trace = (V.transpose() * symmetric_laplacian(t) * V).trace();
    EXPECT_NEAR(trace, 2.0 * reference_total_area(t), 1e-12 * trace);
}

TEST(Laplacian, clamp_raises_negative_cotangent_weights_only) {
    const Mesh m = sheared_planar_grid(6, 1.5, 0.0, 0);
    const MatrixXd W = dense(weight_matrix(m));
    ASSERT_LT(W.minCoeff(), 0.0);
    for (double clamp_min : {0.0, 0.05}) {
        SCOPED_TRACE(clamp_min);
        WeightOptions options;
        options.clamp = true;
        options.clamp_min = clamp_min;
        const SparseMatrix Wc = weight_matrix(m, options);
        EXPECT_EQ(Wc.nonZeros(), weight_matrix(m).nonZeros());
        const MatrixXd D = dense(Wc);
        const Topology& t = m.topology();
        for (int e = 0; e < t.num_edges(); ++e) {
            const int i = t.edges(e, 0), j = t.edges(e, 1);
            EXPECT_EQ(D(i, j), std::max(W(i, j), clamp_min));
            EXPECT_EQ(D(j, i), D(i, j));
        }
        EXPECT_EQ(D.diagonal().cwiseAbs().maxCoeff(), 0.0);
        EXPECT_LT((symmetric_laplacian(m, options) * VectorXd::Ones(m.num_vertices())).norm(),
                  1e-12);
        EXPECT_LT(
            (dense(normalized_laplacian(m, options)).diagonal().array() - 1.0).abs().maxCoeff(),
            1e-15);
        // Uniform weights are never clamped.
        WeightOptions uniform = options;
        uniform.weights = Weights::Uniform;
        uniform.clamp_min = 2.0;
        EXPECT_EQ(dense(weight_matrix(m, uniform)).maxCoeff(), 1.0);
    }
}

TEST(Laplacian, a_zero_area_face_is_mollified_not_rejected) {
    // grid(4, 4): face 17 is (10, 16, 15); put vertex 15 on the segment 10-16. The lengths are
    // mollified (Sharp & Crane 2020, test_mollification.cpp): no error, and every operator is
    // finite.
    Mesh m = grid(4, 4);
    ASSERT_EQ(m.faces().row(17), (Eigen::RowVector3i(10, 16, 15)));
    MatrixXd V = m.positions();
    V.row(15) = 0.5 * (V.row(10) + V.row(16));
    m.set_positions(V);
    EXPECT_EQ(mollification(m).degenerate_faces, 1);
    EXPECT_TRUE(dense(weight_matrix(m)).allFinite());
    EXPECT_TRUE(dense(symmetric_laplacian(m)).allFinite());
    EXPECT_TRUE(dense(normalized_laplacian(m)).allFinite());
    EXPECT_TRUE(face_cotangents(m).allFinite());
    // Uniform weights do not need the angles and are unchanged.
    EXPECT_EQ(dense(weight_matrix(m, {Weights::Uniform})).maxCoeff(), 1.0);
    // Areas: the flat face gets a small positive one; the total moves by about ε / l.
    EXPECT_GT(face_areas(m)[17], 0.0);
    EXPECT_LT(face_areas(m)[17], 1e-2 * face_areas(m)[0]);
    const double total = reference_total_area(m);
    EXPECT_NEAR(vertex_areas(m).sum(), total, 1e-3 * total);
    EXPECT_GT(vertex_areas(m).minCoeff(), 0.0);

    // Two coincident vertices make a zero-area face too.
    Mesh c = grid(2, 2);
    MatrixXd Vc = c.positions();
    Vc.row(4) = Vc.row(0);
    c.set_positions(Vc);
    EXPECT_GE(mollification(c).degenerate_faces, 1);
    EXPECT_TRUE(dense(weight_matrix(c)).allFinite());
}

TEST(Mass, both_mass_types_sum_to_the_total_area) {
    const std::vector<NamedMesh> meshes = {{"icosphere", icosphere(3)},
                                           {"torus", torus(30, 12)},
                                           {"sheared grid", sheared_planar_grid(8, 1.5, 0.15, 6)},
                                           {"bar", bar(6)},
                                           {"isolated", with_isolated_vertex(icosphere(1))}};
    for (const auto& [name, m] : meshes) {
        SCOPED_TRACE(name);
        const double total = reference_total_area(m);
        EXPECT_NEAR(face_areas(m).sum(), total, 1e-12 * total);
        for (MassType type : {MassType::Barycentric, MassType::MixedVoronoi}) {
            const VectorXd A = vertex_areas(m, type);
            EXPECT_NEAR(A.sum(), total, 1e-12 * total);
            EXPECT_GE(A.minCoeff(), 0.0);
        }
    }
    // The sheared grid lies in a plane: its area is exactly that of the unit square (shear and
    // jitter of interior vertices preserve it).
    EXPECT_NEAR(vertex_areas(sheared_planar_grid(8, 1.5, 0.15, 6)).sum(), 1.0, 1e-12);
    // icosphere(4) approximates the unit sphere from inside.
    for (MassType type : {MassType::Barycentric, MassType::MixedVoronoi}) {
        EXPECT_NEAR(vertex_areas(icosphere(4), type).sum(), 4 * M_PI, 0.01 * 4 * M_PI);
    }
}

TEST(Mass, voronoi_area_of_an_interior_grid_vertex_is_the_cell_area) {
    const int nx = 5, ny = 4;
    const Mesh m = grid(nx, ny, 2.0, 1.0);  // cells 0.4 by 0.25, right triangles
    const VectorXd A = vertex_areas(m, MassType::MixedVoronoi);
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i) {
            // The Voronoi cell of a lattice point, cut by the rectangle's border.
            const double wx = (i == 0 || i == nx) ? 0.2 : 0.4;
            const double wy = (j == 0 || j == ny) ? 0.125 : 0.25;
            EXPECT_NEAR(A[j * (nx + 1) + i], wx * wy, 1e-15) << i << ", " << j;
        }
    }
}

TEST(Mass, mixed_voronoi_areas_of_single_triangles) {
    MatrixXi F(1, 3);
    F << 0, 1, 2;
    {
        // 3-4-5, right angle at 0: circumcentre at the hypotenuse's midpoint (2, 1.5), so
        // vertex 0's region is the 2 by 1.5 rectangle, the others share the rest equally.
        MatrixXd V(3, 3);
        V << 0, 0, 0, 4, 0, 0, 0, 3, 0;
        const VectorXd A = vertex_areas(Mesh(V, F));
        EXPECT_NEAR(A[0], 3.0, 1e-14);
        EXPECT_NEAR(A[1], 1.5, 1e-14);
        EXPECT_NEAR(A[2], 1.5, 1e-14);
        EXPECT_LT((vertex_areas(Mesh(V, F), MassType::Barycentric).array() - 2.0).abs().maxCoeff(),
                  1e-15);
    }
    {
        // Obtuse at 2: area 2, so 1 at the obtuse corner and 0.5 at the others.
        MatrixXd V(3, 3);
        V << 0, 0, 0, 4, 0, 0, 1, 1, 0;
        const VectorXd A = vertex_areas(Mesh(V, F));
        EXPECT_NEAR(A[0], 0.5, 1e-15);
        EXPECT_NEAR(A[1], 0.5, 1e-15);
        EXPECT_NEAR(A[2], 1.0, 1e-15);
    }
    {
        // Acute, not equilateral: (0,0), (2,0), (1,2). Circumcentre (1, 3/4); vertex 0's
        // region is the kite 0, (1,0), (1,3/4), midpoint of 0-2 = (0.5,1): 3/8 + 5/16 = 11/16.
        MatrixXd V(3, 3);
        V << 0, 0, 0, 2, 0, 0, 1, 2, 0;
        const VectorXd A = vertex_areas(Mesh(V, F));
        EXPECT_NEAR(A[0], 11.0 / 16.0, 1e-15);
        EXPECT_NEAR(A[1], 11.0 / 16.0, 1e-15);
        EXPECT_NEAR(A[2], 2.0 - 22.0 / 16.0, 1e-15);
    }
}

TEST(Mass, mass_matrix_is_the_diagonal_of_the_vertex_areas) {
    const Mesh m = with_isolated_vertex(torus(16, 8));
    for (MassType type : {MassType::Barycentric, MassType::MixedVoronoi}) {
        const SparseMatrix M = mass_matrix(m, type);
        const VectorXd A = vertex_areas(m, type);
        EXPECT_EQ(M.rows(), m.num_vertices());
        EXPECT_EQ(M.cols(), m.num_vertices());
        EXPECT_EQ((dense(M) - MatrixXd(A.asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ(A[m.num_vertices() - 1], 0.0);  // the isolated vertex
    }
}

TEST(Laplacian, builds_the_cotangent_laplacian_of_a_big_icosphere_quickly) {
    const Mesh m = icosphere(7);  // 163,842 vertices, 327,680 faces
    const auto start = std::chrono::steady_clock::now();
    const SparseMatrix L = symmetric_laplacian(m);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RecordProperty("icosphere7_cotangent_laplacian_seconds", std::to_string(seconds));
    std::printf("cotangent symmetric_laplacian of icosphere(7), %d vertices: %.3f s\n",
                m.num_vertices(), seconds);
    EXPECT_EQ(L.nonZeros(), 2 * m.topology().num_edges() + m.num_vertices());
    EXPECT_LT((L * VectorXd::Ones(m.num_vertices())).lpNorm<Eigen::Infinity>(), 1e-12);
}
