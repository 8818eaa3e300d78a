#include <condition_variable>
#include <functional>
#include <mutex>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"

using namespace lapedit;
using nlohmann::json;

namespace {

json editor_point(const Vector3d& p) {
    return {p.x(), p.y(), p.z()};
}

std::vector<json> drag_session(const Mesh& mesh) {
    return {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", 100}, {"kind", "handle"}},
        {{"type", "move_anchor"},
         {"vertex", 100},
         {"position", editor_point(Vector3d(mesh.positions().row(100)) + Vector3d(0.3, 0.2, 0))}}};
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
                        {"position", editor_point(start + Vector3d(1, 0, -0.5))}});
        editor.finish();
        return *editor.document().positions;
    };
    const MatrixXd a = run(true), b = run(false);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * mesh.bounding_box_diagonal());
}

TEST(Editor, a_membrane_refuses_count_and_seed_it_would_not_use) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    const auto error_of = [&](const CommandJson& c) -> std::string {
        try {
            editor.execute(c);
        } catch (const InvalidInputException& e) {
            return e.what();
        }
        return "no error";
    };
    const CommandJson region = {{"type", "membrane"}, {"center", 0}, {"radius", 0.5}};
    CommandJson with_count = region;
    with_count["count"] = 10;
    EXPECT_NE(error_of(with_count).find("\"count\" and \"seed\" pick random fixed vertices"),
              std::string::npos)
        << error_of(with_count);
    editor.execute({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 40}, {"kind", "fixed"}});
    const std::string anchored = error_of({{"type", "membrane"}, {"seed", 2}});
    EXPECT_NE(anchored.find("fixes the anchors"), std::string::npos) << anchored;
    EXPECT_EQ(editor.commands().size(), 2u) << "a refused command is not recorded";
    EXPECT_EQ(error_of({{"type", "membrane"}}), "no error");
    EXPECT_EQ(error_of(region), "no error");
}

TEST(Editor, membrane_parameterization_and_fields_run_in_the_background) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    editor.execute({{"type", "membrane"}, {"seed", 3}});
    editor.execute({{"type", "show_field"}, {"field", "mean_curvature"}});
    editor.finish();
    ASSERT_TRUE(editor.document().membrane_fixed);
    EXPECT_EQ(editor.document().membrane_fixed->size(), 100u);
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

