// The first anchor sooner: symbolic analyses kept for later factorizations
// (engine/geometry/linalg/factorization.h, keep_analysis), the analysis when a mesh opens
// (DeformerFactory::analyse; SolveService::open is tested in test_solve_service.cpp), and that
// neither changes a bit of any result.

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editor.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/spd_systems.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

MatrixXd right_hand_sides(int n) {
    MatrixXd B(n, 3);
    for (int i = 0; i < n; ++i)
        B.row(i) << std::sin(0.1 * i), std::cos(0.37 * i), 0.01 * (i % 17);
    return B;
}

TEST(KeptAnalysis, a_factorization_from_a_kept_analysis_is_bitwise_the_direct_one) {
    drop_kept_analyses();
    const Mesh mesh = icosphere(4);  // 2562 vertices: CHOLMOD goes supernodal on LᵀL
    const SparseMatrix A = test::editing_normal_matrix(mesh, {3}, 1.0);
    // Another matrix of the same pattern: other anchor weights, the same entries.
    const SparseMatrix A2 = test::editing_normal_matrix(mesh, {3}, 7.0);
    for (const CholmodLayout layout : {CholmodLayout::Auto, CholmodLayout::Simplicial}) {
        SCOPED_TRACE(to_string(layout));
        drop_kept_analyses();
        Factorization direct(SolverBackend::Cholmod, layout);
        direct.compute(A2);
        EXPECT_FALSE(direct.reused_analysis());
        EXPECT_EQ(kept_analysis_count(), 0);  // outside a scope compute() only looks

        ASSERT_TRUE(keep_analysis(A, SolverBackend::Cholmod, layout));
        EXPECT_EQ(kept_analysis_count(), 1);
        EXPECT_GT(kept_analysis_bytes(), 0);
        Factorization reused(SolverBackend::Cholmod, layout);
        reused.compute(A2);
        EXPECT_TRUE(reused.reused_analysis());
        EXPECT_EQ(reused.supernodal(), direct.supernodal());
        if (layout == CholmodLayout::Auto)
            EXPECT_TRUE(reused.supernodal());
        EXPECT_EQ(reused.factor_nonzeros(), direct.factor_nonzeros());
        const MatrixXd B = right_hand_sides(static_cast<int>(A.rows()));
        EXPECT_TRUE(test::same_matrix_bits(reused.solve(B), direct.solve(B)));
        EXPECT_TRUE(test::same_matrix_bits(reused.solve(B, SolveKernel::Serial),
                                           direct.solve(B, SolveKernel::Serial)));
        // And it factors anew from its own copy: refactor() still works.
        reused.refactor(A);
        direct.refactor(A);
        EXPECT_TRUE(test::same_matrix_bits(reused.solve(B), direct.solve(B)));
        // The kept analysis is for another layout only: no reuse across layouts.
        Factorization other(SolverBackend::Cholmod, layout == CholmodLayout::Auto
                                                        ? CholmodLayout::Simplicial
                                                        : CholmodLayout::Supernodal);
        other.compute(A);
        EXPECT_FALSE(other.reused_analysis());
    }
    drop_kept_analyses();
}

TEST(KeptAnalysis, another_pattern_is_analysed_and_the_count_and_bytes_are_bounded) {
    drop_kept_analyses();
    const Mesh mesh = icosphere(3);
    const SparseMatrix A = test::editing_normal_matrix(mesh, {0}, 1.0);
    keep_analysis(A);
    // The graph Laplacian has the 1-ring pattern, not LᵀL's 2-ring one.
    Factorization f;
    f.compute(test::graph_laplacian(mesh, 1e-2));
    EXPECT_FALSE(f.reused_analysis());
    for (int k = 1; k <= kept_analyses_max + 2; ++k)
        keep_analysis(test::graph_laplacian(grid(4 + k, 4 + k), 1.0));
    EXPECT_EQ(kept_analysis_count(), kept_analyses_max);
    EXPECT_LE(kept_analysis_bytes(), kept_analyses_max_bytes);
    // SimplicialLLT keeps none.
    EXPECT_FALSE(keep_analysis(A, SolverBackend::SimplicialLLT));
    drop_kept_analyses();
    EXPECT_EQ(kept_analysis_count(), 0);
    EXPECT_EQ(kept_analysis_bytes(), 0);
}

