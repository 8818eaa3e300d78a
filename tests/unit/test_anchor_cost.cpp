// Anchors added one by one at a constant cost: after the first anchor's factorization, each
// addition through a prepared solver (PreparedSolver::adopt, as the SolveService drives it)
// solves one response column and corrects the handle basis by the changed row alone, however
// many anchors came before. Counted by the corrections' work counters (correction_work), not
// timed: an addition that corrected every basis column through every touched row again, or
// rebuilt the basis by a solve, would count columns that grow with the anchors.

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/linalg/system_correction.h"
#include "engine/geometry/mesh/shapes.h"

using namespace lapedit;

namespace {

// The anchors as a person clicks them in the bench: `fixed` fixed ones first, then handles,
// spread over the sphere by id.
std::vector<int> clicked_anchors(const Mesh& mesh, int count) {
    std::vector<int> ids;
    const int n = mesh.num_vertices();
    for (int i = 0; i < count; ++i)
        ids.push_back((7 + i * (n / count)) % n);
    return ids;
}

// The Editor's basis blocks for the first `count` clicked anchors, of which the first `fixed`
// are fixed (-1) and the others single handles (structure_key, deformers.cpp).
StructureKey clicked_key(EditingMethod method, const std::vector<int>& all, int count, int fixed) {
    DeformSettings s;
    s.hard = method == EditingMethod::Hard;
    if (method == EditingMethod::Bilaplacian)
        s.method = DeformationMethod::Bilaplacian;
    std::vector<int> anchors(all.begin(), all.begin() + count), blocks;
    for (int i = 0; i < count; ++i)
        blocks.push_back(i < fixed ? -1 : i);
    return make_structure_key(s, anchors, {}, blocks);
}

// Rest positions of the anchors, the handles moved by a tenth of the radius.
MatrixXd clicked_targets(const Mesh& mesh, const StructureKey& key, int fixed) {
    MatrixXd T(key.anchors.size(), 3);
    for (size_t i = 0; i < key.anchors.size(); ++i) {
        T.row(i) = mesh.positions().row(key.anchors[i]);
        if (static_cast<int>(i) >= fixed)
            T.row(i) += 0.1 * Eigen::RowVector3d(std::sin(1.0 + i), std::cos(2.0 + i), 0.3);
    }
    return T;
}

CorrectionWork work_since(const CorrectionWork& before) {
    const CorrectionWork now = correction_work();
    return {now.solved_columns - before.solved_columns, now.full_columns - before.full_columns,
            now.changed_columns - before.changed_columns};
}

constexpr int kClickedAnchors = 18;
constexpr int kClickedFixed = 10;
// Per addition: the new anchor's response column solved, the new basis column and the three
// columns of the offset corrected through every touched row.
constexpr int kFreshColumns = 1;
constexpr int kOffsetColumns = 3;

class AnchorCost : public ::testing::TestWithParam<EditingMethod> {};

TEST_P(AnchorCost, each_addition_solves_one_column_and_corrects_the_basis_by_one_row) {
    const EditingMethod method = GetParam();
    const Mesh mesh = icosphere(4);
    const std::vector<int> all = clicked_anchors(mesh, kClickedAnchors);
    std::unique_ptr<PreparedSolver> solver =
        prepare_editing(mesh, clicked_key(method, all, 1, kClickedFixed));
    solver->solve(clicked_targets(mesh, clicked_key(method, all, 1, kClickedFixed), kClickedFixed),
                  nullptr, {});
    for (int count = 2; count <= kClickedAnchors; ++count) {
        const StructureKey key = clicked_key(method, all, count, kClickedFixed);
        const CorrectionWork before = correction_work();
        ASSERT_TRUE(solver->adopt(key)) << count << " anchors";
        const MatrixXd X = solver->solve(clicked_targets(mesh, key, kClickedFixed), nullptr, {});
        const CorrectionWork w = work_since(before);
        EXPECT_EQ(w.solved_columns, 1) << count << " anchors";
        EXPECT_EQ(w.full_columns, kFreshColumns + kOffsetColumns) << count << " anchors";
        // The basis has one column per touched anchor: each is moved by the one changed row.
        EXPECT_EQ(w.changed_columns, count - 1) << count << " anchors";
        // The commit's frame comes from the corrected basis and offset, no sweep.
        EXPECT_EQ(solver->last_path(), SolvePath::Basis) << count << " anchors";
        EXPECT_EQ(solver->changed_anchors(), count - 1);
        EXPECT_TRUE(X.allFinite());
    }
    // After every one of them, what a fresh preparation of the same anchors gives.
    const StructureKey key = clicked_key(method, all, kClickedAnchors, kClickedFixed);
    const MatrixXd T = clicked_targets(mesh, key, kClickedFixed);
    const MatrixXd got = solver->solve(T, nullptr, {});
    const MatrixXd want = prepare_editing(mesh, key)->solve(T, nullptr, {});
    const double rms = (got - want).norm() / std::sqrt(double(got.rows()));
    EXPECT_LE(rms, 1e-10) << to_string(method);
    for (size_t i = 0; i < key.anchors.size(); ++i)
        EXPECT_EQ(got.row(key.anchors[i]), T.row(i)) << "anchor " << i;
}

INSTANTIATE_TEST_SUITE_P(Methods, AnchorCost,
                         ::testing::Values(EditingMethod::LeastSquares, EditingMethod::Hard,
                                           EditingMethod::Bilaplacian),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(AnchorCost, the_solve_service_adds_anchors_by_corrections_of_the_same_cost) {
    auto mesh = std::make_shared<const Mesh>(icosphere(4));
    SolveService service(make_deformer_factory(mesh), nullptr);
    const std::vector<int> all = clicked_anchors(*mesh, kClickedAnchors);
    // Below the background factorization's start, so nothing else runs meanwhile.
    const int last = SolveService::background_after;
    for (int count = 1; count <= last; ++count) {
        const StructureKey key =
            clicked_key(EditingMethod::LeastSquares, all, count, kClickedFixed);
        const CorrectionWork before = correction_work();
        const auto result =
            service.wait(service.post_commit(key, clicked_targets(*mesh, key, kClickedFixed)));
        ASSERT_TRUE(result->error.empty()) << result->error;
        if (count == 1)
            continue;
        const CorrectionWork w = work_since(before);
        EXPECT_EQ(result->structure, StructurePath::Corrected) << count << " anchors";
        EXPECT_EQ(result->path, SolvePath::Basis) << count << " anchors";
        EXPECT_EQ(w.solved_columns, 1) << count << " anchors";
        EXPECT_EQ(w.full_columns, kFreshColumns + kOffsetColumns) << count << " anchors";
    }
    EXPECT_EQ(service.prepare_count(), 1);
    EXPECT_EQ(service.adopt_count(), last - 1);
    EXPECT_EQ(service.background_count(), 0);
}

}  // namespace