TEST(Editor, refuses_a_membrane_over_one_fixed_vertex_and_records_nothing) {
    // Over one anchor the membrane would put every vertex at it. The engine's rule
    // (membrane_refusal) refuses the command; lap and replay use the same rule (test_lap_cli,
    // test_replay).
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    editor.execute({{"type", "set_constraints"}, {"live", false}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    const CommandJson over_one = {{"type", "membrane"}};
    EXPECT_NE(membrane_command_refusal(mesh, editor.document(), MembraneCommand{}), "");
    try {
        editor.execute(over_one);
        ADD_FAILURE() << "accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("membrane: only one fixed vertex (vertex 3) in "
                                             "connected component 0"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(editor.commands().size(), 2u);
    // A one-vertex group is one fixed vertex too; a second anchor makes it a membrane.
    editor.execute({{"type", "remove_anchor"}, {"vertex", 3}});
    editor.execute({{"type", "add_group"}, {"vertices", {5}}, {"kind", "fixed"}});
    EXPECT_THROW(editor.execute(over_one), InvalidInputException);
    editor.execute({{"type", "add_anchor"}, {"vertex", 9}, {"kind", "fixed"}});
    EXPECT_EQ(membrane_command_refusal(mesh, editor.document(), MembraneCommand{}), "");
    editor.execute(over_one);
    editor.finish();
    ASSERT_TRUE(editor.document().membrane_fixed);
    EXPECT_EQ(editor.document().membrane_fixed->size(), 2u);
    EXPECT_EQ(editor.take_error(), "");
    // Without anchors a single sample is one fixed vertex as well.
    Editor fresh(mesh);
    EXPECT_THROW(fresh.execute({{"type", "membrane"}, {"count", 1}}), InvalidInputException);
    EXPECT_TRUE(fresh.commands().empty());
}

TEST(Editor, membrane_seeds_are_range_checked_not_wrapped) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    // -1 would wrap to 4294967295 in the unsigned sampler: refused, as is anything past int.
    for (const json seed : {json(-1), json(4294967295u), json(1.5)}) {
        try {
            editor.execute({{"type", "membrane"}, {"count", 10}, {"seed", seed}});
            ADD_FAILURE() << "seed " << seed << " accepted";
        } catch (const InvalidInputException& e) {
            EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(editor.commands().empty());
    // The largest seed reaches the sampler unchanged: the same samples as asked for directly.
    const int largest = 2147483647;
    editor.execute({{"type", "membrane"}, {"count", 10}, {"seed", largest}});
    editor.finish();
    ASSERT_TRUE(editor.document().membrane_fixed);
    EXPECT_EQ(*editor.document().membrane_fixed,
              membrane_sampled(mesh, 10, static_cast<unsigned>(largest)).fixed);
    EXPECT_EQ(
        membrane_request(editor.document(),
                         std::get<MembraneCommand>(command_from_json(editor.commands().back())),
                         mesh.positions())
            .random_seed,
        2147483647u);
}

TEST(Editor, move_anchors_moves_several_anchors_in_one_step_as_single_moves_would) {
    const Mesh mesh = icosphere(3);
    const Vector3d p100 = mesh.positions().row(100).transpose();
    const Vector3d p200 = mesh.positions().row(200).transpose();
    const std::vector<json> base = {{{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
                                    {{"type", "add_anchor"}, {"vertex", 100}, {"kind", "handle"}},
                                    {{"type", "add_anchor"}, {"vertex", 200}, {"kind", "handle"}}};
    const Vector3d d(0.2, -0.1, 0.3);
    Editor together(mesh), apart(mesh);
    for (const json& c : base) {
        together.execute(c);
        apart.execute(c);
    }
    together.execute({{"type", "move_anchors"},
                      {"vertices", {200, 100}},
                      {"positions", {editor_point(p200 + d), editor_point(p100 + d)}}});
    apart.execute({{"type", "move_anchor"}, {"vertex", 100}, {"position", editor_point(p100 + d)}});
    apart.execute({{"type", "move_anchor"}, {"vertex", 200}, {"position", editor_point(p200 + d)}});
    together.finish();
    apart.finish();
    EXPECT_EQ(together.commands().size(), 4u);
    EXPECT_EQ(together.display_positions(), apart.display_positions());
    EXPECT_EQ(together.document().anchors[2].target, p200 + d);
    ASSERT_TRUE(together.undo());
    EXPECT_EQ(together.document().anchors[1].target, p100);
    EXPECT_EQ(together.document().anchors[2].target, p200);

    // Bad input names what is wrong and changes nothing.
    const auto message = [&](const json& c) {
        try {
            together.execute(c);
        } catch (const InvalidInputException& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message({{"type", "move_anchors"},
                       {"vertices", {100, 5}},
                       {"positions", {editor_point(p100), editor_point(p100)}}})
                  .find("move_anchors: vertex 5 is not anchored"),
              std::string::npos);
    EXPECT_NE(message({{"type", "move_anchors"},
                       {"vertices", {100, 200}},
                       {"positions", {editor_point(p100)}}})
                  .find("one [x, y, z] per vertex (2)"),
              std::string::npos);
    EXPECT_NE(message({{"type", "move_anchors"},
                       {"vertices", {100, 100}},
                       {"positions", {editor_point(p100), editor_point(p100)}}})
                  .find("listed twice"),
              std::string::npos);
    EXPECT_NE(
        message({{"type", "move_anchors"}, {"vertices", {100}}, {"positions", {{1.0, "x", 2.0}}}})
            .find("\"positions\"[0] must hold three finite numbers"),
        std::string::npos);
    EXPECT_EQ(together.commands().size(), 3u);
    EXPECT_EQ(together.document().anchors[1].target, p100);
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
    const std::vector<CommandJson> commands = {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", 1}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {1.0, 0.0, 3.5}}},
        {{"type", "show_field"}, {"field", "mean_curvature"}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {1.5, 0.5, 3.0}}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {2.0, 0.5, 2.5}}},
    };
    Editor waiting(mesh, s), hurried(mesh, s);
    for (const CommandJson& c : commands) {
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
    editor.execute(
        {{"type", "add_anchor"},
         {"vertex", 0},
         {"kind", "handle"},
         {"position", editor_point(Vector3d(mesh.positions().row(0)) + Vector3d(1, 2, 3))}});
    editor.finish();
    EXPECT_LE(editor.last_residual(), 1e-9);
    editor.execute({{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
    editor.execute({{"type", "move_anchor"}, {"vertex", top}, {"position", {2.0, 0.0, 3.0}}});
    editor.finish();
    EXPECT_GT(editor.last_residual(), 1e-3);
    EXPECT_LT(editor.last_residual(), 10.0);
}

namespace {

// Replays `commands` as `lapedit replay`, File → Open and recovery do (each to completion)
// and returns the first unrecorded failure as "command i: reason", or "".
std::string replay_into(Editor& editor, const std::vector<CommandJson>& commands) {
    for (size_t i = 0; i < commands.size(); ++i) {
        editor.execute(commands[i]);
        editor.finish();
        if (const std::string e = editor.take_error(); !e.empty())
            return "command " + std::to_string(i) + ": " + e;
    }
    return "";
}

// A solve that fails: bi-Laplacian, a handle and a fixed anchor, then an ROI with neither.
std::vector<CommandJson> roi_without_anchors(const Mesh& mesh) {
    std::vector<int> roi;
    for (int v = 200; v < 230; ++v)
        roi.push_back(v);
    return {{{"type", "set_method"}, {"method", "bilaplacian"}},
            {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
            {{"type", "add_anchor"}, {"vertex", 100}, {"kind", "handle"}},
            {{"type", "move_anchor"},
             {"vertex", 100},
             {"position", editor_point(Vector3d(mesh.positions().row(100)) + Vector3d(0.2, 0, 0))}},
            {{"type", "roi_set"}, {"vertices", roi}},
            {{"type", "move_anchor"},
             {"vertex", 100},
             {"position", editor_point(Vector3d(mesh.positions().row(100)) + Vector3d(0.3, 0, 0))}},
            {{"type", "show_field"}, {"field", "mean_curvature"}}};
}

Mesh two_spheres() {
    const Mesh a = icosphere(1);
    MatrixXd V(2 * a.num_vertices(), 3);
    V << a.positions(), a.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(2 * a.num_faces(), 3);
    F << a.faces(), a.faces().array() + a.num_vertices();
    return Mesh(V, F);
}

}  // namespace

TEST(Editor, a_failed_solve_is_recorded_on_its_command_and_the_session_replays_to_that_state) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    const std::vector<CommandJson> commands = roi_without_anchors(mesh);
    for (const CommandJson& c : commands)
        editor.execute(c);  // not waiting, as a person works
    editor.finish();
    EXPECT_FALSE(editor.busy());
    EXPECT_NE(editor.take_error(), "");
    EXPECT_NE(editor.problem().find("outside the region of interest"), std::string::npos)
        << editor.problem();
    const std::vector<CommandJson> recorded = editor.commands();
    ASSERT_EQ(recorded.size(), commands.size());
    for (size_t i = 0; i < recorded.size(); ++i) {
        EXPECT_EQ(recorded[i].contains("failed"), i == 4 || i == 5) << i << ": " << recorded[i];
    }
    // The failed commands kept the positions of the last good solve.
    ASSERT_TRUE(editor.document().positions);
    const MatrixXd shown = *editor.document().positions;
    ASSERT_TRUE(editor.document().field_values);

    // What a saved session holds reopens: the recorded failures are expected.
    Session session;
    session.mesh.path = "icosphere.off";
    session.commands = recorded;
    const Session loaded =
        session_from_json(nlohmann::json::parse(session_to_json(session).dump()));
    EXPECT_NO_THROW(validate_session_commands(loaded, mesh));
    Editor replayed(mesh);
    EXPECT_EQ(replay_into(replayed, loaded.commands.to_vector()), "");
    EXPECT_EQ(*replayed.document().positions, shown);
    EXPECT_EQ(*replayed.document().field_values, *editor.document().field_values);
    EXPECT_EQ(replayed.problem(), editor.problem());
    EXPECT_EQ(replayed.commands(), recorded);

    // A failure that was not recorded fails the replay, naming the command and the reason.
    std::vector<CommandJson> unrecorded = recorded;
    unrecorded[4].erase("failed");
    Editor strict(mesh);
    const std::string error = replay_into(strict, unrecorded);
    EXPECT_EQ(error.rfind("command 4: ", 0), 0u) << error;
    EXPECT_NE(error.find("outside the region of interest"), std::string::npos) << error;
}

TEST(Editor, the_problem_clears_with_the_next_command_that_succeeds) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    for (const CommandJson& c : roi_without_anchors(mesh))
        editor.execute(c);
    editor.finish();
    ASSERT_NE(editor.problem(), "");
    editor.execute({{"type", "camera"}, {"yaw", 10}});  // changes nothing of the problem
    EXPECT_NE(editor.problem(), "");
    editor.execute({{"type", "clear_roi"}});  // the solve works again
    editor.finish();
    EXPECT_EQ(editor.problem(), "");
    EXPECT_FALSE(editor.commands().back().contains("failed"));
    ASSERT_TRUE(editor.undo());  // the state with the problem has it again
    EXPECT_NE(editor.problem(), "");
}

TEST(Editor, membrane_then_parameterization_without_waiting_keeps_both_as_a_replay_does) {
    const Mesh mesh = icosphere(3);
    const std::vector<std::vector<CommandJson>> orders = {
        {{{"type", "membrane"}, {"count", 20}, {"seed", 2}},
         {{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 7}}},
        {{{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 7}},
         {{"type", "membrane"}, {"count", 20}, {"seed", 2}}}};
    for (const auto& commands : orders) {
        Editor hurried(mesh), waiting(mesh);
        for (const CommandJson& c : commands)
            hurried.execute(c);
        hurried.finish();
        EXPECT_EQ(replay_into(waiting, commands), "");
        EXPECT_EQ(hurried.take_error(), "");
        const Document& h = hurried.document();
        const Document& w = waiting.document();
        ASSERT_TRUE(h.positions && h.uv) << commands[0]["type"];
        ASSERT_TRUE(h.membrane_fixed);
        EXPECT_EQ(h.membrane_fixed->size(), 20u);
        EXPECT_EQ(*h.positions, *w.positions);
        EXPECT_EQ(*h.uv, *w.uv);
        EXPECT_GT((*h.positions - mesh.positions()).cwiseAbs().maxCoeff(), 1e-3);
    }
}

TEST(Editor, a_distortion_field_asked_for_while_the_uvs_are_computed_shows_the_new_uvs) {
    const Mesh mesh = grid(8, 8);
    const CommandJson param = {{"type", "parameterize"}, {"method", "harmonic"}};
    const CommandJson field = {{"type", "show_field"}, {"field", "distortion"}};
    const CommandJson circle = {
        {"type", "parameterize"}, {"method", "harmonic"}, {"boundary", "circle"}};
    // Asked for right after the uvs, asked for first, and the uvs changed under a shown field.
    const std::vector<std::vector<CommandJson>> orders = {
        {param, field}, {field, param}, {param, field, circle}};
    for (const auto& commands : orders) {
        Editor hurried(mesh), waiting(mesh);
        for (const CommandJson& c : commands)
            hurried.execute(c);
        hurried.finish();
        EXPECT_EQ(replay_into(waiting, commands), "");
        EXPECT_EQ(hurried.take_error(), "");
        const Document& h = hurried.document();
        const Document& w = waiting.document();
        ASSERT_TRUE(h.uv && w.uv);
        EXPECT_EQ(*h.uv, *w.uv);
        ASSERT_TRUE(w.field_values) << commands.size() << " commands, " << commands[0]["type"];
        ASSERT_TRUE(h.field_values) << commands.size() << " commands, " << commands[0]["type"]
                                    << ": the field was computed without the uvs";
        EXPECT_EQ(*h.field_values, *w.field_values);
        EXPECT_GT(h.field_values->maxCoeff(), 0.0) << "a square boundary distorts the corners";
    }
}

TEST(Editor, a_job_posted_right_after_a_move_uses_the_moved_positions) {
    const Mesh mesh = icosphere(3);
    std::vector<CommandJson> commands = drag_session(mesh);
    commands.push_back({{"type", "show_field"}, {"field", "mean_curvature"}});
    commands.push_back({{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 3}});
    Editor hurried(mesh), waiting(mesh);
    for (const CommandJson& c : commands)
        hurried.execute(c);
    hurried.finish();
    EXPECT_EQ(replay_into(waiting, commands), "");
    ASSERT_TRUE(hurried.document().field_values && hurried.document().uv);
    EXPECT_EQ(*hurried.document().field_values, *waiting.document().field_values);
    EXPECT_EQ(*hurried.document().uv, *waiting.document().uv);
    EXPECT_EQ(*hurried.document().positions, *waiting.document().positions);
    // The field is the moved shape's, not the rest pose's.
    Mesh moved = mesh;
    ASSERT_TRUE(hurried.undo());
    moved.set_positions(*hurried.document().positions);
    EXPECT_EQ(*hurried.document().field_values, mean_curvature(moved));
    EXPECT_GT((moved.positions() - mesh.positions()).cwiseAbs().maxCoeff(), 0.1);
}

TEST(Editor, a_failing_job_is_reported_and_recorded_and_the_editor_is_not_busy_forever) {
    const Mesh mesh = two_spheres();
    Editor editor(mesh);
    const CommandJson p = {{"type", "parameterize"}, {"method", "lscm"}, {"vertex", 0}};
    editor.execute(p);
    editor.finish();
    EXPECT_FALSE(editor.busy());
    const std::string error = editor.take_error();
    EXPECT_NE(error, "");
    EXPECT_EQ(editor.problem(), error);
    EXPECT_FALSE(editor.document().uv);
    ASSERT_EQ(editor.commands().size(), 1u);
    EXPECT_EQ(editor.commands()[0]["failed"], error);
    Editor replayed(mesh);
    EXPECT_EQ(replay_into(replayed, editor.commands()), "");
    Editor strict(mesh);
    EXPECT_EQ(replay_into(strict, {p}), "command 0: " + error);
}

TEST(Editor, display_only_field_changes_do_not_recompute_the_field) {
    const Mesh mesh = icosphere(2);
    Editor editor(mesh);
    editor.execute({{"type", "show_field"}, {"field", "eigenvector"}, {"index", 3}});
    editor.finish();
    EXPECT_EQ(editor.field_computations(), 1);
    ASSERT_TRUE(editor.document().field_values);
    const auto values = editor.document().field_values;
    for (const CommandJson& c : std::vector<CommandJson>{
             {{"type", "show_field"}, {"field", "eigenvector"}, {"colormap", "coolwarm"}},
             {{"type", "show_field"}, {"field", "eigenvector"}, {"range", "percentile"}},
             {{"type", "show_field"}, {"field", "eigenvector"}, {"percentile", 5.0}},
             {{"type", "show_field"},
              {"field", "eigenvector"},
              {"range", "manual"},
              {"min", -0.1},
              {"max", 0.2}},
             {{"type", "set_view"}, {"wireframe", true}}}) {
        editor.execute(c);
        editor.finish();
    }
    EXPECT_EQ(editor.field_computations(), 1);
    EXPECT_EQ(editor.document().field_values, values);  // the same array, shown differently
    EXPECT_EQ(editor.document().field.colormap, Colormap::Coolwarm);
    editor.execute({{"type", "show_field"}, {"field", "eigenvector"}, {"index", 4}});
    editor.finish();
    EXPECT_EQ(editor.field_computations(), 2);
    EXPECT_NE(*editor.document().field_values, *values);
}

TEST(Editor, clearing_the_anchors_returns_to_the_rest_pose_so_the_next_one_does_not_jump) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    for (const CommandJson& c : drag_session(mesh))
        editor.execute(c);
    editor.finish();
    ASSERT_GT((editor.display_positions() - mesh.positions()).cwiseAbs().maxCoeff(), 0.05);
    editor.execute({{"type", "clear_anchors"}});
    editor.finish();
    const MatrixXd cleared = editor.display_positions();
    EXPECT_EQ(cleared, mesh.positions());
    editor.execute({{"type", "add_anchor"}, {"vertex", 50}, {"kind", "handle"}});
    editor.finish();
    EXPECT_LT((editor.display_positions() - cleared).cwiseAbs().maxCoeff(),
              1e-9 * mesh.bounding_box_diagonal());
    // The same when the last anchor is removed one by one.
    editor.execute({{"type", "move_anchor"}, {"vertex", 50}, {"position", {2.0, 0.0, 0.0}}});
    editor.execute({{"type", "remove_anchor"}, {"vertex", 50}});
    editor.finish();
    EXPECT_EQ(editor.display_positions(), mesh.positions());
}

TEST(Editor, apply_shape_as_rest_keeps_the_shape_and_deforms_from_it_undoably) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    std::vector<CommandJson> commands = drag_session(mesh);
    commands.push_back({{"type", "apply_shape_as_rest"}});
    commands.push_back({{"type", "clear_anchors"}});
    commands.push_back({{"type", "add_anchor"}, {"vertex", 10}, {"kind", "fixed"}});
    commands.push_back({{"type", "add_anchor"}, {"vertex", 200}, {"kind", "handle"}});
    for (size_t i = 0; i < 3; ++i)
        editor.execute(commands[i]);
    editor.finish();
    const MatrixXd shape = editor.display_positions();
    editor.execute(commands[3]);
    editor.finish();
    EXPECT_EQ(editor.display_positions(), shape);  // nothing moves
    editor.execute(commands[4]);
    editor.finish();
    EXPECT_EQ(editor.display_positions(), shape);  // the rest pose is the shape now
    for (size_t i = 5; i < commands.size(); ++i)
        editor.execute(commands[i]);
    const Vector3d target = shape.row(200).transpose() + Vector3d(0, 0.25, 0);
    commands.push_back(
        {{"type", "move_anchor"}, {"vertex", 200}, {"position", editor_point(target)}});
    editor.execute(commands.back());
    editor.finish();
    // The least-squares solution on the applied rest pose (a new factorization, not the
    // cached one of the old rest pose with the same anchors).
    Mesh applied = mesh;
    applied.set_positions(shape);
    MatrixXd T(2, 3);
    T.row(0) = shape.row(10);
    T.row(1) = target.transpose();
    const MatrixXd expected = least_squares_editing(applied, {10, 200}, T);
    const MatrixXd after = editor.display_positions();
    EXPECT_LT((after - expected).cwiseAbs().maxCoeff(), 1e-10);

    // Undo back past the apply: the original rest pose again.
    for (int i = 0; i < 5; ++i)
        ASSERT_TRUE(editor.undo());
    editor.finish();
    EXPECT_EQ(editor.display_positions(), shape);
    EXPECT_FALSE(editor.document().rest_positions);
    ASSERT_TRUE(editor.undo());
    editor.execute({{"type", "clear_anchors"}});
    editor.finish();
    EXPECT_EQ(editor.display_positions(), mesh.positions());
    ASSERT_TRUE(editor.undo());
    // Redo is gone after a new command; replay the whole session instead, bit for bit.
    Editor replayed(mesh);
    EXPECT_EQ(replay_into(replayed, commands), "");
    EXPECT_EQ(replayed.display_positions(), after);
}

namespace {

// A solver that blocks every solve until the test hands it a token: a slow solver, but
// deterministic (no sleeps).
struct Gate {
    std::mutex mutex;
    std::condition_variable changed;
    int tokens = 0, entered = 0, solved = 0;
    void give() {
        std::lock_guard lock(mutex);
        ++tokens;
        changed.notify_all();
    }
    bool wait_for(const std::function<bool()>& done) {
        std::unique_lock lock(mutex);
        return changed.wait_for(lock, std::chrono::seconds(60), done);
    }
};

struct GatedSolver : PreparedSolver {
    GatedSolver(const Mesh& mesh, std::shared_ptr<Gate> gate)
        : rest(mesh.positions()), gate(gate) {}
    MatrixXd solve(const MatrixXd& targets, const MatrixXd*, const SolveValues&) override {
        std::unique_lock lock(gate->mutex);
        ++gate->entered;
        gate->changed.notify_all();
        gate->changed.wait(lock, [&] { return gate->tokens > 0; });
        --gate->tokens;
        ++gate->solved;
        gate->changed.notify_all();
        MatrixXd V = rest;
        V.rowwise() += targets.row(targets.rows() - 1);
        return V;
    }
    MatrixXd rest;
    std::shared_ptr<Gate> gate;
};

struct GatedFactory : SolverFactory {
    GatedFactory(const Mesh& mesh, std::shared_ptr<Gate> gate) : mesh(mesh), gate(gate) {}
    std::unique_ptr<PreparedSolver> prepare(const StructureKey&,
                                            const std::atomic<bool>&) override {
        return std::make_unique<GatedSolver>(mesh, gate);
    }
    Mesh mesh;
    std::shared_ptr<Gate> gate;
};

}  // namespace

TEST(Editor, a_slow_solver_still_shows_the_drag_the_newest_finished_preview_wins) {
    const Mesh mesh = icosphere(2);
    auto gate = std::make_shared<Gate>();
    Editor editor(mesh, {}, {}, std::make_unique<GatedFactory>(mesh, gate));
    editor.execute({{"type", "add_anchor"}, {"vertex", 5}, {"kind", "handle"}});
    gate->give();
    editor.finish();
    ASSERT_EQ(gate->solved, 1);
    // Each move is posted while the previous one is still solving (as on a 1 s ARAP solve
    // with a 16 ms frame): the newest posted is never finished when a frame looks.
    const auto move = [&](int i) { editor.preview_move(5, Vector3d(0.01 * i, 0, 0)); };
    move(0);
    ASSERT_TRUE(gate->wait_for([&] { return gate->entered == 2; }));
    int shown = 0;
    auto last = editor.display_positions_shared();
    for (int i = 1; i <= 30; ++i) {
        move(i);
        gate->give();  // the solve of move i - 1 ends; the worker takes move i
        ASSERT_TRUE(
            gate->wait_for([&] { return gate->solved == i + 1 && gate->entered == i + 2; }));
        editor.poll();
        if (editor.display_positions_shared() != last) {
            ++shown;
            last = editor.display_positions_shared();
            EXPECT_NEAR(editor.display_positions()(0, 0) - mesh.positions()(0, 0), 0.01 * (i - 1),
                        1e-12);
        }
    }
    EXPECT_GE(shown, 10) << "of 30 moves";
    gate->give();
    editor.finish();
}

TEST(Editor, undo_memory_is_bounded_by_its_budget_and_the_session_keeps_every_command) {
    const Mesh mesh = bar(6);
    const int top = mesh.num_vertices() - 1;
    Editor editor(mesh);
    editor.execute({{"type", "set_constraints"}, {"live", false}});
    editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    editor.execute({{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
    const size_t start = editor.history_bytes();
    const size_t budget = size_t(1) << 20;
    const int n = 100000;
    Vector3d target;
    for (int i = 0; i < n; ++i) {
        target = Vector3d(mesh.positions().row(top)) + Vector3d(1e-5 * i, 0, 0);
        editor.execute(
            {{"type", "move_anchor"}, {"vertex", top}, {"position", editor_point(target)}});
        if (i % 10000 == 0) {
            editor.execute({{"type", "update"}});
            editor.finish();
        }
        if (i == 1000) {
            // Without a budget every step is kept, and costs bytes; then the budget holds.
            EXPECT_GT(editor.history_bytes(), start + 1000 * sizeof(Document));
            EXPECT_EQ(editor.dropped_steps(), 0u);
            editor.set_history_budget(budget);
        }
        if (i >= 1000)
            ASSERT_LE(editor.history_bytes(), budget);
    }
    EXPECT_GT(editor.dropped_steps(), 90000u);
    EXPECT_NE(editor.take_message().find("dropped"), std::string::npos);
    EXPECT_EQ(editor.commands().size(), size_t(3 + n + n / 10000));
    editor.execute({{"type", "update"}});
    editor.finish();
    MatrixXd T(2, 3);
    T.row(0) = mesh.positions().row(0);
    T.row(1) = target.transpose();
    const MatrixXd expected = least_squares_editing(mesh, {0, top}, T);
    EXPECT_LT((editor.display_positions() - expected).cwiseAbs().maxCoeff(), 1e-10);
    // The steps kept still undo and redo exactly.
    const MatrixXd last = editor.display_positions();
    ASSERT_TRUE(editor.undo());
    ASSERT_TRUE(editor.undo());
    ASSERT_TRUE(editor.redo());
    ASSERT_TRUE(editor.redo());
    EXPECT_EQ(editor.display_positions(), last);
}
