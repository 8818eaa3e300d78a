// The editor's ARAP move: the global step after a change of the handles (a correction of the
// factor, fused into the step) and the Editor's blocking wait for a drag preview, which the
// bench's editor-path rows time.
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/mesh/shapes.h"

using namespace lapedit;

namespace {

// The handles' targets: each at its rest position, the last one lifted by `lift` along z.
MatrixXd lifted_targets(const Mesh& mesh, const std::vector<int>& handles, double lift) {
    MatrixXd T(handles.size(), 3);
    for (size_t i = 0; i < handles.size(); ++i)
        T.row(i) = mesh.positions().row(handles[i]);
    T(T.rows() - 1, 2) += lift;
    return T;
}

// Whether the unknown rows of data.positions are bitwise `X` (#unknown by 3, in their order).
bool unknown_rows_are(const ArapData& data, const MatrixXd& X) {
    for (size_t i = 0; i < data.system.unknown.size(); ++i) {
        for (int d = 0; d < 3; ++d) {
            const double got = data.positions(d, data.system.unknown[i]);
            const double want = X(static_cast<Eigen::Index>(i), d);
            if (std::memcmp(&got, &want, sizeof got) != 0)
                return false;
        }
    }
    return true;
}

}  // namespace

// The fused step is min_quad_with_fixed_solve_unknowns's arithmetic: after a solve, the last
// global step's positions are that function's solve of the last right-hand side, bit for bit,
// with handles added and one released (rows touched both ways), on one thread and on two.
TEST(ArapPreview, the_corrected_global_step_is_the_corrected_solve_bit_for_bit) {
    const Mesh mesh = grid(100, 100);  // 10,201 vertices: the two-thread chunks run
    const int n = mesh.num_vertices();
    const std::vector<int> first = {0, 50, 100};
    std::vector<int> handles = {0, 100, 5100, 10150, 10200, 7777};  // 50 released
    for (const int threads : {1, 2}) {
        ArapOptions options;
        options.threads = threads;
        ArapData data;
        arap_precompute(mesh, first, {}, options, data);
        ASSERT_TRUE(arap_change_handles(mesh, data, handles));
        ASSERT_EQ(data.system.correction.size(), 5);  // 50 released, four added
        const MatrixXd T = lifted_targets(mesh, handles, 0.3);
        arap_solve(data, T, 2);
        const MatrixXd X = min_quad_with_fixed_solve_unknowns(data.system, data.rhs);
        EXPECT_TRUE(unknown_rows_are(data, X)) << threads << " threads";

        // And equal, up to rounding, to a precompute of these handles.
        ArapData fresh;
        arap_precompute(mesh, handles, {}, options, fresh);
        const ArapResult want = arap_solve(fresh, T, 2);
        EXPECT_LT((data.guess - want.positions).cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_EQ(data.guess.rows(), n);
    }
}

// Without a correction the step is the factor's one solve, also bit for bit.
TEST(ArapPreview, the_uncorrected_global_step_is_the_factor_solve_bit_for_bit) {
    const Mesh mesh = grid(40, 40);
    const std::vector<int> handles = {0, 40, 1680};
    ArapData data;
    arap_precompute(mesh, handles, {}, {}, data);
    ASSERT_TRUE(data.system.correction.empty());
    arap_solve(data, lifted_targets(mesh, handles, 0.2), 1);
    EXPECT_TRUE(unknown_rows_are(data, data.system.solver.solve(data.rhs)));
}

// Editor::wait_preview blocks until the posted preview has landed: right after it the preview
// shows, with no polling loop; a later preview replaces it the same way. On a 10K-vertex ARAP
// iteration (milliseconds) a wait that returned early would find nothing new to show.
TEST(ArapPreview, wait_preview_returns_with_the_preview_shown) {
    const Mesh mesh = grid(100, 100);
    DeformSettings settings;
    settings.method = DeformationMethod::Arap;
    Editor editor(mesh, settings);
    editor.set_history_budget(0);
    for (const int v : {0, 50, 100}) {
        editor.execute(AddAnchorCommand{.vertex = v, .kind = AnchorKind::Fixed});
        editor.finish();
    }
    const int handle = 10150;
    editor.execute(AddAnchorCommand{.vertex = handle, .kind = AnchorKind::Handle});
    editor.finish();
    ASSERT_EQ(editor.take_error(), "");
    const Vector3d rest = mesh.positions().row(handle).transpose();

    EXPECT_FALSE(editor.previewing());
    editor.wait_preview();  // nothing posted: returns at once
    EXPECT_FALSE(editor.previewing());

    std::shared_ptr<const MatrixXd> shown = editor.display_positions_shared();
    for (int k = 1; k <= 3; ++k) {
        const Vector3d target = rest + Vector3d(0, 0, 0.1 * k);
        editor.preview_move(handle, target);
        editor.wait_preview();
        ASSERT_TRUE(editor.previewing()) << "move " << k;
        const std::shared_ptr<const MatrixXd> now = editor.display_positions_shared();
        ASSERT_TRUE(now && now != shown) << "move " << k << ": the preview did not land";
        EXPECT_EQ(now->row(handle), target.transpose()) << "move " << k;
        shown = now;
    }
}
