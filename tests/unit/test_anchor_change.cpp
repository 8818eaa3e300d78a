// Adding and removing anchors without a new factorization (a low-rank correction of the
// prepared one, engine/geometry/linalg/system_correction.h): every method that supports it must
// give what a fresh precompute of the new anchors gives, to 1e-10 of the bounding box's diagonal,
// on a real mesh, through the PreparedSolver the SolveService uses.

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/handle_basis.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

const Mesh& homer() {
    static const Mesh mesh = read_mesh(test::cgal_mesh_path("homer.off"));
    return mesh;
}

double diagonal(const Mesh& mesh) {
    const MatrixXd& V = mesh.positions();
    return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

// Anchors spread over the mesh by id; `first` shifts the pick.
std::vector<int> spread(const Mesh& mesh, int count, int first) {
    std::vector<int> ids;
    const int n = mesh.num_vertices();
    for (int i = 0; i < count; ++i)
        ids.push_back((first + i * (n / count)) % n);
    return ids;
}

// The anchors' rest positions moved by up to 5 % of the diagonal.
MatrixXd targets_for(const Mesh& mesh, const std::vector<int>& anchors, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    const double d = diagonal(mesh);
    MatrixXd T(anchors.size(), 3);
    for (size_t i = 0; i < anchors.size(); ++i) {
        T.row(i) = mesh.positions().row(anchors[i]);
        T.row(i) += d * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    }
    return T;
}

// Every other anchor fixed, the rest single handles (the editor's basis blocks).
std::vector<int> mixed_blocks(size_t count) {
    std::vector<int> blocks;
    for (size_t i = 0; i < count; ++i)
        blocks.push_back(i % 2 == 0 ? -1 : static_cast<int>(i));
    return blocks;
}

DeformSettings settings_for(EditingMethod method) {
    DeformSettings s;
    switch (method) {
        case EditingMethod::LeastSquares:
            break;
        case EditingMethod::Hard:
            s.hard = true;
            break;
        case EditingMethod::Bilaplacian:
            s.method = DeformationMethod::Bilaplacian;
            break;
        case EditingMethod::Arap:
            s.method = DeformationMethod::Arap;
            break;
        case EditingMethod::Roi:
            break;
    }
    return s;
}

StructureKey key_for(EditingMethod method, const std::vector<int>& anchors,
                     const std::vector<int>& roi = {}) {
    return make_structure_key(settings_for(method), anchors, roi, mixed_blocks(anchors.size()));
}

SolveValues arap_values() {
    SolveValues v;
    v.iterations = 4;
    v.tolerance = 0;
    return v;
}

// Solves `solver` and a fresh precompute of `key` for the same targets (twice: the second
// solve runs from the basis's offset, the first may refresh it) and compares.
void expect_equal_to_precompute(PreparedSolver& solver, const StructureKey& key, unsigned seed,
                                const char* step) {
    const Mesh& mesh = homer();
    const MatrixXd& rest = mesh.positions();
    const std::unique_ptr<PreparedSolver> fresh = prepare_editing(mesh, key);
    for (unsigned k = 0; k < 2; ++k) {
        const MatrixXd T = targets_for(mesh, key.anchors, seed + k);
        const MatrixXd got = solver.solve(T, &rest, arap_values());
        const MatrixXd want = fresh->solve(T, &rest, arap_values());
        ASSERT_EQ(got.rows(), want.rows()) << step;
        // Per vertex (root mean square) within 1e-10 of the diagonal. The largest single
        // difference is allowed 1e-9: on the fourth-order systems (hard: LᵀL, bi-Laplacian) it
        // reaches 1.1e-10 here, which is the conditioning's noise, not the correction's (two
        // direct factorizations of the same hard system, CHOLMOD and SimplicialLLT, differ by
        // 3e-11 of the diagonal on this mesh; second-order ARAP agrees to 1e-14).
        const double rms = (got - want).norm() / std::sqrt(double(got.rows()));
        EXPECT_LE(rms, 1e-10 * diagonal(mesh))
            << to_string(key.method) << ", " << step << ", solve " << k;
        EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-9 * diagonal(mesh))
            << to_string(key.method) << ", " << step << ", solve " << k;
        // Every method here places its anchors exactly (least squares restores them).
        for (size_t i = 0; i < key.anchors.size(); ++i)
            EXPECT_EQ(got.row(key.anchors[i]), T.row(i)) << step << ", anchor " << i;
    }
}

