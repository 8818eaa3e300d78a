#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// The seed's A = [L; w·S] and b = [δ; w·T], solved densely by Householder QR: a second method
// that shares nothing with the normal-equation Cholesky under test.
MatrixXd dense_least_squares(const Mesh& mesh, const std::vector<int>& anchors, const MatrixXd& T,
                             const EditingOptions& options) {
    const int n = mesh.num_vertices();
    const Eigen::MatrixXd L = Eigen::MatrixXd(normalized_laplacian(mesh, options.weights));
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + anchors.size(), n);
    Eigen::MatrixXd b(n + anchors.size(), 3);
    A.topRows(n) = L;
    b.topRows(n) = L * mesh.positions();
    for (size_t i = 0; i < anchors.size(); ++i) {
        A(n + i, anchors[i]) = options.anchor_weight;
        b.row(n + i) = options.anchor_weight * T.row(i);
    }
    return A.householderQr().solve(b);
}

MatrixXd targets_moved(const Mesh& mesh, const std::vector<int>& ids, const Vector3d& shift) {
    MatrixXd T(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        T.row(i) = mesh.positions().row(ids[i]);
    T.row(0) += shift.transpose();
    return T;
}

}  // namespace

TEST(LeastSquaresEditing, one_anchor_reconstructs_the_mesh_translated) {
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const Mesh mesh = icosphere(3);
        EditingOptions options;
        options.weights.weights = w;
        const Vector3d shift(0.3, -1.2, 2.0);
        MatrixXd T = mesh.positions().row(17) + shift.transpose();
        const MatrixXd X = least_squares_editing(mesh, {17}, T, options);
        const MatrixXd expected = mesh.positions().rowwise() + shift.transpose();
        EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-9 * mesh.bounding_box_diagonal())
            << to_string(w);
    }
}

TEST(LeastSquaresEditing, equals_a_dense_qr_solution_on_a_small_mesh) {
    const Mesh mesh = icosphere(2);
    const std::vector<int> ids{0, 5, 40, 100};
    const MatrixXd T = targets_moved(mesh, ids, Vector3d(0.2, 0.4, -0.1));
    for (const double w : {1.0, 1000.0}) {
        EditingOptions options;
        options.anchor_weight = w;
        options.restore_anchors = false;
        const MatrixXd X = least_squares_editing(mesh, ids, T, options);
        const MatrixXd Y = dense_least_squares(mesh, ids, T, options);
        EXPECT_LT((X - Y).norm() / Y.norm(), 1e-9) << "w = " << w;
    }
}

TEST(LeastSquaresEditing, restores_anchors_onto_their_targets) {
    const Mesh mesh = icosphere(2);
    const std::vector<int> ids{3, 60};
    const MatrixXd T = targets_moved(mesh, ids, Vector3d(0, 0, 0.5));
    const MatrixXd X = least_squares_editing(mesh, ids, T);
    for (size_t i = 0; i < ids.size(); ++i)
        EXPECT_EQ(X.row(ids[i]), T.row(i));
}

TEST(LeastSquaresEditing, precompute_then_many_solves_equals_one_shot) {
    const Mesh mesh = torus(30, 12);
    const std::vector<int> ids{0, 100, 200};
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, ids, {}, data);
    for (int k = 0; k < 3; ++k) {
        const MatrixXd T = targets_moved(mesh, ids, Vector3d(0.1 * k, 0.05, -0.2 * k));
        const MatrixXd once = least_squares_editing(mesh, ids, T);
        EXPECT_LT((least_squares_editing_solve(data, T) - once).norm(), 1e-12 * once.norm());
    }
}

TEST(LeastSquaresEditing, cholmod_and_simplicial_llt_agree) {
    const Mesh mesh = icosphere(4);
    const std::vector<int> ids{0, 1000, 2000};
    const MatrixXd T = targets_moved(mesh, ids, Vector3d(0.3, 0.1, 0));
    EditingOptions a, b;
    a.backend = SolverBackend::Cholmod;
    b.backend = SolverBackend::SimplicialLLT;
    const MatrixXd Xa = least_squares_editing(mesh, ids, T, a);
    const MatrixXd Xb = least_squares_editing(mesh, ids, T, b);
    EXPECT_LT((Xa - Xb).norm() / Xa.norm(), 1e-10);
}

