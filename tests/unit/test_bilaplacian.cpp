#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/deformation_patch.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// An icosphere with its vertices pushed around at random: irregular valences' neighbourhoods,
// obtuse triangles and negative cotangent weights, so the mass matrix and the weights matter.
Mesh jittered_icosphere(int subdivisions, double amount, unsigned seed = 7) {
    const Mesh sphere = icosphere(subdivisions);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MatrixXd V = sphere.positions();
    const double h = sphere.mean_edge_length();
    for (int i = 0; i < V.rows(); ++i)
        V.row(i) += amount * h * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    return Mesh(V, sphere.faces());
}

// L M⁻¹ L over the whole mesh, built here from the operators alone.
SparseMatrix full_bilaplacian(const Mesh& mesh) {
    const SparseMatrix L = symmetric_laplacian(mesh);
    const VectorXd inv_mass = vertex_areas(mesh).cwiseInverse();
    return SparseMatrix(L * inv_mass.asDiagonal() * L);
}

MatrixXd bilaplacian_rest_rows(const Mesh& mesh, const std::vector<int>& ids) {
    MatrixXd T(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        T.row(i) = mesh.positions().row(ids[i]);
    return T;
}

std::vector<int> free_vertices(const Mesh& mesh, const std::vector<int>& handles,
                               const std::vector<int>& roi) {
    std::vector<char> movable(mesh.num_vertices(), roi.empty() ? 1 : 0);
    for (const int v : roi)
        movable[v] = 1;
    for (const int h : handles)
        movable[h] = 0;
    std::vector<int> free;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (movable[v])
            free.push_back(v);
    }
    return free;
}

// ‖(Q d)_free‖∞ / (‖Q‖∞ ‖d‖∞): the first-order optimality condition of the energy.
double relative_free_residual(const SparseMatrix& Q, const MatrixXd& d,
                              const std::vector<int>& free) {
    const MatrixXd r = Q * d;
    double worst = 0;
    for (const int v : free)
        worst = std::max(worst, r.row(v).cwiseAbs().maxCoeff());
    VectorXd row_sums = VectorXd::Zero(Q.rows());
    for (int c = 0; c < Q.outerSize(); ++c) {
        for (SparseMatrix::InnerIterator it(Q, c); it; ++it)
            row_sums[it.row()] += std::abs(it.value());
    }
    const double q_norm = row_sums.maxCoeff();
    return worst / (q_norm * d.cwiseAbs().maxCoeff());
}

}  // namespace

TEST(DeformationPatch, has_the_roi_then_two_rings) {
    const Mesh mesh = grid(10, 10);
    const std::vector<int> roi = {5 * 11 + 5};  // the centre vertex
    const DeformationPatch patch = make_deformation_patch(mesh, {}, roi, 2, "test");
    ASSERT_EQ(patch.layer_end.size(), 3u);
    EXPECT_EQ(patch.roi_size(), 1);
    // On this grid the one-ring of an interior vertex has 6 vertices, the two-ring 12 more.
    EXPECT_EQ(patch.layer_end[1] - patch.layer_end[0], 6);
    EXPECT_EQ(patch.layer_end[2] - patch.layer_end[1], 12);
    for (int k = 0; k < patch.size(); ++k)
        EXPECT_EQ(patch.local[patch.vertices[k]], k);
}

TEST(Bilaplacian, handles_at_rest_leave_the_mesh_bitwise_unchanged) {
    const Mesh mesh = jittered_icosphere(3, 0.2);
    const std::vector<int> handles{0, 100, 300, 500};
    const MatrixXd T = bilaplacian_rest_rows(mesh, handles);
    EXPECT_EQ(bilaplacian_deform(mesh, handles, {}, T), mesh.positions());
    const std::vector<int> roi = vertices_within(mesh, 100, 0.8);
    EXPECT_EQ(bilaplacian_deform(mesh, {100}, roi, T.row(1)), mesh.positions());
}

TEST(Bilaplacian, one_handle_without_roi_translates_the_mesh) {
    // Constants are the kernel of L M⁻¹ L: a single handle can only translate.
    const Mesh mesh = jittered_icosphere(3, 0.2);
    const Eigen::RowVector3d shift(0.3, -0.7, 0.2);
    const MatrixXd T = mesh.positions().row(42) + shift;
    const MatrixXd X = bilaplacian_deform(mesh, {42}, {}, T);
    const MatrixXd expected = mesh.positions().rowwise() + shift;
    EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-10 * mesh.bounding_box_diagonal());
}

