// Region constraints (groups): a group of k vertices is exactly k single anchors at A p_j + c,
// for every method, checked against `lap -anchor`; every group command validates, undoes,
// redoes and survives a session's save and replay.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editor.h"
#include "engine/edit/groups.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/selection.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using nlohmann::json;

//! The vertices of `mesh` within 5% of its length from its top end (z largest), or bottom end.
std::vector<int> cap(const Mesh& mesh, bool top) {
    const VectorXd z = mesh.positions().col(2);
    const double lo = z.minCoeff(), hi = z.maxCoeff(), margin = 0.05 * (hi - lo);
    std::vector<int> ids;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (top ? z[v] > hi - margin : z[v] < lo + margin)
            ids.push_back(v);
    }
    return ids;
}

std::string exact(double x) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    return buffer;
}

struct Case {
    const char* name;
    const char* method;
    bool hard = false;
    bool roi = false;
};

class GroupsAgainstLap : public ::testing::TestWithParam<Case> {};

TEST_P(GroupsAgainstLap, a_group_is_its_vertices_as_single_anchors) {
    const Case c = GetParam();
    const std::string dir = test::temp_dir();
    const Mesh mesh = bar(8);
    write_mesh(mesh, dir + "/bar.off");
    const std::vector<int> top = cap(mesh, true), bottom = cap(mesh, false);
    ASSERT_GE(top.size(), 4u);
    ASSERT_GE(bottom.size(), 4u);
    const int center = top[0];
    const double radius = 1.5;

    Editor editor(mesh);
    editor.execute({{"type", "set_constraints"}, {"live", false}, {"hard", c.hard}});
    editor.execute({{"type", "set_method"}, {"method", c.method}});
    // ROI methods take only handles inside the region, as `lap -roi` does.
    if (c.roi)
        editor.execute({{"type", "roi_set"}, {"vertices", vertices_within(mesh, center, radius)}});
    else
        editor.execute({{"type", "add_group"}, {"vertices", bottom}, {"kind", "fixed"}});
    editor.execute({{"type", "add_group"}, {"vertices", top}, {"kind", "handle"}});
    const int handle = editor.document().groups.back().id;
    editor.execute({{"type", "transform_group"},
                    {"group", handle},
                    {"translate", {0.3, -0.2, 0.5}},
                    {"rotate", {{"axis", {1, 0.5, 0}}, {"degrees", 60}}},
                    {"scale", 0.8}});
    editor.execute({{"type", "update"}});
    editor.finish();

    std::vector<std::string> args = {"-batch",       "-input_mesh",    dir + "/bar.off",
                                     "-output_mesh", dir + "/out.off", "-cotangent",
                                     "-method",      c.method};
    if (c.hard)
        args.push_back("-hard");
    if (c.roi) {
        args.insert(args.end(), {"-roi", std::to_string(center), exact(radius)});
    }
    for (const Anchor& a : constraint_anchors(editor.document(), mesh.positions())) {
        args.insert(args.end(), {"-anchor", std::to_string(a.vertex), exact(a.target.x()),
                                 exact(a.target.y()), exact(a.target.z())});
    }
    const test::LapRun run = test::lap_cli(args);
    ASSERT_EQ(run.code, 0) << run.err;
    const Mesh expected = read_mesh(dir + "/out.off");
    const double diagonal = mesh.bounding_box_diagonal();
    EXPECT_LE((editor.display_positions() - expected.positions()).cwiseAbs().maxCoeff(),
              1e-10 * diagonal);
    EXPECT_GT((expected.positions() - mesh.positions()).norm(), 0.1 * diagonal) << "no motion";
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, GroupsAgainstLap,
                         ::testing::Values(Case{"least_squares", "laplacian"},
                                           Case{"hard", "laplacian", true},
                                           Case{"least_squares_roi", "laplacian", false, true},
                                           Case{"bilaplacian", "bilaplacian"},
                                           Case{"bilaplacian_roi", "bilaplacian", false, true},
                                           Case{"arap", "arap"},
                                           Case{"arap_roi", "arap", false, true}),
                         [](const auto& info) { return std::string(info.param.name); });