class AnchorChange : public ::testing::TestWithParam<EditingMethod> {};

TEST_P(AnchorChange, add_remove_and_several_in_a_row_equal_a_fresh_precompute) {
    const EditingMethod method = GetParam();
    const Mesh& mesh = homer();
    const std::vector<int> base = spread(mesh, 8, 17);
    std::unique_ptr<PreparedSolver> solver = prepare_editing(mesh, key_for(method, base));
    const MatrixXd& rest = mesh.positions();
    solver->solve(targets_for(mesh, base, 1), &rest, arap_values());

    const std::vector<int> extra = spread(mesh, 5, 301);
    std::vector<int> added = base;
    added.push_back(extra[0]);
    std::vector<int> removed = base;
    removed.erase(removed.begin() + 3);
    // Added twice, one of the original anchors removed, another moved to the front.
    std::vector<int> several = {base[5], extra[1], base[0],  base[1], extra[2],
                                base[2], base[4],  extra[3], base[6]};
    struct Step {
        const char* name;
        std::vector<int> anchors;
    };
    const std::vector<Step> steps = {
        {"add one", added},
        {"then remove it (back to the prepared anchors)", base},
        {"remove one", removed},
        {"several in a row", several},
        {"add one more to those",
         [&] {
             std::vector<int> a = several;
             a.push_back(extra[4]);
             return a;
         }()},
    };
    unsigned seed = 10;
    for (const Step& step : steps) {
        const StructureKey key = key_for(method, step.anchors);
        ASSERT_TRUE(solver->adopt(key)) << step.name;
        expect_equal_to_precompute(*solver, key, seed, step.name);
        seed += 10;
    }
}