TEST(KeptAnalysis, scopes_keep_on_their_thread_and_analysis_only_stops_before_factoring) {
    drop_kept_analyses();
    const Mesh mesh = icosphere(3);
    const SparseMatrix A = test::editing_normal_matrix(mesh, {0}, 1.0);
    {
        AnalysisOnlyScope only;
        Factorization f;
        EXPECT_THROW(f.compute(A), AnalysisKept);
        EXPECT_FALSE(f.ready());
        // Another thread is not in the scope: it factors and keeps nothing new.
        std::thread([&] {
            Factorization g;
            g.compute(test::graph_laplacian(mesh, 1.0));
            EXPECT_TRUE(g.ready());
        }).join();
    }
    EXPECT_EQ(kept_analysis_count(), 1);
    {
        KeepAnalysesScope keep;
        Factorization f;
        f.compute(test::graph_laplacian(mesh, 1.0));
        EXPECT_TRUE(f.ready());
        EXPECT_FALSE(f.reused_analysis());
    }
    EXPECT_EQ(kept_analysis_count(), 2);
    Factorization f;
    f.compute(A);  // outside the scopes: found, factored
    EXPECT_TRUE(f.reused_analysis());
    EXPECT_TRUE(f.ready());
    drop_kept_analyses();
}

TEST(KeptAnalysis, the_factory_s_analysis_at_open_is_the_one_the_first_anchor_uses) {
    drop_kept_analyses();
    const Mesh mesh = icosphere(3);
    StructureKey at_open = make_structure_key(DeformSettings{}, {0}, {});
    make_deformer_factory(std::make_shared<const Mesh>(mesh))
        ->analyse(at_open, std::atomic<bool>(false));
    EXPECT_EQ(kept_analysis_count(), 1);
    // Any other anchors: the same pattern, so the kept analysis.
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, {17, 300}, EditingOptions{}, data);
    EXPECT_TRUE(data.solver.reused_analysis());
    EXPECT_TRUE(data.solver.ready());
    drop_kept_analyses();
    least_squares_editing_precompute(mesh, {17, 300}, EditingOptions{}, data);
    EXPECT_FALSE(data.solver.reused_analysis());
}

// The editor's first anchor from the analysis made at open is bitwise what a preparation that
// analyses itself gives (lap -batch, or a replay that does not wait), and so are the anchors
// after it.
TEST(FirstAnchor, the_analysis_at_open_changes_no_bit_of_the_editor_s_results) {
    const Mesh mesh = icosphere(4);
    const std::vector<int> anchors = {5, 900, 1700, 2400};
    auto run = [&](bool wait) {
        Editor editor(mesh, {});
        if (wait)
            EXPECT_GT(editor.wait_opened(), 0.0);
        std::vector<MatrixXd> positions;
        for (size_t i = 0; i < anchors.size(); ++i) {
            const Vector3d p = mesh.positions().row(anchors[i]).transpose() +
                               Vector3d(0.1 * double(i), 0.05, -0.02);
            editor.execute({{"type", "add_anchor"},
                            {"vertex", anchors[i]},
                            {"kind", "handle"},
                            {"position", {p.x(), p.y(), p.z()}}});
            editor.finish();
            EXPECT_EQ(editor.take_error(), "");
            positions.push_back(*editor.document().positions);
        }
        return positions;
    };
    drop_kept_analyses();
    const std::vector<MatrixXd> opened = run(true);
    EXPECT_GE(kept_analysis_count(), 1);
    // The direct path: nothing kept when the first anchor prepares (the editor's own analysis
    // at open may still be running: a replay that does not wait).
    drop_kept_analyses();
    StructureKey key = make_structure_key(DeformSettings{}, {anchors[0]}, {});
    MatrixXd T(1, 3);
    const Vector3d p0 = mesh.positions().row(anchors[0]).transpose() + Vector3d(0, 0.05, -0.02);
    T.row(0) = p0.transpose();
    const MatrixXd batch = run_editing(mesh, key, T, {});
    EXPECT_TRUE(test::same_matrix_bits(batch, opened[0]));
    drop_kept_analyses();
    const std::vector<MatrixXd> replayed = run(false);
    ASSERT_EQ(replayed.size(), opened.size());
    for (size_t i = 0; i < opened.size(); ++i)
        EXPECT_TRUE(test::same_matrix_bits(replayed[i], opened[i])) << "after anchor " << i + 1;
    EXPECT_GT((opened.back() - mesh.positions()).norm(), 1e-3);
    drop_kept_analyses();
}

}  // namespace
}  // namespace lapedit
