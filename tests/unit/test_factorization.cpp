#include <string>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/linalg/factorization_sweep.h"
#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/spd_systems.h"

using namespace lapedit;
using lapedit::test::editing_normal_matrix;
using lapedit::test::graph_laplacian;
using lapedit::test::spread_ids;

namespace {

const SolverBackend backends[] = {SolverBackend::Cholmod, SolverBackend::SimplicialLLT};
const SolveKernel kernels[] = {SolveKernel::Auto, SolveKernel::Serial, SolveKernel::Parallel,
                               SolveKernel::Backend};

double relative(const MatrixXd& a, const MatrixXd& b) {
    return (a - b).norm() / b.norm();
}

MatrixXd random_matrix(int rows, int cols, unsigned seed) {
    std::srand(seed);
    return MatrixXd::Random(rows, cols);
}

// 10,242 vertices: the two systems the editor factors, at the small end of its sizes.
struct System {
    const char* name;
    SparseMatrix A;
};
const std::vector<System>& systems() {
    static const std::vector<System> s = [] {
        const Mesh m = icosphere(5);
        return std::vector<System>{
            {"shifted graph laplacian", graph_laplacian(m, 1e-2)},
            {"editing normal matrix",
             editing_normal_matrix(m, spread_ids(m.num_vertices(), 8), 1.0)},
        };
    }();
    return s;
}

template <class F>
void expect_message(F&& f, const std::string& part) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one saying '" << part << "'";
    } catch (const Exception& e) {
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(Factorization, every_backend_and_kernel_solves_with_a_small_residual) {
    for (const System& s : systems()) {
        for (SolverBackend backend : backends) {
            Factorization f(backend);
            f.compute(s.A);
            ASSERT_TRUE(f.ready());
            EXPECT_EQ(f.rows(), s.A.rows());
            EXPECT_GT(f.factor_nonzeros(), s.A.nonZeros() / 2);
            for (int k : {1, 3, 7}) {
                const MatrixXd B = random_matrix(static_cast<int>(s.A.rows()), k, 17u + k);
                for (SolveKernel kernel : kernels) {
                    SCOPED_TRACE(std::string(s.name) + " " + to_string(backend) + " " +
                                 to_string(kernel) + " k=" + std::to_string(k));
                    const MatrixXd X = f.solve(B, kernel);
                    ASSERT_EQ(X.rows(), B.rows());
                    ASSERT_EQ(X.cols(), k);
                    EXPECT_LT((s.A * X - B).norm() / B.norm(), 1e-10);
                }
            }
        }
    }
}

TEST(Factorization, cholmod_and_simplicial_llt_agree) {
    for (const System& s : systems()) {
        SCOPED_TRACE(s.name);
        Factorization a(SolverBackend::Cholmod), b(SolverBackend::SimplicialLLT);
        a.compute(s.A);
        b.compute(s.A);
        const MatrixXd B = random_matrix(static_cast<int>(s.A.rows()), 3, 5);
        EXPECT_LT(relative(a.solve(B), b.solve(B)), 1e-10);
    }
}

TEST(Factorization, own_sweep_equals_the_backend_solve) {
    // Same factor, different summation order (the sweep renumbers columns, the backward
    // sweep runs down each column): agreement to rounding times the condition number.
    for (const System& s : systems()) {
        for (SolverBackend backend : backends) {
            SCOPED_TRACE(std::string(s.name) + " " + to_string(backend));
            Factorization f(backend);
            f.compute(s.A);
            const MatrixXd B = random_matrix(static_cast<int>(s.A.rows()), 3, 9);
            const MatrixXd stock = f.solve(B, SolveKernel::Backend);
            EXPECT_LT(relative(f.solve(B, SolveKernel::Serial), stock), 1e-12);
            // Column by column equals all columns at once (up to rounding).
            EXPECT_LT(relative(f.solve(B.col(1), SolveKernel::Serial), stock.col(1)), 1e-12);
        }
    }
}

TEST(Factorization, parallel_sweep_is_bitwise_the_serial_sweep) {
    // Every row receives its updates in the same order on one or two threads, so the floating
    // point operations are identical: equality, not a tolerance.
    for (const System& s : systems()) {
        for (SolverBackend backend : backends) {
            SCOPED_TRACE(std::string(s.name) + " " + to_string(backend));
            Factorization f(backend);
            f.compute(s.A);
            for (int k : {1, 2, 3, 4, 5}) {
                const MatrixXd B = random_matrix(static_cast<int>(s.A.rows()), k, 3u + k);
                const MatrixXd serial = f.solve(B, SolveKernel::Serial);
                const MatrixXd parallel = f.solve(B, SolveKernel::Parallel);
                EXPECT_TRUE(serial == parallel)
                    << "k=" << k << " max difference " << (serial - parallel).cwiseAbs().maxCoeff();
            }
        }
    }
}

TEST(Factorization, sweep_partition_splits_the_tree_into_two_large_parts) {
    // The parallel sweep is only worth having if both threads get real work.
    const SparseMatrix& A = systems()[1].A;
    Eigen::SimplicialLLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>> llt(A);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const SparseMatrix& L = llt.matrixL().nestedExpression();
    const VectorXd d = A.diagonal();
    detail::SweepFactor sweep;
    sweep.build(detail::SweepFactor::csc_columns(static_cast<int>(A.rows()), L.outerIndexPtr(),
                                                 nullptr, L.innerIndexPtr(), L.valuePtr()),
                llt.permutationPinv().indices().data(), false, d.data());
    EXPECT_EQ(sweep.part1() + sweep.part2() + sweep.top(), A.rows());
    EXPECT_GT(sweep.part1(), A.rows() / 4);
    EXPECT_GT(sweep.part2(), A.rows() / 4);
    EXPECT_LT(sweep.top(), A.rows() / 10);
    EXPECT_TRUE(sweep.independent());
    const MatrixXd B = random_matrix(static_cast<int>(A.rows()), 3, 1);
    EXPECT_LT(relative(sweep.solve(B, true), llt.solve(B)), 1e-12);

    // The same for the factors the backends hand to the sweep (CHOLMOD's supernodal one).
    for (const System& s : systems()) {
        for (SolverBackend backend : backends) {
            SCOPED_TRACE(std::string(s.name) + " " + to_string(backend));
            Factorization f(backend);
            f.compute(s.A);
            const auto [part1, part2, top] = f.sweep_partition();
            EXPECT_EQ(part1 + part2 + top, s.A.rows());
            EXPECT_GT(part1, s.A.rows() / 4);
            EXPECT_GT(part2, s.A.rows() / 4);
            EXPECT_LT(top, s.A.rows() / 10);
        }
    }
}

TEST(Factorization, refactor_uses_the_new_values_of_the_same_pattern) {
    const SparseMatrix A1 = systems()[1].A;
    SparseMatrix A2 = A1 * 2.0;
    for (int j = 0; j < A2.outerSize(); ++j)
        A2.coeffRef(j, j) += 0.5 + (j % 7) * 0.1;
    const MatrixXd B = random_matrix(static_cast<int>(A1.rows()), 3, 2);
    for (SolverBackend backend : backends) {
        SCOPED_TRACE(to_string(backend));
        Factorization f(backend);
        f.compute(A1);
        const MatrixXd X1 = f.solve(B);
        f.refactor(A2);
        ASSERT_TRUE(f.ready());
        const MatrixXd X2 = f.solve(B);
        EXPECT_LT((A2 * X2 - B).norm() / B.norm(), 1e-10);
        EXPECT_GT(relative(X2, X1), 1e-3);  // really the new matrix
        Factorization fresh(backend);
        fresh.compute(A2);
        EXPECT_LT(relative(X2, fresh.solve(B)), 1e-12);
    }
}

TEST(Factorization, refactor_rejects_another_pattern_or_size_and_needs_an_analysis) {
    const SparseMatrix& A = systems()[0].A;
    for (SolverBackend backend : backends) {
        SCOPED_TRACE(to_string(backend));
        Factorization f(backend);
        expect_message([&] { f.refactor(A); }, "Factorization::refactor: no symbolic analysis");
        f.compute(A);
        const SparseMatrix other = graph_laplacian(icosphere(4), 1.0);
        expect_message([&] { f.refactor(other); }, "analysis is for");
        EXPECT_FALSE(f.ready());
        f.compute(A);
        SparseMatrix more = A;
        more.coeffRef(0, static_cast<int>(A.rows()) - 1) = 1e-3;
        more.coeffRef(static_cast<int>(A.rows()) - 1, 0) = 1e-3;
        more.makeCompressed();
        expect_message([&] { f.refactor(more); }, "sparsity pattern differs");
        EXPECT_FALSE(f.ready());
        EXPECT_THROW(f.solve(MatrixXd::Ones(A.rows(), 1)), SolverException);
    }
}

TEST(Factorization, not_positive_definite_throws_and_leaves_it_not_ready) {
    const Mesh m = icosphere(3);
    const SparseMatrix good = graph_laplacian(m, 1.0);
    const SparseMatrix singular = graph_laplacian(m);  // constants in the kernel
    SparseMatrix negative = good;
    negative.coeffRef(5, 5) = -1.0;
    SparseMatrix indefinite = good;  // positive diagonal, negative eigenvalue
    indefinite.coeffRef(5, 5) = 0.1;
    for (SolverBackend backend : backends) {
        SCOPED_TRACE(to_string(backend));
        for (const SparseMatrix* bad :
             std::vector<const SparseMatrix*>{&singular, &negative, &indefinite}) {
            Factorization f(backend);
            f.compute(good);
            ASSERT_TRUE(f.ready());
            expect_message([&] { f.compute(*bad); },
                           "Factorization::compute: matrix is not positive definite");
            EXPECT_FALSE(f.ready());
            EXPECT_THROW(f.solve(MatrixXd::Ones(good.rows(), 3)), SolverException);
            // The analysis survives a numeric failure: refactor with good values works.
            f.refactor(good);
            EXPECT_TRUE(f.ready());
            expect_message([&] { f.refactor(*bad); }, "Factorization::refactor: matrix is not");
            EXPECT_FALSE(f.ready());
        }
        Factorization g(backend);
        expect_message([&] { g.compute(negative); }, "A(5, 5) = -1");
    }
}

TEST(Factorization, singular_matrix_whose_last_pivot_rounds_positive_is_rejected) {
    // A weighted graph Laplacian is singular, but rounding leaves its last pivot at about
    // ±1e-16 of its diagonal; LLᵀ codes accept the positive ones. Several weightings, so that
    // some end positive.
    const Mesh m = icosphere(3);
    for (unsigned seed = 1; seed <= 8; ++seed) {
        std::srand(seed);
        const VectorXd w = (VectorXd::Random(m.topology().num_edges()).array() + 1.5).matrix();
        std::vector<Triplet> t;
        for (int e = 0; e < m.topology().num_edges(); ++e) {
            const int a = m.topology().edges(e, 0), b = m.topology().edges(e, 1);
            t.insert(t.end(), {{a, b, -w[e]}, {b, a, -w[e]}, {a, a, w[e]}, {b, b, w[e]}});
        }
        SparseMatrix A(m.num_vertices(), m.num_vertices());
        A.setFromTriplets(t.begin(), t.end());
        for (SolverBackend backend : backends) {
            SCOPED_TRACE(std::string(to_string(backend)) + " seed " + std::to_string(seed));
            Factorization f(backend);
            expect_message([&] { f.compute(A); }, "not positive definite");
            EXPECT_FALSE(f.ready());
        }
    }
}

TEST(Factorization, rejects_bad_input_with_clear_messages) {
    for (SolverBackend backend : backends) {
        SCOPED_TRACE(to_string(backend));
        Factorization f(backend);
        EXPECT_FALSE(f.ready());
        expect_message([&] { f.solve(MatrixXd::Ones(3, 1)); }, "Factorization::solve: nothing");
        expect_message([&] { f.compute(SparseMatrix(3, 4)); }, "matrix is 3 by 4, not square");
        EXPECT_THROW(f.compute(SparseMatrix(3, 4)), SolverException);
        SparseMatrix nan = graph_laplacian(icosphere(1), 1.0);
        nan.coeffRef(2, 3) = std::numeric_limits<double>::quiet_NaN();
        expect_message([&] { f.compute(nan); }, "entry (2, 3) is not finite");
        f.compute(graph_laplacian(icosphere(1), 1.0));
        expect_message([&] { f.solve(MatrixXd::Ones(5, 1)); }, "right-hand side has 5 rows");
        EXPECT_EQ(f.solve(MatrixXd(f.rows(), 0)).cols(), 0);
        // Moving keeps the factorization; the moved-from object is not ready.
        Factorization g = std::move(f);
        EXPECT_TRUE(g.ready());
        EXPECT_FALSE(f.ready());  // NOLINT(bugprone-use-after-move): documented state
    }
}

TEST(Factorization, supernodal_and_simplicial_cholmod_layouts_agree) {
    for (const System& sys : systems()) {
        SCOPED_TRACE(sys.name);
        const MatrixXd B = random_matrix(static_cast<int>(sys.A.rows()), 3, 5);
        Factorization super(SolverBackend::Cholmod, CholmodLayout::Supernodal);
        Factorization simplicial(SolverBackend::Cholmod, CholmodLayout::Simplicial);
        super.compute(sys.A);
        simplicial.compute(sys.A);
        EXPECT_TRUE(super.supernodal());
        EXPECT_FALSE(simplicial.supernodal());
        // The same ordering; the supernodes also store the explicit zeros of their relaxed
        // amalgamation, so at least as many entries. Solves agree with each other and with the
        // system, by the sweeps and by CHOLMOD's own solve.
        EXPECT_GE(super.factor_nonzeros(), simplicial.factor_nonzeros());
        for (SolveKernel kernel : kernels) {
            SCOPED_TRACE(to_string(kernel));
            const MatrixXd x = super.solve(B, kernel);
            EXPECT_LT((sys.A * x - B).norm() / B.norm(), 1e-10);
            EXPECT_LT(relative(x, simplicial.solve(B, kernel)), 1e-9);
        }
        // A rank-1 update works from either layout.
        super.update_diagonal(17, 2.0);
        simplicial.update_diagonal(17, 2.0);
        EXPECT_FALSE(super.supernodal());
        EXPECT_LT(relative(super.solve(B), simplicial.solve(B)), 1e-9);
    }
}

TEST(Factorization, supernodal_factor_is_swept_in_place) {
    // The sweeps read CHOLMOD's supernodal blocks where they are: one numeric copy (8 bytes an
    // entry plus row ids per supernode), not a second 12-byte copy in another layout.
    for (const System& sys : systems()) {
        SCOPED_TRACE(sys.name);
        Factorization f(SolverBackend::Cholmod, CholmodLayout::Supernodal, SweepLayout::InPlace);
        f.compute(sys.A);
        ASSERT_TRUE(f.supernodal());
        ASSERT_TRUE(f.swept_in_place());
        const long long nnz = f.factor_nonzeros();
        const long long n = sys.A.rows();
        EXPECT_LT(f.memory_bytes(), 12 * nnz + 64 * n) << nnz << " entries";
        EXPECT_LT(f.factor_bytes(), 10 * nnz) << nnz << " entries";

        // Two threads on two large subtrees, bitwise the serial sweep, and a column's result
        // does not depend on the columns solved beside it.
        const auto [part1, part2, top] = f.sweep_partition();
        EXPECT_EQ(part1 + part2 + top, n);
        EXPECT_GT(std::min(part1, part2), n / 4);
        const MatrixXd B = random_matrix(static_cast<int>(n), 6, 11);
        const MatrixXd serial = f.solve(B, SolveKernel::Serial);
        EXPECT_TRUE(serial == f.solve(B, SolveKernel::Parallel));
        for (int j : {0, 4, 5}) {
            EXPECT_TRUE(serial.col(j) == f.solve(B.col(j), SolveKernel::Serial)) << j;
        }
        EXPECT_LT((sys.A * serial - B).norm() / B.norm(), 1e-10);

        // The copy solves the same system; by default a factor this small is copied.
        Factorization copy(SolverBackend::Cholmod, CholmodLayout::Supernodal, SweepLayout::Copy);
        copy.compute(sys.A);
        EXPECT_FALSE(copy.swept_in_place());
        EXPECT_GT(copy.memory_bytes(), 12 * nnz);
        EXPECT_LT(relative(copy.solve(B), serial), 1e-10);
        for (SweepLayout layout : {SweepLayout::Auto, SweepLayout::AutoFrames}) {
            Factorization automatic(SolverBackend::Cholmod, CholmodLayout::Supernodal, layout);
            automatic.compute(sys.A);
            EXPECT_FALSE(automatic.swept_in_place()) << to_string(layout);
        }
    }
}

TEST(Factorization, sweep_layout_copies_small_factors_and_sweeps_large_ones_in_place) {
    // 12 bytes an entry: Auto copies up to 128 MB, AutoFrames (ARAP) up to 512 MB.
    const long long mb = 1LL << 20;
    EXPECT_TRUE(sweep_layout_copies(SweepLayout::Auto, 128 * mb / 12));
    EXPECT_FALSE(sweep_layout_copies(SweepLayout::Auto, 128 * mb / 12 + 1));
    EXPECT_TRUE(sweep_layout_copies(SweepLayout::AutoFrames, 13'510'000));  // 104K LS
    EXPECT_TRUE(sweep_layout_copies(SweepLayout::AutoFrames, 512 * mb / 12));
    EXPECT_FALSE(sweep_layout_copies(SweepLayout::AutoFrames, 512 * mb / 12 + 1));
    EXPECT_FALSE(sweep_layout_copies(SweepLayout::InPlace, 1));
    EXPECT_TRUE(sweep_layout_copies(SweepLayout::Copy, 1LL << 40));
}

TEST(Factorization, update_diagonal_equals_a_fresh_factorization) {
    const Mesh m = icosphere(4);
    const int n = m.num_vertices();
    std::vector<int> anchors = spread_ids(n, 6);
    const double w2 = 4.0;
    SparseMatrix A = editing_normal_matrix(m, anchors, 2.0);
    Factorization f(SolverBackend::Cholmod);
    f.compute(A);
    // Add two handles, remove one of the original anchors, move weight on another.
    const std::vector<std::pair<int, double>> changes = {
        {123, w2}, {1567, w2}, {anchors[2], -w2}, {anchors[4], 0.5 * w2}, {2000, 1e-2}};
    const MatrixXd B = random_matrix(n, 3, 11);
    for (const auto& [row, delta] : changes) {
        f.update_diagonal(row, delta);
        A.coeffRef(row, row) += delta;
        ASSERT_TRUE(f.ready());
        Factorization fresh(SolverBackend::Cholmod);
        fresh.compute(A);
        const MatrixXd expected = fresh.solve(B);
        for (SolveKernel kernel : kernels) {
            SCOPED_TRACE(std::string("row ") + std::to_string(row) + " " + to_string(kernel));
            EXPECT_LT(relative(f.solve(B, kernel), expected), 1e-10);
        }
    }
    // refactor() after updates starts again from the new values.
    f.refactor(A);
    EXPECT_LT((A * f.solve(B) - B).norm() / B.norm(), 1e-10);
}

TEST(Factorization, update_diagonal_refuses_what_it_cannot_do) {
    const Mesh m = icosphere(3);
    const std::vector<int> anchors{7};
    const SparseMatrix A = editing_normal_matrix(m, anchors, 1.0);
    Factorization f(SolverBackend::Cholmod);
    expect_message([&] { f.update_diagonal(0, 1.0); }, "update_diagonal: nothing is factored");
    f.compute(A);
    expect_message([&] { f.update_diagonal(m.num_vertices(), 1.0); }, "is out of range");
    // Removing the only anchor leaves LᵀL, singular (constants in its kernel).
    expect_message([&] { f.update_diagonal(7, -1.0); }, "not positive definite");
    EXPECT_FALSE(f.ready());
    f.refactor(A);
    EXPECT_TRUE(f.ready());

    Factorization g(SolverBackend::SimplicialLLT);
    g.compute(A);
    expect_message([&] { g.update_diagonal(7, 1.0); }, "no rank-1 update");
    EXPECT_TRUE(g.ready());
}

// ---------------------------------------------------------------------------------------------
// min_quad_with_fixed

namespace {

SparseMatrix path_laplacian(int n) {
    std::vector<Triplet> t;
    for (int i = 0; i + 1 < n; ++i) {
        t.emplace_back(i, i + 1, -1.0);
        t.emplace_back(i + 1, i, -1.0);
        t.emplace_back(i, i, 1.0);
        t.emplace_back(i + 1, i + 1, 1.0);
    }
    SparseMatrix L(n, n);
    L.setFromTriplets(t.begin(), t.end());
    return L;
}

}  // namespace

TEST(MinQuadWithFixed, path_with_both_ends_fixed_is_linear) {
    const int n = 101;
    for (SolverBackend backend : backends) {
        MinQuadWithFixedData data;
        min_quad_with_fixed_precompute(path_laplacian(n), {n - 1, 0}, data, backend);
        EXPECT_EQ(data.unknown.size(), static_cast<size_t>(n - 2));
        MatrixXd Y(2, 2);
        Y << 3.0, -1.0,  // row n-1
            1.0, 2.0;    // row 0
        const MatrixXd X = min_quad_with_fixed_solve(data, MatrixXd(), Y);
        for (int i = 0; i < n; ++i) {
            const double t = i / double(n - 1);
            EXPECT_NEAR(X(i, 0), 1.0 + 2.0 * t, 1e-12);
            EXPECT_NEAR(X(i, 1), 2.0 - 3.0 * t, 1e-12);
        }
    }
}

TEST(MinQuadWithFixed, grid_laplacian_reproduces_a_linear_boundary_function) {
    // Uniform weights on this regular triangulation are symmetric about every interior vertex,
    // so linear functions are harmonic.
    const Mesh g = grid(30, 20, 3.0, 2.0);
    const std::vector<int>& rim = g.topology().boundary_loops.at(0);
    auto f = [](const Vector3d& p) { return 2.0 * p.x() - 3.0 * p.y() + 1.0; };
    MatrixXd Y(rim.size(), 1);
    for (size_t c = 0; c < rim.size(); ++c)
        Y(c, 0) = f(row3(g.positions(), rim[c]));
    for (SolverBackend backend : backends) {
        MinQuadWithFixedData data;
        min_quad_with_fixed_precompute(graph_laplacian(g), rim, data, backend);
        const MatrixXd X = min_quad_with_fixed_solve(data, MatrixXd::Zero(g.num_vertices(), 1), Y);
        double worst = 0;
        for (int v = 0; v < g.num_vertices(); ++v) {
            worst = std::max(worst, std::abs(X(v, 0) - f(row3(g.positions(), v))));
        }
        EXPECT_LT(worst, 1e-11);
    }
}

TEST(MinQuadWithFixed, equals_the_dense_lagrange_solution) {
    const int n = 40, d = 3;
    std::srand(42);
    const MatrixXd M = MatrixXd::Random(n, n);
    const MatrixXd Qd = M.transpose() * M + MatrixXd::Identity(n, n);
    const SparseMatrix Q = Qd.sparseView();
    const std::vector<int> known{31, 4, 17, 0, 39};  // out of order on purpose
    const int k = static_cast<int>(known.size());
    const MatrixXd B = MatrixXd::Random(n, d), Y = MatrixXd::Random(k, d);
    // min ½xᵀQx − xᵀB s.t. x_known = Y:  [Q Sᵀ; S 0] [x; λ] = [B; Y].
    MatrixXd K = MatrixXd::Zero(n + k, n + k), rhs(n + k, d);
    K.topLeftCorner(n, n) = Qd;
    for (int c = 0; c < k; ++c)
        K(n + c, known[c]) = K(known[c], n + c) = 1.0;
    rhs << B, Y;
    const MatrixXd expected = K.fullPivLu().solve(rhs).topRows(n);
    for (SolverBackend backend : backends) {
        MinQuadWithFixedData data;
        min_quad_with_fixed_precompute(Q, known, data, backend);
        const MatrixXd X = min_quad_with_fixed_solve(data, B, Y);
        EXPECT_LT(relative(X, expected), 1e-10);
        for (int c = 0; c < k; ++c)
            EXPECT_EQ(X.row(known[c]), Y.row(c));  // exactly Y
        // B empty means zero.
        EXPECT_LT(relative(min_quad_with_fixed_solve(data, MatrixXd(), Y),
                           min_quad_with_fixed_solve(data, MatrixXd::Zero(n, d), Y)),
                  1e-15);
    }
}

TEST(MinQuadWithFixed, no_known_or_all_known_rows) {
    const SparseMatrix Q = graph_laplacian(icosphere(1), 1.0);
    const int n = static_cast<int>(Q.rows());
    const MatrixXd B = random_matrix(n, 2, 3);
    MinQuadWithFixedData data;
    min_quad_with_fixed_precompute(Q, {}, data);
    EXPECT_LT((Q * min_quad_with_fixed_solve(data, B, MatrixXd()) - B).norm(), 1e-10);
    std::vector<int> all(n);
    for (int i = 0; i < n; ++i)
        all[i] = n - 1 - i;
    min_quad_with_fixed_precompute(Q, all, data);
    const MatrixXd Y = random_matrix(n, 2, 4);
    EXPECT_EQ(min_quad_with_fixed_solve(data, B, Y), Y.colwise().reverse().eval());
}

TEST(MinQuadWithFixed, rejects_bad_ids_and_shapes) {
    const SparseMatrix Q = path_laplacian(10);
    MinQuadWithFixedData data;
    expect_message(
        [&] {
            min_quad_with_fixed_precompute(Q, {0, 10}, data);
        },
        "min_quad_with_fixed_precompute: known id 10 is out of range [0, 10)");
    expect_message([&] { min_quad_with_fixed_precompute(Q, {-1}, data); }, "known id -1");
    expect_message(
        [&] {
            min_quad_with_fixed_precompute(Q, {3, 5, 3}, data);
        },
        "known id 3 is given twice");
    EXPECT_THROW(min_quad_with_fixed_precompute(Q, {0, 0}, data), InvalidInputException);
    EXPECT_THROW(min_quad_with_fixed_precompute(SparseMatrix(3, 4), {0}, data),
                 InvalidInputException);
    min_quad_with_fixed_precompute(Q, {0, 9}, data);
    expect_message([&] { min_quad_with_fixed_solve(data, MatrixXd(), MatrixXd::Zero(3, 1)); },
                   "Y has 3 rows for 2 known rows");
    expect_message(
        [&] { min_quad_with_fixed_solve(data, MatrixXd::Zero(10, 2), MatrixXd::Zero(2, 1)); },
        "B has 2 columns but Y has 1");
    expect_message(
        [&] { min_quad_with_fixed_solve(data, MatrixXd::Zero(9, 1), MatrixXd::Zero(2, 1)); },
        "B has 9 rows");
}

TEST(MinQuadWithFixed, component_without_a_fixed_vertex_is_reported_as_singular) {
    // Two paths of 5 vertices, 0..4 and 5..9; only the first has fixed vertices.
    SparseMatrix Q(10, 10);
    {
        const SparseMatrix P = path_laplacian(5);
        std::vector<Triplet> t;
        for (int j = 0; j < 5; ++j) {
            for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
                t.emplace_back(it.row(), j, it.value());
                t.emplace_back(it.row() + 5, j + 5, it.value());
            }
        }
        Q.setFromTriplets(t.begin(), t.end());
    }
    for (SolverBackend backend : backends) {
        MinQuadWithFixedData data;
        min_quad_with_fixed_precompute(Q, {0, 7}, data, backend);  // a valid state ...
        expect_message(
            [&] {
                min_quad_with_fixed_precompute(Q, {0, 4}, data, backend);
            },
            "min_quad_with_fixed_precompute: the system is singular");
        expect_message(
            [&] {
                min_quad_with_fixed_precompute(Q, {0, 4}, data, backend);
            },
            "a connected component may lack a fixed vertex");
        EXPECT_EQ(data.known, (std::vector<int>{0, 7}));  // ... a failure leaves untouched
        EXPECT_TRUE(data.solver.ready());
        EXPECT_THROW(min_quad_with_fixed_precompute(Q, {0, 4}, data, backend), SolverException);
    }
}