// The same shape, not the same bits: the handle group moves by its 4 affine basis columns
// (the map fitted from its targets), the single anchors by one column each.
TEST(Groups, a_group_and_single_anchors_at_its_targets_give_the_same_shape) {
    const Mesh mesh = bar(6);
    const std::vector<int> top = cap(mesh, true), bottom = cap(mesh, false);
    Editor grouped(mesh), single(mesh);
    grouped.execute({{"type", "add_group"}, {"vertices", bottom}, {"kind", "fixed"}});
    grouped.execute({{"type", "add_group"}, {"vertices", top}, {"kind", "handle"}});
    grouped.execute({{"type", "transform_group"},
                     {"group", 1},
                     {"rotate", {{"axis", {0, 1, 0}}, {"degrees", 90}}}});
    grouped.finish();
    // Single anchors in the order the expansion lists them: the same structure key and targets.
    for (const Anchor& a : constraint_anchors(grouped.document(), mesh.positions())) {
        single.execute({{"type", "add_anchor"},
                        {"vertex", a.vertex},
                        {"kind", a.kind == AnchorKind::Fixed ? "fixed" : "handle"},
                        {"position", {a.target.x(), a.target.y(), a.target.z()}}});
    }
    single.finish();
    EXPECT_NE(structure_key(grouped.document()).anchor_blocks,
              structure_key(single.document()).anchor_blocks);
    const MatrixXd& a = grouped.display_positions();
    const MatrixXd& b = single.display_positions();
    EXPECT_LE((a - b).norm(), 1e-10 * b.norm());
    EXPECT_GT((b - mesh.positions()).norm(), 0.1) << "no motion";
}

// A handle group drags through its 4 affine basis columns (however many vertices it has), a
// fixed group folds into the offset, and the result is the method's direct solve of the
// expanded anchors; changing which anchors move rebuilds only the basis (no factorization).
TEST(Groups, a_handle_group_drags_through_four_basis_columns_equal_to_the_direct_solve) {
    const Mesh mesh = bar(8);
    const std::vector<int> top = cap(mesh, true), bottom = cap(mesh, false);
    ASSERT_GT(top.size(), 4u);
    for (const bool hard : {false, true}) {
        Document doc;
        apply_command(mesh, {{"type", "set_constraints"}, {"hard", hard}}, doc);
        apply_command(mesh, {{"type", "add_group"}, {"vertices", bottom}, {"kind", "fixed"}}, doc);
        apply_command(mesh, {{"type", "add_group"}, {"vertices", top}, {"kind", "handle"}}, doc);
        const StructureKey key = structure_key(doc);
        ASSERT_EQ(key.anchor_blocks.size(), bottom.size() + top.size());
        for (size_t i = 0; i < key.anchor_blocks.size(); ++i)  // fixed, then one region
            EXPECT_EQ(key.anchor_blocks[i], i < bottom.size() ? -1 : 0) << i;

        auto rest = std::make_shared<const Mesh>(mesh);
        SolveService service(make_deformer_factory(rest), nullptr);
        // The direct solve: the same anchors, no basis blocks, through the method's own solve
        // (anchor targets that are no group's map make every frame solve).
        StructureKey direct_key = key;
        direct_key.anchor_blocks.clear();
        const std::unique_ptr<PreparedSolver> direct = prepare_editing(mesh, direct_key);
        const double diagonal = mesh.bounding_box_diagonal();
        for (int frame = 1; frame <= 3; ++frame) {
            apply_command(mesh,
                          {{"type", "transform_group"},
                           {"group", doc.groups.back().id},
                           {"translate", {0.1 * frame, -0.05 * frame, 0.2}},
                           {"rotate", {{"axis", {1, 0.5, 0}}, {"degrees", 20 * frame}}},
                           {"scale", 1.0 - 0.05 * frame}},
                          doc);
            const MatrixXd T = anchor_targets(doc, mesh.positions());
            const auto result = service.wait(service.post(key, T));
            ASSERT_TRUE(result && result->error.empty()) << (result ? result->error : "");
            const MatrixXd expected = direct->solve(T, nullptr, {});
            EXPECT_LE((result->positions - expected).norm(), 1e-10 * expected.norm())
                << "frame " << frame << (hard ? " hard" : " soft");
            EXPECT_GT((expected - mesh.positions()).norm(), 0.1 * diagonal) << "no motion";
        }
        EXPECT_EQ(service.prepare_count(), 1);
        // The handle group turned fixed: the same factorization, only the basis rebuilt.
        StructureKey all_fixed = key;
        std::fill(all_fixed.anchor_blocks.begin(), all_fixed.anchor_blocks.end(), -1);
        const MatrixXd T = anchor_targets(doc, mesh.positions());
        const auto fixed = service.wait(service.post(all_fixed, T));
        ASSERT_TRUE(fixed && fixed->error.empty());
        EXPECT_EQ(service.prepare_count(), 1);
        EXPECT_EQ(service.adopt_count(), 1);
        const MatrixXd expected = direct->solve(T, nullptr, {});
        EXPECT_LE((fixed->positions - expected).norm(), 1e-10 * expected.norm());
    }
}

