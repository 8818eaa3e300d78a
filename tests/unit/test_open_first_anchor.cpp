// The first anchor after a mesh opens: the preparation that answers it starts from what the
// analysis at open made (SolveService::open, DeformerFactory::analyse), the kept symbolic
// analysis and the residual's operator, instead of making them again; counted, not timed. And
// what it starts from changes no bit of its result or of its residual.

#include <atomic>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editor.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/linalg/kept_analysis_uses.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

StructureKey fixed_anchor_key(int vertex) {
    return make_structure_key(DeformSettings{}, {vertex}, {}, {-1});
}

TEST(OpenFirstAnchor, the_factory_s_first_preparation_makes_nothing_the_analysis_at_open_made) {
    drop_kept_analyses();
    const auto mesh = std::make_shared<const Mesh>(icosphere(4));
    const std::unique_ptr<SolverFactory> factory = make_deformer_factory(mesh);
    EXPECT_EQ(residual_operator_builds(*factory), 0);
    factory->analyse(make_structure_key(DeformSettings{}, {0}, {}), std::atomic<bool>(false));
    EXPECT_EQ(kept_analysis_count(), 1);
    EXPECT_EQ(residual_operator_builds(*factory), 1);
    const int uses = kept_analysis_uses();
    const auto solver = factory->prepare(fixed_anchor_key(700), std::atomic<bool>(false));
    ASSERT_TRUE(solver);
    EXPECT_EQ(kept_analysis_uses(), uses + 1);         // the analysis at open, not a new one
    EXPECT_EQ(residual_operator_builds(*factory), 1);  // the residual's operator at open
    // Another structure of the same rest shape shares it too.
    factory->prepare(make_structure_key(DeformSettings{}, {3, 900}, {}), std::atomic<bool>(false));
    EXPECT_EQ(residual_operator_builds(*factory), 1);
    // Other weights are another operator.
    DeformSettings uniform;
    uniform.weights = Weights::Uniform;
    factory->prepare(make_structure_key(uniform, {3}, {}), std::atomic<bool>(false));
    EXPECT_EQ(residual_operator_builds(*factory), 2);
    drop_kept_analyses();
}

TEST(OpenFirstAnchor, the_editor_s_first_anchor_after_open_uses_the_analysis_and_changes_no_bit) {
    const Mesh mesh = icosphere(4);
    const MatrixXd T = mesh.positions().row(700) + Eigen::RowVector3d(0.05, 0.1, -0.02);
    // The first anchor through a SolveService, opened and waited for or not opened at all.
    auto first_anchor = [&](bool open, int* uses, int* builds) {
        drop_kept_analyses();
        auto factory = make_deformer_factory(std::make_shared<const Mesh>(mesh));
        const SolverFactory* f = factory.get();
        SolveService service(std::move(factory), nullptr);
        if (open) {
            service.open(make_structure_key(DeformSettings{}, {}, {}));
            EXPECT_GT(service.wait_opened(), 0.0);
        }
        const int before = kept_analysis_uses();
        const int built = residual_operator_builds(*f);
        auto result = service.wait(service.post_commit(fixed_anchor_key(700), T));
        *uses = kept_analysis_uses() - before;
        *builds = residual_operator_builds(*f) - built;
        return result;
    };
    int uses = 0, builds = 0;
    const auto opened = first_anchor(true, &uses, &builds);
    ASSERT_TRUE(opened && opened->error.empty());
    EXPECT_EQ(opened->structure, StructurePath::Prepared);
    EXPECT_EQ(uses, 1);
    EXPECT_EQ(builds, 0);
    const auto direct = first_anchor(false, &uses, &builds);
    ASSERT_TRUE(direct && direct->error.empty());
    EXPECT_EQ(uses, 0);
    EXPECT_EQ(builds, 1);
    EXPECT_TRUE(test::same_matrix_bits(opened->positions, direct->positions));
    EXPECT_EQ(std::memcmp(&opened->residual, &direct->residual, sizeof(double)), 0);
    EXPECT_GT((opened->positions - mesh.positions()).norm(), 1e-3);
    drop_kept_analyses();
}

}  // namespace
}  // namespace lapedit