INSTANTIATE_TEST_SUITE_P(Methods, AnchorChange,
                         ::testing::Values(EditingMethod::LeastSquares, EditingMethod::Hard,
                                           EditingMethod::Bilaplacian, EditingMethod::Arap),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(AnchorChange, bilaplacian_and_arap_inside_a_region_of_interest) {
    const Mesh& mesh = homer();
    // The ROI: the first half of the vertices by id plus whatever; anchors inside it.
    std::vector<int> roi;
    for (int v = 0; v < mesh.num_vertices() / 2; ++v)
        roi.push_back(v);
    const std::vector<int> base = {10, 200, 900, 1500, 2100};
    std::vector<int> changed = {200, 900, 1500, 2100, 333, 1234};
    for (const EditingMethod method : {EditingMethod::Bilaplacian, EditingMethod::Arap}) {
        std::unique_ptr<PreparedSolver> solver = prepare_editing(mesh, key_for(method, base, roi));
        const StructureKey key = key_for(method, changed, roi);
        ASSERT_TRUE(solver->adopt(key)) << to_string(method);
        expect_equal_to_precompute(*solver, key, 77, "ROI: one removed, two added");
    }
}

TEST(AnchorChange, more_changes_than_the_bound_need_a_precompute) {
    const Mesh& mesh = homer();
    const std::vector<int> base = spread(mesh, 4, 3);
    HardEditingData data;
    hard_editing_precompute(mesh, base, {}, data);
    std::vector<int> many = base;
    for (const int v : spread(mesh, 6, 500))
        many.push_back(v);
    EXPECT_FALSE(hard_editing_change_anchors(mesh, data, many, 5));
    EXPECT_EQ(data.anchors, base);  // unchanged
    EXPECT_TRUE(hard_editing_change_anchors(mesh, data, many, 6));
    // Touched rows stay touched: going back keeps the 6, and one more is over a bound of 6.
    EXPECT_TRUE(hard_editing_change_anchors(mesh, data, base, 6));
    std::vector<int> one_more = many;
    one_more.push_back(4000);
    EXPECT_FALSE(hard_editing_change_anchors(mesh, data, one_more, 6));

    // The SolveService's solvers allow 32 changed anchors since their factorization.
    std::unique_ptr<PreparedSolver> solver =
        prepare_editing(mesh, key_for(EditingMethod::Hard, base));
    std::vector<int> grown = base;
    for (const int v : spread(mesh, 32, 1001))
        grown.push_back(v);
    EXPECT_TRUE(solver->adopt(key_for(EditingMethod::Hard, grown)));
    grown.push_back(4321);
    EXPECT_FALSE(solver->adopt(key_for(EditingMethod::Hard, grown)));
    // Refused: still the 36 anchors, and what it solves is that structure's.
    grown.pop_back();
    ASSERT_TRUE(solver->adopt(key_for(EditingMethod::Hard, grown)));
    expect_equal_to_precompute(*solver, key_for(EditingMethod::Hard, grown), 5, "32 changed");
}

TEST(AnchorChange, bad_anchors_are_refused_and_leave_the_data_as_it_was) {
    const Mesh& mesh = homer();
    const std::vector<int> base = spread(mesh, 4, 3);
    LeastSquaresEditingData ls;
    least_squares_editing_precompute(mesh, base, {}, ls);
    EXPECT_THROW(least_squares_editing_change_anchors(mesh, ls, {}), InvalidInputException);
    EXPECT_THROW(least_squares_editing_change_anchors(mesh, ls, {base[0], base[0]}),
                 InvalidInputException);
    EXPECT_THROW(least_squares_editing_change_anchors(mesh, ls, {mesh.num_vertices()}),
                 InvalidInputException);
    EXPECT_EQ(ls.anchors, base);
    EXPECT_TRUE(ls.correction.empty());
    ArapData arap;
    arap_precompute(mesh, base, {}, {}, arap);
    EXPECT_THROW(arap_change_handles(mesh, arap, {}), InvalidInputException);
    EXPECT_EQ(arap.handles, base);
    // A rank-1 update after a correction would mix two bases: refused.
    ASSERT_TRUE(least_squares_editing_change_anchors(mesh, ls, {base[0], base[1]}));
    EXPECT_THROW(least_squares_editing_add_anchor(ls, 99), SolverException);
}

TEST(AnchorChange, the_solve_service_derives_an_added_anchor_without_a_preparation) {
    auto mesh = std::make_shared<const Mesh>(homer());
    SolveService service(make_deformer_factory(mesh), nullptr);
    const std::vector<int> base = spread(*mesh, 6, 40);
    std::vector<int> more = base;
    more.push_back(2500);
    const std::vector<int> added = more;
    const SolveValues values;
    for (const EditingMethod method : {EditingMethod::Hard, EditingMethod::Arap}) {
        for (const std::vector<int>* anchors : {&base, &added, &base}) {
            const StructureKey key = key_for(method, *anchors);
            const MatrixXd T = targets_for(*mesh, *anchors, 5);
            const auto result = service.wait(
                service.post_commit(key, T, values, std::make_shared<MatrixXd>(mesh->positions())));
            ASSERT_TRUE(result->error.empty()) << result->error;
            const MatrixXd want = run_editing(*mesh, key, T, values);
            EXPECT_LE((result->positions - want).cwiseAbs().maxCoeff(), 1e-10 * diagonal(*mesh))
                << to_string(method);
        }
    }
    EXPECT_EQ(service.prepare_count(), 2);  // one per method
    EXPECT_EQ(service.adopt_count(), 4);
}

}  // namespace