TEST(Bilaplacian, outside_the_roi_is_bitwise_unchanged_and_handles_reach_their_targets) {
    const Mesh mesh = jittered_icosphere(4, 0.2);
    const std::vector<int> roi = vertices_within(mesh, 10, 0.9);
    const std::vector<int> handles{10};
    const MatrixXd T = bilaplacian_rest_rows(mesh, handles) * 1.3;
    BilaplacianData data;
    bilaplacian_precompute(mesh, handles, roi, {}, data);
    const MatrixXd X = bilaplacian_solve(data, T);
    std::vector<char> in_roi(mesh.num_vertices(), 0);
    for (const int v : roi)
        in_roi[v] = 1;
    int moved = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!in_roi[v])
            EXPECT_EQ(X.row(v), mesh.positions().row(v)) << "vertex " << v;
        else if (v != 10 && (X.row(v) - mesh.positions().row(v)).norm() > 1e-3)
            ++moved;
    }
    EXPECT_EQ(X.row(10), T.row(0));
    EXPECT_GT(moved, static_cast<int>(roi.size()) / 2);  // the ROI follows the handle
}

TEST(Bilaplacian, displacement_is_biharmonic_at_every_free_vertex) {
    const Mesh mesh = jittered_icosphere(4, 0.3);
    const SparseMatrix Q = full_bilaplacian(mesh);
    const std::vector<int> handles{3, 400, 1500, 2200};
    MatrixXd T = bilaplacian_rest_rows(mesh, handles);
    T.row(0) += Eigen::RowVector3d(0.2, 0.1, -0.3);
    T.row(2) += Eigen::RowVector3d(-0.1, 0.4, 0.0);
    {
        const MatrixXd d = bilaplacian_deform(mesh, handles, {}, T) - mesh.positions();
        EXPECT_LT(relative_free_residual(Q, d, free_vertices(mesh, handles, {})), 1e-8);
    }
    {
        // With an ROI the whole-mesh equation still holds inside it: the local system over the
        // ROI and its two rings is the whole problem.
        const std::vector<int> roi = vertices_within(mesh, 3, 1.2);
        const MatrixXd d = bilaplacian_deform(mesh, {3}, roi, T.row(0)) - mesh.positions();
        EXPECT_LT(relative_free_residual(Q, d, free_vertices(mesh, {3}, roi)), 1e-8);
    }
}

TEST(Bilaplacian, equals_a_dense_kkt_solve_of_the_same_energy) {
    const Mesh mesh = jittered_icosphere(2, 0.3, 11);
    const int n = mesh.num_vertices();
    const std::vector<int> roi = vertices_within(mesh, 0, 1.4);
    const std::vector<int> handles{0, roi[roi.size() / 2]};
    MatrixXd T = bilaplacian_rest_rows(mesh, handles);
    T.row(0) += Eigen::RowVector3d(0.3, -0.2, 0.5);
    T.row(1) += Eigen::RowVector3d(-0.1, 0.0, 0.2);
    const MatrixXd X = bilaplacian_deform(mesh, handles, roi, T);

    // [Q Cᵀ; C 0] [d; λ] = [0; y], C selecting the handles and every vertex outside the ROI.
    const Eigen::MatrixXd L = Eigen::MatrixXd(symmetric_laplacian(mesh));
    const Eigen::MatrixXd Q = L * vertex_areas(mesh).cwiseInverse().asDiagonal() * L;
    std::vector<char> in_roi(n, 0);
    for (const int v : roi)
        in_roi[v] = 1;
    std::vector<std::pair<int, Eigen::RowVector3d>> known;
    for (size_t i = 0; i < handles.size(); ++i)
        known.emplace_back(handles[i], T.row(i) - mesh.positions().row(handles[i]));
    for (int v = 0; v < n; ++v) {
        if (!in_roi[v])
            known.emplace_back(v, Eigen::RowVector3d::Zero());
    }
    const int k = static_cast<int>(known.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + k, 3);
    K.topLeftCorner(n, n) = Q;
    for (int c = 0; c < k; ++c) {
        K(n + c, known[c].first) = K(known[c].first, n + c) = 1;
        rhs.row(n + c) = known[c].second;
    }
    const Eigen::MatrixXd d = K.fullPivLu().solve(rhs).topRows(n);
    EXPECT_LT((X - mesh.positions() - d).cwiseAbs().maxCoeff(), 1e-9 * d.cwiseAbs().maxCoeff());
}

