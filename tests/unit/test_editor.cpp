#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/laplacian_editing.h"
#include "engine/geometry/shapes.h"

using namespace lapedit;
using nlohmann::json;

namespace {

json point(const Vector3d& p) {
    return {p.x(), p.y(), p.z()};
}

std::vector<json> drag_session(const Mesh& mesh) {
    return {{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
            {{"type", "add_anchor"}, {"vertex", 100}, {"kind", "handle"}},
            {{"type", "move_anchor"},
             {"vertex", 100},
             {"position", point(Vector3d(mesh.positions().row(100)) + Vector3d(0.3, 0.2, 0))}}};
}

}  // namespace

TEST(Editor, a_drag_session_gives_the_least_squares_solution) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    for (const json& c : drag_session(mesh))
        editor.execute(c);
    editor.finish();
    ASSERT_TRUE(editor.document().positions);
    MatrixXd T(2, 3);
    T.row(0) = mesh.positions().row(0);
    T.row(1) = mesh.positions().row(100) + Eigen::RowVector3d(0.3, 0.2, 0);
    const MatrixXd expected = least_squares_editing(mesh, {0, 100}, T);
    EXPECT_LT((*editor.document().positions - expected).norm(), 1e-10 * expected.norm());
    EXPECT_EQ(editor.take_error(), "");
}

TEST(Editor, undo_and_redo_restore_positions_and_anchors) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    for (const json& c : drag_session(mesh))
        editor.execute(c);
    editor.finish();
    const MatrixXd moved = editor.display_positions();
    ASSERT_TRUE(editor.undo());
    editor.finish();
    EXPECT_EQ(editor.document().anchors[1].target, Vector3d(mesh.positions().row(100).transpose()));
    EXPECT_LT((editor.display_positions() - mesh.positions()).norm(), 1e-9);
    ASSERT_TRUE(editor.redo());
    EXPECT_EQ(editor.display_positions(), moved);
    EXPECT_EQ(editor.commands().size(), 3u);
    editor.undo();
    EXPECT_EQ(editor.commands().size(), 2u);
}

TEST(Editor, arap_commits_do_not_depend_on_the_previews_before_them) {
    const Mesh mesh = bar(10);
    const int top = mesh.num_vertices() - 1;
    auto run = [&](bool with_previews) {
        Editor editor(mesh);
        editor.execute({{"type", "set_method"}, {"method", "arap"}, {"iterations", 5}});
        editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
        editor.execute({{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
        editor.finish();
        const Vector3d start = mesh.positions().row(top).transpose();
        if (with_previews) {
            for (int i = 0; i < 20; ++i) {
                editor.preview_move(top, start + Vector3d(0.05 * i, 0, 0));
                editor.poll();
            }
        }
        editor.execute({{"type", "move_anchor"},
                        {"vertex", top},
                        {"position", point(start + Vector3d(1, 0, -0.5))}});
        editor.finish();
        return *editor.document().positions;
    };
    const MatrixXd a = run(true), b = run(false);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * mesh.bounding_box_diagonal());
}

TEST(Editor, membrane_parameterization_and_fields_run_in_the_background) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    editor.execute({{"type", "membrane"}, {"seed", 3}});
    editor.execute({{"type", "show_field"}, {"field", "mean_curvature"}});
    editor.finish();
    EXPECT_EQ(editor.document().membrane_fixed.size(), 100u);
    ASSERT_TRUE(editor.document().field_values);
    EXPECT_EQ(editor.document().field_values->size(), mesh.num_vertices());
    editor.execute({{"type", "reset"}});
    editor.execute({{"type", "parameterize"}, {"method", "seed"}, {"vertex", 5}});
    editor.finish();
    ASSERT_TRUE(editor.document().uv);
    EXPECT_GE(editor.document().uv->minCoeff(), -1e-12);
    EXPECT_LE(editor.document().uv->maxCoeff(), 1 + 1e-12);
    editor.execute({{"type", "show_field"}, {"field", "eigenvector"}, {"index", 1}});
    editor.finish();
    ASSERT_TRUE(editor.document().field_values);
    EXPECT_EQ(editor.take_error(), "");
}

TEST(Editor, a_bad_command_changes_nothing) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    editor.execute({{"type", "add_anchor"}, {"vertex", 1}, {"kind", "handle"}});
    EXPECT_THROW(
        editor.execute({{"type", "move_anchor"}, {"vertex", 9999}, {"position", {0, 0, 0}}}),
        InvalidInputException);
    EXPECT_EQ(editor.commands().size(), 1u);
    EXPECT_EQ(editor.document().anchors.size(), 1u);
}

