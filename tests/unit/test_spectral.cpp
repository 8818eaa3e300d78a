#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/geometry/operators/spectral.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// Two meshes side by side in one Mesh (a second connected component), plus `extra` isolated
// vertices at the end.
Mesh concatenate(const Mesh& a, const Mesh& b, const Vector3d& offset, int extra = 0) {
    MatrixXd V(a.num_vertices() + b.num_vertices() + extra, 3);
    MatrixXi F(a.num_faces() + b.num_faces(), 3);
    V.topRows(a.num_vertices()) = a.positions();
    V.middleRows(a.num_vertices(), b.num_vertices()) = b.positions().rowwise() + offset.transpose();
    for (int i = 0; i < extra; ++i)
        V.row(a.num_vertices() + b.num_vertices() + i) = Eigen::RowVector3d(5.0 + i, -3.0, 2.0);
    F.topRows(a.num_faces()) = a.faces();
    F.bottomRows(b.num_faces()) = b.faces().array() + a.num_vertices();
    return Mesh(V, F);
}

// Reference eigenpairs from Eigen's dense generalized solver on the pencil (L, M) (or (L, I)):
// shares nothing with laplacian_eigenpairs but the operators.
struct Reference {
    VectorXd values;
    MatrixXd vectors;
    MatrixXd M;
};

Reference dense_reference(const Mesh& mesh, const SpectralOptions& options) {
    const MatrixXd L = MatrixXd(symmetric_laplacian(mesh, options.weights));
    Reference ref;
    ref.M = options.generalized ? MatrixXd(mass_matrix(mesh, options.mass))
                                : MatrixXd::Identity(L.rows(), L.cols());
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(L, ref.M);
    EXPECT_EQ(solver.info(), Eigen::Success);
    ref.values = solver.eigenvalues();
    ref.vectors = solver.eigenvectors();
    return ref;
}

// ‖L Φ − M Φ Λ‖ column by column, largest.
double max_residual(const Mesh& mesh, const SpectralOptions& options, const SpectralResult& r) {
    const SparseMatrix L = symmetric_laplacian(mesh, options.weights);
    const MatrixXd R = L * r.vectors - r.mass.asDiagonal() * r.vectors * r.values.asDiagonal();
    return R.colwise().norm().maxCoeff();
}

// Groups of (numerically) equal eigenvalues of the reference, as [begin, end) ranges that end
// strictly before `count` ends (a cluster cut by `count` has no well-defined subspace).
std::vector<std::pair<int, int>> clusters(const VectorXd& values, int count) {
    std::vector<std::pair<int, int>> out;
    const int n = static_cast<int>(values.size());
    int begin = 0;
    for (int k = 1; k <= n && begin < count; ++k) {
        const bool split =
            k == n || values(k) - values(k - 1) > 1e-6 * std::max(1.0, std::abs(values(k)));
        if (!split)
            continue;
        if (k <= count)
            out.emplace_back(begin, k);
        begin = k;
    }
    return out;
}

// M-orthogonal projector onto the span of columns [b, e) of Φ: Φ_c Φ_cᵀ M.
MatrixXd projector(const MatrixXd& Phi, const MatrixXd& M, int b, int e) {
    const MatrixXd P = Phi.middleCols(b, e - b);
    return P * P.transpose() * M;
}

}  // namespace