TEST(Bilaplacian, reproduces_a_cubic_height_field_on_a_planar_grid) {
    // On a regular grid the cotangent Laplacian is the 5-point stencil and the interior masses
    // are equal, so L M⁻¹ L annihilates every cubic: a cubic prescribed around a block of free
    // vertices (at least two rings from the grid boundary) is the exact discrete solution.
    const int N = 20;
    const Mesh mesh = grid(N, N);
    auto f = [](double x, double y) {
        return x * x * x - 2 * x * x * y + 0.5 * x * y * y + y * y * y + x * x - y * y + 0.3 * x;
    };
    std::vector<int> handles;
    for (int j = 0; j <= N; ++j) {
        for (int i = 0; i <= N; ++i) {
            if (i < 4 || i > N - 4 || j < 4 || j > N - 4)
                handles.push_back(j * (N + 1) + i);
        }
    }
    MatrixXd T = bilaplacian_rest_rows(mesh, handles);
    for (int r = 0; r < T.rows(); ++r)
        T(r, 2) = f(T(r, 0), T(r, 1));
    const MatrixXd X = bilaplacian_deform(mesh, handles, {}, T);
    double worst = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const double x = mesh.positions()(v, 0), y = mesh.positions()(v, 1);
        worst = std::max(worst, std::abs(X(v, 2) - f(x, y)));
        EXPECT_NEAR(X(v, 0), x, 1e-12);
        EXPECT_NEAR(X(v, 1), y, 1e-12);
    }
    EXPECT_LT(worst, 1e-10);
}

namespace {

// Largest |d_z| on the ROI's innermost ring (ROI vertices next to one outside, not handles),
// bi-Laplacian and harmonic, on an N by N unit grid with a disk of handles lifted by 0.2.
// The harmonic solve is min_quad_with_fixed with Q = L, the same hard constraints.
std::pair<double, double> boundary_ring_displacements(int N) {
    const Mesh mesh = grid(N, N);
    const int center = (N / 2) * (N + 1) + N / 2;
    const std::vector<int> roi = vertices_within(mesh, center, 0.3);
    const std::vector<int> handles = vertices_within(mesh, center, 0.08);
    MatrixXd T = bilaplacian_rest_rows(mesh, handles);
    T.col(2).array() += 0.2;
    const MatrixXd d_bi = bilaplacian_deform(mesh, handles, roi, T) - mesh.positions();

    std::vector<char> in_roi(mesh.num_vertices(), 0), is_handle(mesh.num_vertices(), 0);
    for (const int v : roi)
        in_roi[v] = 1;
    for (const int v : handles)
        is_handle[v] = 1;
    std::vector<int> known = handles;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!in_roi[v])
            known.push_back(v);
    }
    MatrixXd Y = MatrixXd::Zero(known.size(), 3);
    Y.topRows(handles.size()) = T - bilaplacian_rest_rows(mesh, handles);
    MinQuadWithFixedData harmonic;
    min_quad_with_fixed_precompute(symmetric_laplacian(mesh), known, harmonic);
    const MatrixXd d_harm = min_quad_with_fixed_solve(harmonic, MatrixXd(), Y);

    double bi = 0, harm = 0;
    for (const int v : roi) {
        bool at_boundary = false;
        for (const int u : mesh.topology().neighbors(v))
            at_boundary = at_boundary || !in_roi[u];
        if (at_boundary && !is_handle[v]) {
            bi = std::max(bi, std::abs(d_bi(v, 2)));
            harm = std::max(harm, std::abs(d_harm(v, 2)));
        }
    }
    return {bi, harm};
}

}  // namespace

TEST(Bilaplacian, fades_in_with_a_c1_falloff_at_the_roi_boundary) {
    // C¹ against C⁰: one ring inside the ROI boundary the biharmonic displacement is second
    // order in the spacing h, the harmonic one (the membrane, like the Laplacian ROI editing)
    // first order. Dividing h by 4 must divide the first by about 16, the second by about 4
    // (measured: 11.2 and 3.8 from N = 40 to 160, the geodesic disk being jagged on a grid).
    const auto [bi40, harm40] = boundary_ring_displacements(40);
    const auto [bi160, harm160] = boundary_ring_displacements(160);
    EXPECT_LT(bi160, bi40 / 8) << bi40 << " -> " << bi160;
    EXPECT_GT(harm160, harm40 / 5) << harm40 << " -> " << harm160;
    EXPECT_LT(bi160, harm160 / 2);
}