TEST(LeastSquaresEditing, isolated_vertices_stay_where_they_are) {
    const Mesh sphere = icosphere(2);
    MatrixXd V(sphere.num_vertices() + 1, 3);
    V << sphere.positions(), Eigen::RowVector3d(5, 5, 5);
    const Mesh mesh(V, sphere.faces());
    const MatrixXd T = mesh.positions().row(0) + Eigen::RowVector3d(1, 0, 0);
    const MatrixXd X = least_squares_editing(mesh, {0}, T);
    EXPECT_EQ(X.row(sphere.num_vertices()), Eigen::RowVector3d(5, 5, 5));
    EXPECT_NEAR(X(1, 0), V(1, 0) + 1.0, 1e-9);
}

TEST(LeastSquaresEditing, rejects_bad_anchor_sets_with_clear_messages) {
    const Mesh mesh = icosphere(1);
    LeastSquaresEditingData data;
    auto message = [&](const std::vector<int>& ids, double w = 1.0) -> std::string {
        EditingOptions options;
        options.anchor_weight = w;
        try {
            least_squares_editing_precompute(mesh, ids, options, data);
        } catch (const InvalidInputException& e) {
            return e.what();
        }
        return "no error";
    };
    EXPECT_NE(message({0, 42}).find("vertex id 42 is out of range"), std::string::npos);
    EXPECT_NE(message({3, 3}).find("vertex 3 is anchored twice"), std::string::npos);
    EXPECT_NE(message({}).find("at least one anchor"), std::string::npos);
    EXPECT_NE(message({0}, -1).find("anchor weight"), std::string::npos);
    EXPECT_THROW(least_squares_editing_solve(data, MatrixXd::Zero(2, 3)), Exception);
}

TEST(LeastSquaresEditing, needs_an_anchor_in_every_component) {
    const Mesh a = icosphere(1), b = cube(2);
    MatrixXd V(a.num_vertices() + b.num_vertices(), 3);
    V << a.positions(), b.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(a.num_faces() + b.num_faces(), 3);
    F << a.faces(), b.faces().array() + a.num_vertices();
    const Mesh two(V, F);
    try {
        least_squares_editing(two, {0}, a.positions().row(0));
        FAIL() << "a component without an anchor was accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("component 1"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("has no anchor"), std::string::npos) << e.what();
    }
    MatrixXd T(2, 3);
    T << V.row(0), V.row(a.num_vertices());
    const MatrixXd X = least_squares_editing(two, {0, a.num_vertices()}, T);
    EXPECT_LT((X - V).norm(), 1e-9);
}

TEST(HardEditing, anchors_are_exact_and_one_anchor_reconstructs) {
    const Mesh mesh = icosphere(3);
    const std::vector<int> ids{0, 50, 300};
    const MatrixXd T = targets_moved(mesh, ids, Vector3d(0.4, 0, 0));
    HardEditingData data;
    hard_editing_precompute(mesh, ids, {}, data);
    const MatrixXd X = hard_editing_solve(data, T);
    for (size_t i = 0; i < ids.size(); ++i)
        EXPECT_EQ(X.row(ids[i]), T.row(i));
    // The soft solution converges to the hard one as the anchor weight grows.
    EditingOptions heavy;
    heavy.anchor_weight = 1e4;
    heavy.restore_anchors = false;
    EXPECT_LT((least_squares_editing(mesh, ids, T, heavy) - X).norm() / X.norm(), 1e-5);

    hard_editing_precompute(mesh, {9}, {}, data);
    const MatrixXd one = hard_editing_solve(data, mesh.positions().row(9).array() + 1.0);
    EXPECT_LT((one - (mesh.positions().array() + 1.0).matrix()).cwiseAbs().maxCoeff(),
              1e-9 * mesh.bounding_box_diagonal());
}

TEST(LeastSquaresEditing, reconstructs_homer_from_libcgal_demo_translated) {
    const Mesh homer = read_mesh(test::cgal_mesh_path("homer.off"));
    const Vector3d shift(1, 2, 3);
    const MatrixXd T = homer.positions().row(0) + shift.transpose();
    const MatrixXd X = least_squares_editing(homer, {0}, T);
    const MatrixXd expected = homer.positions().rowwise() + shift.transpose();
    // One anchor leaves LᵀL + eeᵀ badly conditioned, so the error is rounding times that
    // condition and depends on the fill-reducing ordering: 1.2e-9 of the diagonal with AMD,
    // just under 1e-9 with METIS. A wrong solve is off by the shift itself.
    EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 5e-9 * homer.bounding_box_diagonal());
}