TEST(Groups, the_convenience_form_scales_then_rotates_about_the_pivot_then_translates) {
    const Mesh mesh = grid(2, 2);
    Document doc;
    apply_command(mesh, {{"type", "add_group"}, {"vertices", {0, 1, 3}}, {"kind", "handle"}}, doc);
    EXPECT_EQ(doc.groups[0].name, "handle 0");
    apply_command(mesh,
                  {{"type", "transform_group"},
                   {"group", 0},
                   {"translate", {1, 2, 3}},
                   {"rotate", {{"axis", {0, 0, 2}}, {"degrees", 90}}},
                   {"scale", {2, 3, 4}},
                   {"pivot", {1, 0, 0}}},
                  doc);
    // (x, y, z) -> scale about the pivot: (1 + 2(x-1), 3y, 4z); rotate 90° about z through the
    // pivot: (1 - 3y, 2(x-1), 4z); translate: (2 - 3y, 2x, 4z + 3).
    const Affine34d& m = doc.groups[0].affine;
    for (const Vector3d p : {Vector3d(0, 0, 0), Vector3d(0.5, 1, 2), Vector3d(-1, 3, 1)}) {
        const Vector3d expected(2 - 3 * p.y(), 2 * p.x(), 4 * p.z() + 3);
        EXPECT_LT((apply_affine(m, p) - expected).norm(), 1e-14) << p.transpose();
    }
    // The default pivot is the rest centroid: a rotation keeps it in place.
    apply_command(mesh,
                  {{"type", "transform_group"},
                   {"group", 0},
                   {"rotate", {{"axis", {1, 1, 0}}, {"degrees", 33}}}},
                  doc);
    const Vector3d c = group_rest_centroid(doc.groups[0], mesh.positions());
    EXPECT_LT((apply_affine(doc.groups[0].affine, c) - c).norm(), 1e-14);
    // The matrix form replaces the map.
    apply_command(mesh,
                  {{"type", "transform_group"},
                   {"group", 0},
                   {"matrix", {{1, 0, 0, 5}, {0, 1, 0, 6}, {0, 0, 1, 7}}}},
                  doc);
    EXPECT_EQ(doc.groups[0].affine.col(3), Vector3d(5, 6, 7));
    EXPECT_EQ(doc.groups[0].affine.leftCols<3>(), Eigen::Matrix3d::Identity());
}

TEST(Groups, decompose_affine_reads_back_what_compose_made) {
    const Vector3d pivot(0.2, -1, 3);
    const Affine34d m =
        compose_affine(Vector3d(1, -2, 0.5), Vector3d(1, 2, 3), 47, Vector3d(2, 0.5, 1.5), pivot);
    const AffineParts p = decompose_affine(m, pivot);
    EXPECT_LT((p.translate - Vector3d(1, -2, 0.5)).norm(), 1e-12);
    EXPECT_NEAR(p.degrees, 47, 1e-10);
    EXPECT_LT((p.axis - Vector3d(1, 2, 3).normalized()).norm(), 1e-10);
    EXPECT_LT((p.scale - Vector3d(2, 0.5, 1.5)).norm(), 1e-10);
    const Affine34d back = compose_affine(p.translate, p.axis, p.degrees, p.scale, pivot);
    EXPECT_LT((back - m).cwiseAbs().maxCoeff(), 1e-12);
}

std::string error_of(const Mesh& mesh, const json& command, Document& doc) {
    const Document before = doc;
    try {
        apply_command(mesh, command, doc);
    } catch (const InvalidInputException& e) {
        EXPECT_EQ(doc.groups.size(), before.groups.size());
        EXPECT_EQ(doc.next_group_id, before.next_group_id);
        EXPECT_EQ(doc.selection, before.selection);
        if (!doc.groups.empty())
            EXPECT_EQ(doc.groups[0].affine, before.groups[0].affine);
        return e.what();
    }
    ADD_FAILURE() << "accepted " << command.dump();
    return "";
}