TEST(Spectral, unit_sphere_generalized_eigenvalues_are_l_times_l_plus_1) {
    const Mesh mesh = icosphere(4);  // 2562 vertices: Auto picks Lanczos
    SpectralOptions options;
    options.count = 16;
    options.generalized = true;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    EXPECT_EQ(r.method, SpectralMethod::Lanczos);
    ASSERT_EQ(r.values.size(), 16);
    ASSERT_EQ(r.vectors.rows(), mesh.num_vertices());
    ASSERT_EQ(r.vectors.cols(), 16);

    // Multiplicities 1, 3, 5, 7 of l = 0..3, eigenvalue l(l+1).
    int k = 0;
    for (int l = 0; l <= 3; ++l) {
        const double exact = l * (l + 1.0);
        double worst = 0.0;
        for (int j = 0; j < 2 * l + 1; ++j, ++k) {
            if (l == 0) {
                EXPECT_NEAR(r.values(k), 0.0, 1e-10);
                continue;
            }
            const double rel = std::abs(r.values(k) - exact) / exact;
            worst = std::max(worst, rel);
            EXPECT_LT(rel, 0.02) << "eigenvalue " << k << " = " << r.values(k) << ", l = " << l;
        }
        std::cout << "[ measured ] icosphere(4) l = " << l << ": worst relative error " << worst
                  << "\n";
    }
    // Eigenvectors M-orthonormal, the first constant.
    const MatrixXd G = r.vectors.transpose() * r.mass.asDiagonal() * r.vectors;
    EXPECT_LT((G - MatrixXd::Identity(16, 16)).cwiseAbs().maxCoeff(), 1e-8);
    const VectorXd first = r.vectors.col(0);
    EXPECT_LT((first.array() - first.mean()).abs().maxCoeff(), 1e-8 * std::abs(first.mean()));
    // M-normalized constant: 1/sqrt(area), area → 4π.
    EXPECT_NEAR(first.mean(), 1.0 / std::sqrt(r.mass.sum()), 1e-10);
    EXPECT_NEAR(r.mass.sum(), 4.0 * M_PI, 0.01 * 4.0 * M_PI);
    // The mass is the mesh's mixed Voronoi area (no isolated vertices here).
    EXPECT_LT((r.mass - vertex_areas(mesh)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Spectral, sphere_eigenvalues_converge_under_refinement) {
    // The error of l(l+1) shrinks as the sphere is refined: a discretization, not a fit.
    SpectralOptions options;
    options.count = 16;
    options.generalized = true;
    double previous = 1e300;
    for (const int s : {2, 3, 4}) {
        const SpectralResult r = laplacian_eigenpairs(icosphere(s), options);
        double worst = 0.0;
        int k = 1;
        for (int l = 1; l <= 3; ++l) {
            for (int j = 0; j < 2 * l + 1; ++j, ++k)
                worst = std::max(worst, std::abs(r.values(k) / (l * (l + 1.0)) - 1.0));
        }
        std::cout << "[ measured ] icosphere(" << s << "): worst relative error l <= 3 " << worst
                  << "\n";
        EXPECT_LT(worst, previous);
        previous = worst;
    }
}

TEST(Spectral, lanczos_agrees_with_a_dense_generalized_solver) {
    const Mesh mesh = torus(24, 12);  // 288 vertices, degenerate pairs from the symmetry
    for (const bool generalized : {false, true}) {
        for (const Weights w : {Weights::Cotangent, Weights::Uniform}) {
            SpectralOptions options;
            options.count = 30;
            options.generalized = generalized;
            options.weights.weights = w;
            const Reference ref = dense_reference(mesh, options);
            for (const SpectralMethod method : {SpectralMethod::Lanczos, SpectralMethod::Dense}) {
                options.method = method;
                const SpectralResult r = laplacian_eigenpairs(mesh, options);
                const std::string what = std::string(to_string(method)) + " " + to_string(w) +
                                         (generalized ? " generalized" : " standard");
                EXPECT_EQ(r.method, method) << what;
                ASSERT_EQ(r.values.size(), 30) << what;
                for (int k = 0; k < 30; ++k) {
                    EXPECT_NEAR(r.values(k), ref.values(k), 1e-8 * std::max(1.0, ref.values(k)))
                        << what << " eigenvalue " << k;
                }
                // Eigenvectors up to sign and rotation inside degenerate eigenspaces: the
                // projectors onto each eigenspace agree.
                const auto groups = clusters(ref.values, 30);
                ASSERT_GE(groups.size(), 6u) << what;
                for (const auto& [b, e] : groups) {
                    const double d =
                        (projector(r.vectors, ref.M, b, e) - projector(ref.vectors, ref.M, b, e))
                            .cwiseAbs()
                            .maxCoeff();
                    EXPECT_LT(d, 1e-7) << what << " eigenspace [" << b << ", " << e << ")";
                }
                EXPECT_LT(max_residual(mesh, options, r), 1e-8) << what;
            }
        }
    }
}

TEST(Spectral, standard_problem_residuals_are_small_and_vectors_orthonormal) {
    const Mesh mesh = icosphere(3);
    SpectralOptions options;
    options.count = 50;
    options.method = SpectralMethod::Lanczos;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    const SparseMatrix L = symmetric_laplacian(mesh);
    const double scale = MatrixXd(L).norm();
    for (int k = 0; k < 50; ++k) {
        const double res = (L * r.vectors.col(k) - r.values(k) * r.vectors.col(k)).norm();
        EXPECT_LT(res, 1e-9 * scale) << "eigenpair " << k;
    }
    EXPECT_LT(
        (r.vectors.transpose() * r.vectors - MatrixXd::Identity(50, 50)).cwiseAbs().maxCoeff(),
        1e-10);
    EXPECT_TRUE((r.mass.array() == 1.0).all());
    EXPECT_NEAR(r.values(0), 0.0, 1e-10);
    for (int k = 1; k < 50; ++k)
        EXPECT_GE(r.values(k), r.values(k - 1)) << "ascending at " << k;
    // L·1 = 0: the first eigenvector is ±1/sqrt(#V), made positive.
    EXPECT_LT((r.vectors.col(0).array() - 1.0 / std::sqrt(mesh.num_vertices())).abs().maxCoeff(),
              1e-8);
    EXPECT_GT(r.operations, 0);
}

TEST(Spectral, one_zero_eigenvalue_per_component) {
    const Mesh two = concatenate(icosphere(2), torus(20, 10), Vector3d(4.0, 0.0, 0.0));
    ASSERT_EQ(two.topology().num_components, 2);
    const Mesh three = concatenate(icosphere(2), torus(20, 10), Vector3d(4.0, 0.0, 0.0), 1);
    ASSERT_EQ(three.topology().num_components, 3);
    for (const bool generalized : {false, true}) {
        for (const SpectralMethod method : {SpectralMethod::Lanczos, SpectralMethod::Dense}) {
            for (const Mesh* mesh : {&two, &three}) {
                const int zeros = mesh->topology().num_components;
                SpectralOptions options;
                options.count = 8;
                options.generalized = generalized;
                options.method = method;
                const SpectralResult r = laplacian_eigenpairs(*mesh, options);
                const std::string what = std::string(to_string(method)) +
                                         (generalized ? " generalized " : " standard ") +
                                         std::to_string(zeros) + " components";
                for (int k = 0; k < zeros; ++k)
                    EXPECT_NEAR(r.values(k), 0.0, 1e-10) << what << " eigenvalue " << k;
                EXPECT_GT(r.values(zeros), 1e-3) << what;
                // The kernel is spanned by the component indicators: each indicator is
                // reproduced by its M-projection onto the first `zeros` eigenvectors.
                const auto& component = mesh->topology().component;
                for (int c = 0; c < zeros; ++c) {
                    VectorXd indicator = VectorXd::Zero(mesh->num_vertices());
                    for (int v = 0; v < mesh->num_vertices(); ++v)
                        indicator(v) = component[v] == c ? 1.0 : 0.0;
                    const MatrixXd K = r.vectors.leftCols(zeros);
                    const VectorXd p = K * (K.transpose() * r.mass.asDiagonal() * indicator);
                    EXPECT_LT((p - indicator).cwiseAbs().maxCoeff(), 1e-8)
                        << what << " component " << c;
                }
                EXPECT_LT(max_residual(*mesh, options, r), 1e-8) << what;
            }
        }
    }
}

TEST(Spectral, isolated_vertex_gets_the_mean_mass_and_is_reconstructed) {
    const Mesh mesh = concatenate(icosphere(2), torus(16, 8), Vector3d(4.0, 0.0, 0.0), 1);
    const int iso = mesh.num_vertices() - 1;
    ASSERT_EQ(mesh.topology().isolated_vertices, std::vector<int>{iso});
    SpectralOptions options;
    options.generalized = true;
    options.count = -1;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    const VectorXd areas = vertex_areas(mesh);
    EXPECT_NEAR(r.mass(iso), areas.head(iso).mean(), 1e-14);
    EXPECT_LT((r.mass.head(iso) - areas.head(iso)).cwiseAbs().maxCoeff(), 1e-15);
    const MatrixXd X = spectral_reconstruction(mesh.positions(), r, 3);  // the three kernels
    EXPECT_LT((X.row(iso) - mesh.positions().row(iso)).norm(), 1e-9);
}

TEST(Spectral, reconstruction_with_all_eigenvectors_is_the_mesh) {
    const Mesh meshes[] = {torus(20, 10), icosphere(2), bar(8)};
    for (const Mesh& mesh : meshes) {
        for (const bool generalized : {false, true}) {
            SpectralOptions options;
            options.generalized = generalized;
            const MatrixXd X = spectral_reconstruction(mesh, -1, options);
            EXPECT_LT((X - mesh.positions()).cwiseAbs().maxCoeff(),
                      1e-9 * mesh.bounding_box_diagonal())
                << mesh.num_vertices() << " vertices, generalized " << generalized;
        }
    }
}

TEST(Spectral, reconstruction_error_does_not_increase_with_K_on_a_sphere) {
    const Mesh mesh = icosphere(3);
    SpectralOptions options;
    options.generalized = true;
    options.count = 100;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    const MatrixXd& V = mesh.positions();
    const VectorXd errors = spectral_reconstruction_errors(V, r);
    ASSERT_EQ(errors.size(), 100);
    double previous = 1e300;
    for (int K = 1; K <= 100; ++K) {
        // Measured here from the reconstructed positions, not from the coefficients.
        const MatrixXd X = spectral_reconstruction(V, r, K);
        const double e =
            std::sqrt((r.mass.asDiagonal() * (X - V).rowwise().squaredNorm()).sum() / r.mass.sum());
        EXPECT_NEAR(errors(K - 1), e, 1e-12) << "K = " << K;
        EXPECT_LE(e, previous + 1e-13) << "K = " << K;
        previous = e;
    }
    // K = 1 keeps the (area-weighted) centroid ≈ origin: every vertex is at distance ~1.
    EXPECT_NEAR(errors(0), 1.0, 1e-3);
    // x, y, z on the unit sphere are l = 1 harmonics: 1 + 3 eigenvectors nearly rebuild it.
    EXPECT_LT(errors(3), 0.02);
    std::cout << "[ measured ] icosphere(3) reconstruction RMS error K = 1, 4, 16, 100: "
              << errors(0) << " " << errors(3) << " " << errors(15) << " " << errors(99) << "\n";
}

TEST(Spectral, low_pass_filter_on_a_real_mesh_keeps_the_shape_and_drops_noise) {
    const Mesh mesh = read_mesh(test::cgal_mesh_path("homer.off"));
    const int n = mesh.num_vertices();
    constexpr int K = 60;
    SpectralOptions options;
    options.generalized = true;
    options.count = K;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    EXPECT_EQ(r.method, SpectralMethod::Lanczos);
    EXPECT_NEAR(r.values(0), 0.0, 1e-10 * r.values(K - 1));
    EXPECT_GT(r.values(1), 1e-6 * r.values(K - 1));  // homer is one component
    EXPECT_LT(max_residual(mesh, options, r), 1e-8 * std::max(1.0, r.values(K - 1)));
    const MatrixXd G = r.vectors.transpose() * r.mass.asDiagonal() * r.vectors;
    EXPECT_LT((G - MatrixXd::Identity(K, K)).cwiseAbs().maxCoeff(), 1e-8);

    // White noise of M-norm ‖N‖ (N = M^{-1/2}Z, Z standard normal) keeps a fraction
    // sqrt(K / #V) of its norm through an M-orthogonal projection onto K dimensions (χ² with 3K
    // degrees of freedom: ±5% at K = 60).
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    MatrixXd Z(n, 3);
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            Z(i, c) = normal(rng);
    const MatrixXd N = r.mass.cwiseSqrt().cwiseInverse().asDiagonal() * Z;
    auto m_norm = [&](const MatrixXd& X) {
        return std::sqrt((r.mass.asDiagonal() * X.rowwise().squaredNorm()).sum());
    };
    const double kept = m_norm(spectral_reconstruction(N, r, K)) / m_norm(N);
    const double expected = std::sqrt(static_cast<double>(K) / n);
    EXPECT_NEAR(kept, expected, 0.25 * expected);

    // The shape itself survives: the K = 60 version is within 2% of the diagonal (RMS), and its
    // Dirichlet energy tr(XᵀLX) is below the mesh's (Σ_{k<K} λ_k|c_k|² ≤ Σ_k λ_k|c_k|²).
    const MatrixXd X = spectral_reconstruction(mesh.positions(), r, K);
    const VectorXd errors = spectral_reconstruction_errors(mesh.positions(), r);
    EXPECT_LT(errors(K - 1), 0.02 * mesh.bounding_box_diagonal());
    EXPECT_LT(errors(K - 1), 0.2 * errors(0));
    const SparseMatrix L = symmetric_laplacian(mesh);
    const double energy_mesh = (mesh.positions().transpose() * (L * mesh.positions())).trace();
    const double energy_filtered = (X.transpose() * (L * X)).trace();
    EXPECT_LE(energy_filtered, energy_mesh);
    std::cout << "[ measured ] homer.off (" << n << " vertices): lambda_1 " << r.values(1)
              << ", noise kept " << kept << " (expected " << expected << "), RMS error K = 60 / "
              << "diagonal " << errors(K - 1) / mesh.bounding_box_diagonal() << ", energy ratio "
              << energy_filtered / energy_mesh << "\n";
}

TEST(Spectral, write_spectrum_writes_the_seed_files) {
    const Mesh mesh = icosphere(1);
    SpectralOptions options;
    options.count = 5;
    const SpectralResult r = laplacian_eigenpairs(mesh, options);
    const std::string name = test::temp_dir() + "/sphere";
    write_spectrum(name, r);
    const VectorXd values = read_vertex_function(name + "values.txt", 5);
    EXPECT_LT((values - r.values).cwiseAbs().maxCoeff(), 1e-15);
    std::ifstream in(name + "vectors.txt");
    ASSERT_TRUE(in);
    int rows = 0;
    for (std::string line; std::getline(in, line); ++rows) {
        std::istringstream words(line);
        std::vector<double> row;
        for (double x; words >> x;)
            row.push_back(x);
        ASSERT_EQ(row.size(), 5u) << "line " << rows + 1;
        for (int k = 0; k < 5; ++k)
            EXPECT_NEAR(row[k], r.vectors(rows, k), 1e-15) << "line " << rows + 1;
    }
    EXPECT_EQ(rows, mesh.num_vertices());
}

TEST(Spectral, convergence_failure_is_a_solver_exception) {
    SpectralOptions options;
    options.count = 80;
    options.method = SpectralMethod::Lanczos;
    options.max_iterations = 1;
    options.tolerance = 1e-15;
    try {
        laplacian_eigenpairs(icosphere(4), options);
        FAIL() << "expected SolverException";
    } catch (const SolverException& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("laplacian_eigenpairs"), std::string::npos) << what;
        EXPECT_NE(what.find("did not converge"), std::string::npos) << what;
    }
}

TEST(Spectral, auto_uses_dense_for_all_or_most_pairs_and_small_meshes) {
    const Mesh mesh = icosphere(3);  // 642 vertices
    SpectralOptions options;
    options.count = 100;
    EXPECT_EQ(laplacian_eigenpairs(mesh, options).method, SpectralMethod::Lanczos);
    options.count = 322;  // more than half
    const SpectralResult most = laplacian_eigenpairs(mesh, options);
    EXPECT_EQ(most.method, SpectralMethod::Dense);
    EXPECT_EQ(most.passes, 0);
    options.count = -1;
    const SpectralResult all = laplacian_eigenpairs(mesh, options);
    EXPECT_EQ(all.method, SpectralMethod::Dense);
    ASSERT_EQ(all.values.size(), 642);
    EXPECT_LT((all.values.head(322) - most.values).cwiseAbs().maxCoeff(), 1e-10);
    options.count = 5;
    EXPECT_EQ(laplacian_eigenpairs(icosphere(2), options).method, SpectralMethod::Dense);
}

TEST(Spectral, bad_input_is_rejected) {
    const Mesh mesh = icosphere(1);  // 42 vertices
    auto eig = [&](int count, SpectralMethod method = SpectralMethod::Auto) {
        SpectralOptions options;
        options.count = count;
        options.method = method;
        return laplacian_eigenpairs(mesh, options);
    };
    EXPECT_THROW(eig(0), InvalidInputException);
    EXPECT_THROW(eig(-2), InvalidInputException);
    EXPECT_THROW(eig(43), InvalidInputException);
    EXPECT_THROW(eig(42, SpectralMethod::Lanczos), InvalidInputException);
    EXPECT_EQ(eig(42).values.size(), 42);
    EXPECT_EQ(eig(-1).values.size(), 42);
    EXPECT_EQ(eig(41, SpectralMethod::Lanczos).values.size(), 41);
    try {
        eig(43);
        FAIL();
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("laplacian_eigenpairs"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("43"), std::string::npos) << e.what();
    }
    EXPECT_THROW(laplacian_eigenpairs(Mesh()), InvalidInputException);
    EXPECT_THROW(laplacian_eigenpairs(Mesh(MatrixXd::Zero(4, 3), MatrixXi(0, 3))),
                 InvalidInputException);
    SpectralOptions big;
    big.count = -1;
    big.max_dense_vertices = 40;
    EXPECT_THROW(laplacian_eigenpairs(mesh, big), InvalidInputException);
    SpectralOptions bad_tol;
    bad_tol.count = 4;
    bad_tol.tolerance = 0.0;
    EXPECT_THROW(laplacian_eigenpairs(mesh, bad_tol), InvalidInputException);

    const SpectralResult r = eig(10);
    EXPECT_THROW(spectral_reconstruction(mesh.positions(), r, 0), InvalidInputException);
    EXPECT_THROW(spectral_reconstruction(mesh.positions(), r, 11), InvalidInputException);
    EXPECT_THROW(spectral_reconstruction(MatrixXd::Zero(41, 3), r, 5), InvalidInputException);
    EXPECT_THROW(spectral_coefficients(MatrixXd::Zero(41, 3), r), InvalidInputException);
    EXPECT_THROW(spectral_reconstruction_errors(MatrixXd::Zero(43, 3), r), InvalidInputException);
    EXPECT_THROW(spectral_reconstruction(mesh, 0), InvalidInputException);
}