TEST(Editor, a_failing_solve_is_reported_and_keeps_the_last_positions) {
    // Two components, one anchor: the solver says which component has none.
    const Mesh a = icosphere(1);
    MatrixXd V(2 * a.num_vertices(), 3);
    V << a.positions(), a.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(2 * a.num_faces(), 3);
    F << a.faces(), a.faces().array() + a.num_vertices();
    Editor editor(Mesh(V, F));
    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "handle"}});
    editor.finish();
    EXPECT_NE(editor.take_error().find("has no anchor"), std::string::npos);
    EXPECT_EQ(editor.display_positions(), V);
}

TEST(Editor, commands_issued_before_a_solve_lands_give_what_a_replay_gives) {
    // ARAP starts from the previous positions, so the result depends on when each command was
    // posted; the Editor chains commits so that not waiting equals waiting (what replay does).
    const Mesh mesh = bar(6);
    const int top = mesh.num_vertices() - 1;
    DeformSettings s;
    s.method = DeformationMethod::Arap;
    s.iterations = 4;
    const std::vector<Command> commands = {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", 1}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {1.0, 0.0, 3.5}}},
        {{"type", "show_field"}, {"field", "mean_curvature"}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {1.5, 0.5, 3.0}}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {2.0, 0.5, 2.5}}},
    };
    Editor waiting(mesh, s), hurried(mesh, s);
    for (const Command& c : commands) {
        waiting.execute(c);
        waiting.finish();
        hurried.execute(c);  // no wait: every solve is still queued when the next comes
    }
    hurried.finish();
    EXPECT_FALSE(hurried.busy());
    EXPECT_LE((hurried.display_positions() - waiting.display_positions()).cwiseAbs().maxCoeff(),
              1e-12);
    // Intermediate states got their results too (the show_field entry copied a pending solve).
    for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(hurried.undo());
        ASSERT_TRUE(waiting.undo());
        hurried.finish();
        EXPECT_FALSE(hurried.busy());
        EXPECT_LE((hurried.display_positions() - waiting.display_positions()).cwiseAbs().maxCoeff(),
                  1e-12)
            << "after " << i + 1 << " undos";
    }
    EXPECT_GT((hurried.display_positions() - mesh.positions()).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Editor, the_residual_is_zero_for_a_translation_and_grows_with_a_bend) {
    // One anchor reconstructs the mesh translated: L·1 = 0, so the Laplacian coordinates are
    // those of the rest pose exactly. A bend must change them.
    const Mesh mesh = bar(6);
    const int top = mesh.num_vertices() - 1;
    Editor editor(mesh);
    editor.execute({{"type", "add_anchor"},
                    {"vertex", 0},
                    {"kind", "handle"},
                    {"position", point(Vector3d(mesh.positions().row(0)) + Vector3d(1, 2, 3))}});
    editor.finish();
    EXPECT_LE(editor.last_residual(), 1e-9);
    editor.execute({{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
    editor.execute({{"type", "move_anchor"}, {"vertex", top}, {"position", {2.0, 0.0, 3.0}}});
    editor.finish();
    EXPECT_GT(editor.last_residual(), 1e-3);
    EXPECT_LT(editor.last_residual(), 10.0);
}