bool contains(const std::string& s, const std::string& part) {
    if (s.find(part) == std::string::npos) {
        ADD_FAILURE() << "\"" << s << "\" does not name \"" << part << "\"";
        return false;
    }
    return true;
}

TEST(Groups, bad_group_commands_are_named_and_change_nothing) {
    const Mesh mesh = icosphere(1);
    Document doc;
    apply_command(mesh, {{"type", "add_group"}, {"vertices", {1, 2}}, {"kind", "handle"}}, doc);
    apply_command(mesh, {{"type", "add_anchor"}, {"vertex", 5}, {"kind", "fixed"}}, doc);
    const json bad[][2] = {
        {{{"type", "add_group"}, {"vertices", {3, 999}}, {"kind", "handle"}}, "vertex 999 is out"},
        {{{"type", "add_group"}, {"vertices", {3, 4, 3}}, {"kind", "fixed"}}, "3 is listed twice"},
        {{{"type", "add_group"}, {"vertices", json::array()}, {"kind", "fixed"}}, "not be empty"},
        {{{"type", "add_group"}, {"vertices", {3, 2}}, {"kind", "fixed"}}, "2 is in group 0"},
        {{{"type", "add_group"}, {"vertices", {5}}, {"kind", "fixed"}}, "5 is already anchored"},
        {{{"type", "add_group"}, {"vertices", {3}}, {"kind", "loose"}}, "must be one of"},
        {{{"type", "add_anchor"}, {"vertex", 1}, {"kind", "fixed"}}, "1 is in group 0"},
        {{{"type", "transform_group"}, {"group", 7}, {"translate", {1, 0, 0}}}, "no group 7"},
        {{{"type", "transform_group"}, {"group", 0}}, "missing \"matrix\""},
        {{{"type", "transform_group"}, {"group", 0}, {"translate", {1, 0}}}, "[x, y, z]"},
        {{{"type", "transform_group"}, {"group", 0}, {"translate", {1, 0, std::nan("")}}},
         "finite"},
        {{{"type", "transform_group"},
          {"group", 0},
          {"rotate", {{"axis", {0, 0, 0}}, {"degrees", 10}}}},
         "axis must not be zero"},
        {{{"type", "transform_group"},
          {"group", 0},
          {"rotate", {{"axis", {0, 0, 1}}, {"degrees", 10}, {"radians", 1}}}},
         "unknown argument \"radians\""},
        {{{"type", "transform_group"}, {"group", 0}, {"scale", 0}}, "must not be zero"},
        {{{"type", "transform_group"}, {"group", 0}, {"scale", {1, 1}}}, "[x, y, z]"},
        {{{"type", "transform_group"}, {"group", 0}, {"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}}}},
         "three rows"},
        {{{"type", "transform_group"},
          {"group", 0},
          {"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, std::nan("")}}}},
         "finite numbers"},
        {{{"type", "transform_group"},
          {"group", 0},
          {"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}}},
          {"translate", {1, 0, 0}}},
         "not both"},
        {{{"type", "remove_group"}, {"group", -1}}, "no group -1"},
        {{{"type", "set_group"}, {"group", 0}, {"colour", {2, 0, 0}}}, "[0, 1]"},
        {{{"type", "set_anchor"}, {"vertex", 6}, {"kind", "fixed"}}, "6 is not anchored"},
        {{{"type", "select"}, {"vertices", {4, 4}}}, "4 is listed twice"},
        {{{"type", "select"}, {"vertices", {-3}}}, "-3 is out of range"},
    };
    for (const auto& [command, message] : bad)
        contains(error_of(mesh, command, doc), message.get<std::string>());
}

//! What a group command changes, compared field by field.
void expect_same_groups(const Document& a, const Document& b) {
    ASSERT_EQ(a.groups.size(), b.groups.size());
    for (size_t i = 0; i < a.groups.size(); ++i) {
        EXPECT_EQ(a.groups[i].id, b.groups[i].id);
        EXPECT_EQ(a.groups[i].name, b.groups[i].name);
        EXPECT_EQ(a.groups[i].kind, b.groups[i].kind);
        EXPECT_EQ(a.groups[i].vertices, b.groups[i].vertices);
        EXPECT_EQ(a.groups[i].affine, b.groups[i].affine);
        EXPECT_EQ(a.groups[i].colour, b.groups[i].colour);
        EXPECT_EQ(a.groups[i].shown, b.groups[i].shown);
    }
    EXPECT_EQ(a.next_group_id, b.next_group_id);
    EXPECT_EQ(a.selection, b.selection);
    ASSERT_EQ(a.anchors.size(), b.anchors.size());
    for (size_t i = 0; i < a.anchors.size(); ++i)
        EXPECT_EQ(a.anchors[i].kind, b.anchors[i].kind);
}

std::vector<json> every_group_command(const Mesh& mesh) {
    return {
        {{"type", "select"}, {"vertices", cap(mesh, false)}},
        {{"type", "add_group"}, {"vertices", cap(mesh, false)}, {"kind", "fixed"}},
        {{"type", "add_group"},
         {"vertices", cap(mesh, true)},
         {"kind", "handle"},
         {"name", "hand"}},
        {{"type", "transform_group"},
         {"group", 1},
         {"rotate", {{"axis", {1, 0, 0}}, {"degrees", 45}}},
         {"translate", {0, 0.5, 0}}},
        {{"type", "set_group"}, {"group", 1}, {"name", "tip"}, {"colour", {0, 1, 0}}},
        {{"type", "set_group"}, {"group", 0}, {"kind", "handle"}, {"shown", false}},
        {{"type", "add_anchor"}, {"vertex", 30}, {"kind", "handle"}},
        {{"type", "set_anchor"}, {"vertex", 30}, {"kind", "fixed"}},
        {{"type", "transform_group"},
         {"group", 0},
         {"matrix", {{1, 0, 0, 0.1}, {0, 1, 0, 0}, {0, 0, 1, 0}}}},
        {{"type", "remove_group"}, {"group", 0}},
        {{"type", "select"}, {"vertices", json::array()}},
    };
}

TEST(Groups, every_group_command_undoes_and_redoes) {
    const Mesh mesh = bar(6);
    Editor editor(mesh);
    for (const json& c : every_group_command(mesh)) {
        editor.finish();
        const Document before = editor.document();
        const MatrixXd before_positions = editor.display_positions();
        editor.execute(c);
        editor.finish();
        const Document after = editor.document();
        const MatrixXd after_positions = editor.display_positions();
        ASSERT_TRUE(editor.undo()) << c.dump();
        editor.finish();
        expect_same_groups(editor.document(), before);
        EXPECT_EQ(editor.display_positions(), before_positions) << c.dump();
        ASSERT_TRUE(editor.redo());
        editor.finish();
        expect_same_groups(editor.document(), after);
        EXPECT_EQ(editor.display_positions(), after_positions) << c.dump();
    }
    EXPECT_EQ(editor.document().groups.size(), 1u);
    EXPECT_EQ(editor.document().groups[0].name, "tip");
    EXPECT_EQ(editor.document().groups[0].id, 1) << "ids are not reused or renumbered";
}

TEST(Groups, group_commands_round_trip_through_save_and_replay) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = bar(6);
    write_mesh(mesh, dir + "/bar.off");
    Editor editor(mesh);
    editor.execute({{"type", "set_method"}, {"method", "arap"}});
    for (const json& c : every_group_command(mesh))
        editor.execute(c);
    editor.finish();
    MeshReference ref;
    ref.path = "bar.off";
    save_session(record_session(editor, ref), dir + "/s.json");

    const Session loaded = load_session(dir + "/s.json");
    EXPECT_EQ(loaded.commands.size(), every_group_command(mesh).size() + 1);
    Editor replayed(read_mesh(resolve_mesh_path(loaded, dir + "/s.json")), loaded.settings);
    for (const CommandJson& c : loaded.commands)
        replayed.execute(c);
    replayed.finish();
    expect_same_groups(replayed.document(), editor.document());
    EXPECT_LE((replayed.display_positions() - editor.display_positions()).cwiseAbs().maxCoeff(),
              1e-12 * mesh.bounding_box_diagonal());
    EXPECT_GT((editor.display_positions() - mesh.positions()).norm(), 0.1) << "nothing moved";
}

TEST(Groups, a_group_preview_solves_without_committing) {
    const Mesh mesh = bar(6);
    Editor editor(mesh);
    editor.execute({{"type", "add_group"}, {"vertices", cap(mesh, false)}, {"kind", "fixed"}});
    editor.execute({{"type", "add_group"}, {"vertices", cap(mesh, true)}, {"kind", "handle"}});
    editor.finish();
    const Affine34d moved = compose_affine(Vector3d(0, 1, 0), Vector3d::UnitX(), 30,
                                           Vector3d::Ones(), Vector3d::Zero());
    editor.preview_group(1, moved);
    // The preview arrives from the worker: wait for it (bounded, so a lost preview fails).
    for (int i = 0; i < 20000 && !editor.previewing(); ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        editor.poll();
    }
    ASSERT_TRUE(editor.previewing());
    EXPECT_EQ(editor.document().groups[1].affine, Affine34d::Identity()) << "not committed";
    const int tip = cap(mesh, true)[0];
    EXPECT_LT(
        (row3(editor.display_positions(), tip) - apply_affine(moved, row3(mesh.positions(), tip)))
            .norm(),
        0.05);
}

// ---- selections over the connectivity ------------------------------------------------------

TEST(Selection, grow_and_shrink_by_one_ring_on_a_grid) {
    const Mesh mesh = grid(6, 6);  // vertex (i, j) is j * 7 + i
    const auto id = [](int i, int j) { return j * 7 + i; };
    const std::vector<int> one = {id(3, 3)};
    const std::vector<int> ring = grow_selection(mesh, one);
    // The grid's diagonals run one way: (i, j) touches (i±1, j), (i, j±1), (i+1, j+1), (i-1, j-1).
    std::vector<int> expected = {id(3, 3), id(2, 3), id(4, 3), id(3, 2),
                                 id(3, 4), id(4, 4), id(2, 2)};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(ring, expected);
    EXPECT_EQ(shrink_selection(mesh, ring), one);
    EXPECT_TRUE(shrink_selection(mesh, one).empty());
    const std::vector<int> two = grow_selection(mesh, ring);
    EXPECT_EQ(shrink_selection(mesh, two), ring);
    EXPECT_EQ(invert_selection(mesh, invert_selection(mesh, ring)), ring);
    EXPECT_EQ(invert_selection(mesh, ring).size() + ring.size(), 49u);
}

TEST(Selection, the_connected_part_stays_inside_the_region_and_its_components) {
    // Two grids side by side: two components.
    const Mesh a = grid(2, 2);
    MatrixXd V(2 * a.num_vertices(), 3);
    V << a.positions(), a.positions().rowwise() + Eigen::RowVector3d(5, 0, 0);
    MatrixXi F(2 * a.num_faces(), 3);
    F << a.faces(), a.faces().array() + a.num_vertices();
    const Mesh two(V, F);
    std::vector<int> first(9);
    for (int v = 0; v < 9; ++v)
        first[v] = v;
    EXPECT_EQ(connected_part(two, {}, {4}), first);
    // A region with two pieces inside one component: only the piece of the seed.
    const std::vector<int> region = {0, 1, 2, 6, 7, 8};  // bottom and top rows of the 3x3 grid
    EXPECT_EQ(connected_part(two, region, {7}), (std::vector<int>{6, 7, 8}));
    EXPECT_TRUE(connected_part(two, region, {4}).empty()) << "a seed outside reaches nothing";
    EXPECT_EQ(combine_selection({1, 3}, {3, 2, 2}, SelectOp::Add), (std::vector<int>{1, 2, 3}));
    EXPECT_EQ(combine_selection({1, 3}, {3, 5}, SelectOp::Remove), (std::vector<int>{1}));
    EXPECT_EQ(combine_selection({1, 3}, {5, 4}, SelectOp::Set), (std::vector<int>{4, 5}));
}

TEST(Groups, the_armadillo_demo_session_is_valid_for_its_mesh) {
    const std::string path = test::source_path("assets/sessions/armadillo_arm.json");
    const Session session = load_session(path);
    const std::string mesh_path = resolve_mesh_path(session, path);
    const Mesh mesh = read_mesh(mesh_path);
    EXPECT_NO_THROW(check_session_mesh(session, mesh, mesh_path, false));
    EXPECT_NO_THROW(validate_session_commands(session, mesh));
    Document doc;
    for (const CommandJson& c : session.commands)
        apply_command(mesh, c, doc);
    ASSERT_EQ(doc.groups.size(), 2u);
    EXPECT_EQ(doc.groups[0].kind, AnchorKind::Fixed);
    EXPECT_EQ(doc.groups[1].kind, AnchorKind::Handle);
    EXPECT_NE(doc.groups[1].affine, Affine34d::Identity());
}

}  // namespace
}  // namespace lapedit