namespace {

// The basis of a linear method corrected after an anchor change (handle_basis_update, no
// solve): its frames equal the direct solve of the new anchors, and its offset needs no solve.
template <class Data, class Change, class Solve>
void expect_updated_basis_equals_the_solve(Data& data, std::vector<int> anchors, Change change,
                                           Solve solve, const char* name) {
    const Mesh& mesh = homer();
    const MatrixXd& V = mesh.positions();
    // Anchors 0, 2, 4 and the added ones fixed; 1, 3 single handles; 5 to 8 one affine region
    // (four points: random targets are an affine image of them).
    auto blocks_for = [&](const std::vector<int>& a) {
        std::vector<BasisBlock> blocks = {single_handle_block(1), single_handle_block(3)};
        MatrixXd P(4, 3);
        for (int j = 0; j < 4; ++j)
            P.row(j) = V.row(a[5 + j]);
        blocks.push_back(affine_region_block({5, 6, 7, 8}, P));
        return blocks;
    };
    HandleBasis basis;
    ASSERT_TRUE(handle_basis_precompute(data, blocks_for(anchors), basis));
    MatrixXd T = targets_for(mesh, anchors, 3);
    handle_basis_set_offset(basis, solve(data, handle_basis_masked_targets(basis, T)), T);
    // Add a fixed anchor at the end, then remove fixed anchor 2, then add another.
    const std::vector<std::vector<int>> steps = {
        [&] {
            std::vector<int> a = anchors;
            a.push_back(2222);
            return a;
        }(),
        [&] {
            std::vector<int> a = anchors;
            a.push_back(2222);
            a.erase(a.begin() + 2);
            a.insert(a.begin() + 2, 77);  // keeps the blocks' indices
            return a;
        }(),
    };
    for (const std::vector<int>& next : steps) {
        const std::vector<int> old = anchors;
        ASSERT_TRUE(change(mesh, data, next, 32)) << name;
        ASSERT_TRUE(handle_basis_update(data, old, blocks_for(next), basis)) << name;
        // The kept fixed anchors keep their targets; the others move.
        MatrixXd Tn = targets_for(mesh, next, 9);
        for (size_t i = 0; i < next.size(); ++i) {
            for (size_t j = 0; j < old.size(); ++j) {
                const bool in_block = i == 1 || i == 3 || (i >= 5 && i <= 8);
                if (old[j] == next[i] && !in_block)
                    Tn.row(i) = T.row(j);
            }
        }
        EXPECT_TRUE(handle_basis_offset_current(basis, Tn)) << name;
        MatrixXd X;
        ASSERT_TRUE(handle_basis_frame(basis, Tn, X)) << name;
        const MatrixXd want = solve(data, Tn);
        const double rms = (X - want).norm() / std::sqrt(double(X.rows()));
        EXPECT_LE(rms, 1e-10 * diagonal(mesh)) << name;
        EXPECT_LE((X - want).cwiseAbs().maxCoeff(), 1e-9 * diagonal(mesh)) << name;
        anchors = next;
        T = Tn;
    }
}

TEST(AnchorChange, the_basis_is_corrected_not_solved_again) {
    const Mesh& mesh = homer();
    const std::vector<int> anchors = spread(mesh, 9, 5);
    {
        LeastSquaresEditingData d;
        least_squares_editing_precompute(mesh, anchors, {}, d);
        expect_updated_basis_equals_the_solve(
            d, anchors, least_squares_editing_change_anchors,
            [](const LeastSquaresEditingData& d, const MatrixXd& T) {
                return least_squares_editing_solve(d, T);
            },
            "least squares");
    }
    {
        HardEditingData d;
        hard_editing_precompute(mesh, anchors, {}, d);
        expect_updated_basis_equals_the_solve(
            d, anchors, hard_editing_change_anchors,
            [](const HardEditingData& d, const MatrixXd& T) { return hard_editing_solve(d, T); },
            "hard");
    }
    {
        BilaplacianData d;
        bilaplacian_precompute(mesh, anchors, {}, {}, d);
        expect_updated_basis_equals_the_solve(
            d, anchors, bilaplacian_change_handles,
            [](const BilaplacianData& d, const MatrixXd& T) { return bilaplacian_solve(d, T); },
            "bi-Laplacian");
    }
}

}  // namespace