TEST(Bilaplacian, a_precompute_serves_many_solves_and_is_linear_in_the_targets) {
    const Mesh mesh = torus(40, 16);
    const std::vector<int> handles{0, 200, 400};
    BilaplacianData data;
    bilaplacian_precompute(mesh, handles, {}, {}, data);
    const MatrixXd rest = bilaplacian_rest_rows(mesh, handles);
    MatrixXd A = rest, B = rest;
    A(0, 2) += 0.3;
    B(1, 0) -= 0.2;
    const MatrixXd dA = bilaplacian_solve(data, A) - mesh.positions();
    const MatrixXd dB = bilaplacian_solve(data, B) - mesh.positions();
    const MatrixXd dAB = bilaplacian_solve(data, A + B - rest) - mesh.positions();
    EXPECT_LT((dAB - dA - dB).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(bilaplacian_solve(data, A), bilaplacian_deform(mesh, handles, {}, A));
}

TEST(Bilaplacian, real_mesh_with_roi_stays_biharmonic) {
    const Mesh mesh = read_mesh(test::cgal_mesh_path("homer.off"));
    const int handle = 2441;  // the seed's head anchor
    const std::vector<int> roi = vertices_within(mesh, handle, 0.25 * mesh.bounding_box_diagonal());
    MatrixXd T = mesh.positions().row(handle);
    T(0, 0) += 0.05 * mesh.bounding_box_diagonal();
    const MatrixXd d = bilaplacian_deform(mesh, {handle}, roi, T) - mesh.positions();
    EXPECT_LT(relative_free_residual(full_bilaplacian(mesh), d, free_vertices(mesh, {handle}, roi)),
              1e-8);
}

TEST(Bilaplacian, every_roi_vertex_a_handle_needs_no_system) {
    const Mesh mesh = icosphere(2);
    const std::vector<int> ids{4, 5};
    MatrixXd T = bilaplacian_rest_rows(mesh, ids);
    T.array() += 0.1;
    const MatrixXd X = bilaplacian_deform(mesh, ids, ids, T);
    EXPECT_EQ(X.row(4), T.row(0));
    EXPECT_EQ(X.row(5), T.row(1));
    EXPECT_EQ(X.row(6), mesh.positions().row(6));
}

TEST(Bilaplacian, bad_input_is_rejected_with_typed_errors) {
    const Mesh mesh = icosphere(2);
    const int n = mesh.num_vertices();
    const std::vector<int> roi = vertices_within(mesh, 0, 0.5);
    BilaplacianData data;
    bilaplacian_precompute(mesh, {0}, roi, {}, data);
    const auto handles_before = data.handles;
    EXPECT_THROW(bilaplacian_precompute(mesh, {n - 1}, roi, {}, data), InvalidInputException)
        << "handle outside the ROI";
    EXPECT_THROW(bilaplacian_precompute(mesh, {n}, {}, {}, data), InvalidInputException);
    EXPECT_THROW(bilaplacian_precompute(mesh, {-1}, {}, {}, data), InvalidInputException);
    EXPECT_THROW(bilaplacian_precompute(mesh, {0}, {0, n + 3}, {}, data), InvalidInputException);
    EXPECT_THROW(bilaplacian_precompute(mesh, {0, 5, 0}, {}, {}, data), InvalidInputException);
    EXPECT_THROW(bilaplacian_precompute(mesh, {}, {}, {}, data), InvalidInputException)
        << "no handle: translations are free";
    // A failed precompute leaves the data as it was.
    EXPECT_EQ(data.handles, handles_before);
    EXPECT_EQ(data.patch.roi_size(), static_cast<int>(roi.size()));

    EXPECT_THROW(bilaplacian_solve(data, MatrixXd::Zero(2, 3)), InvalidInputException);
    EXPECT_THROW(bilaplacian_solve(data, MatrixXd::Zero(1, 2)), InvalidInputException);
    MatrixXd nan = MatrixXd::Zero(1, 3);
    nan(0, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(bilaplacian_solve(data, nan), InvalidInputException);
    try {
        bilaplacian_solve(data, MatrixXd::Zero(3, 3));
        FAIL();
    } catch (const InvalidInputException& e) {
        EXPECT_EQ(std::string(e.what()).rfind("bilaplacian_solve:", 0), 0u) << e.what();
    }
}

TEST(Bilaplacian, each_component_needs_a_handle_or_a_fixed_vertex) {
    // Two spheres side by side.
    const Mesh a = icosphere(1);
    MatrixXd V(2 * a.num_vertices(), 3);
    MatrixXi F(2 * a.num_faces(), 3);
    V << a.positions(), a.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    F << a.faces(), a.faces().array() + a.num_vertices();
    const Mesh two(V, F);
    BilaplacianData data;
    EXPECT_THROW(bilaplacian_precompute(two, {0}, {}, {}, data), InvalidInputException);
    // An ROI covering the whole second sphere without a handle in it is singular too.
    std::vector<int> second(a.num_vertices());
    for (int i = 0; i < a.num_vertices(); ++i)
        second[i] = a.num_vertices() + i;
    EXPECT_THROW(bilaplacian_precompute(two, {}, second, {}, data), InvalidInputException);
    EXPECT_NO_THROW(bilaplacian_precompute(two, {0, a.num_vertices()}, {}, {}, data));
}
