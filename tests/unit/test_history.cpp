// The undo history stores what each command changed (engine/edit/history_delta.h): undo and
// redo of every command kind give the bits a replay of the prefix gives, and long sessions stay
// within a stated number of bytes (the history's own accounting, Editor::history_bytes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/edit/history_delta.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using nlohmann::json;

namespace {

json history_point(const Vector3d& p) {
    return {p.x(), p.y(), p.z()};
}

// Every command type at least once, on bar(6) (vertex 0 at one end, the last at the other).
std::vector<CommandJson> every_kind(const Mesh& mesh) {
    const int top = mesh.num_vertices() - 1;
    const Vector3d p_top = mesh.positions().row(top).transpose();
    std::vector<int> lower, upper, middle;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const double z = mesh.positions()(v, 2);
        (z < 0.6 ? lower : z > 5.4 ? upper : middle).push_back(v);
    }
    // The ROI holds both anchors (0 and top) and the first half of the bar; the brush adds
    // the rest.
    const int n = mesh.num_vertices();
    std::vector<int> roi, rest;
    for (int v = 0; v < n; ++v)
        (v < n / 2 || v == top ? roi : rest).push_back(v);
    return {
        {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
        {{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}},
        {{"type", "move_anchor"},
         {"vertex", top},
         {"position", history_point(p_top + Vector3d(1, 0, 0))}},
        {{"type", "move_anchor"}, {"vertex", top}, {"position", {-0.0, 0.0, 6.0}}},
        {{"type", "set_anchor"}, {"vertex", top}, {"kind", "fixed"}},
        {{"type", "set_anchor"}, {"vertex", top}, {"kind", "handle"}},
        {{"type", "move_anchors"},
         {"vertices", {top, 0}},
         {"positions", {history_point(p_top + Vector3d(0.5, 0, 0)), {0.0, 0.0, -0.1}}}},
        {{"type", "set_weights"}, {"weights", "uniform"}},
        {{"type", "set_anchor_weight"}, {"weight", 3.0}},
        {{"type", "set_constraints"}, {"hard", true}},
        {{"type", "set_constraints"}, {"hard", false}, {"live", false}},
        {{"type", "move_anchor"},
         {"vertex", top},
         {"position", history_point(p_top + Vector3d(0, 1, 0))}},
        {{"type", "update"}},
        {{"type", "set_constraints"}, {"live", true}},
        {{"type", "select"}, {"vertices", lower}},
        {{"type", "add_group"}, {"vertices", {1, 2, 3}}, {"kind", "fixed"}, {"name", "foot"}},
        {{"type", "transform_group"}, {"group", 0}, {"translate", {0.0, 0.1, 0.0}}},
        {{"type", "set_group"}, {"group", 0}, {"colour", {0.2, 0.3, 0.4}}, {"shown", false}},
        {{"type", "remove_group"}, {"group", 0}},
        {{"type", "roi_set"}, {"vertices", roi}},
        {{"type", "roi_paint"}, {"vertices", rest}},
        {{"type", "roi_paint"}, {"vertices", rest}, {"erase", true}},
        {{"type", "clear_roi"}},
        {{"type", "set_method"}, {"method", "bilaplacian"}},
        {{"type", "set_method"}, {"method", "arap"}, {"iterations", 3}},
        {{"type", "move_anchor"},
         {"vertex", top},
         {"position", history_point(p_top + Vector3d(1, 1, 0))}},
        {{"type", "apply_shape_as_rest"}},
        {{"type", "set_method"}, {"method", "laplacian"}},
        {{"type", "remove_anchor"}, {"vertex", 0}},
        {{"type", "paint_function"}, {"vertices", {0, 1, 2}}, {"value", 1.0}},
        {{"type", "paint_function"}, {"vertices", upper}, {"value", 0.0}},
        {{"type", "show_field"}, {"field", "function"}, {"colormap", "coolwarm"}},
        {{"type", "clear_function"}},
        {{"type", "show_field"}, {"field", "mean_curvature"}},
        {{"type", "clear_anchors"}},
        {{"type", "membrane"}, {"count", 12}, {"seed", 4}},
        {{"type", "parameterize"}, {"method", "lscm"}, {"vertex", 3}},
        {{"type", "show_field"}, {"field", "distortion"}},
        {{"type", "set_view"}, {"mode", "uv"}, {"checker", true}},
        {{"type", "camera"}, {"yaw", 10.0}, {"pitch", 5.0}},
        {{"type", "screenshot"}, {"name", "x.png"}},
        {{"type", "add_anchor"}, {"vertex", 5}, {"kind", "handle"}},
        {{"type", "reset"}},
        {{"type", "select"}, {"vertices", json::array()}},
    };
}

bool same_matrix(const std::shared_ptr<const MatrixXd>& a,
                 const std::shared_ptr<const MatrixXd>& b) {
    if (!a || !b)
        return !a && !b;
    return test::same_matrix_bits(*a, *b);
}

bool same_vector(const std::shared_ptr<const VectorXd>& a,
                 const std::shared_ptr<const VectorXd>& b) {
    if (!a || !b)
        return !a && !b;
    return a->size() == b->size() &&
           std::memcmp(a->data(), b->data(), sizeof(double) * a->size()) == 0;
}

// Everything of the document, bitwise (NaN painted values compare as bits too).
void expect_same(const Document& a, const Document& b, const std::string& where) {
    ASSERT_EQ(a.anchors.size(), b.anchors.size()) << where;
    for (size_t i = 0; i < a.anchors.size(); ++i) {
        EXPECT_EQ(a.anchors[i].vertex, b.anchors[i].vertex) << where;
        EXPECT_EQ(a.anchors[i].kind, b.anchors[i].kind) << where;
        EXPECT_EQ(
            std::memcmp(a.anchors[i].target.data(), b.anchors[i].target.data(), 3 * sizeof(double)),
            0)
            << where;
    }
    ASSERT_EQ(a.groups.size(), b.groups.size()) << where;
    for (size_t i = 0; i < a.groups.size(); ++i) {
        EXPECT_EQ(a.groups[i].id, b.groups[i].id) << where;
        EXPECT_EQ(a.groups[i].name, b.groups[i].name) << where;
        EXPECT_EQ(a.groups[i].vertices, b.groups[i].vertices) << where;
        EXPECT_EQ(a.groups[i].affine, b.groups[i].affine) << where;
        EXPECT_EQ(a.groups[i].colour, b.groups[i].colour) << where;
        EXPECT_EQ(a.groups[i].shown, b.groups[i].shown) << where;
    }
    EXPECT_EQ(a.next_group_id, b.next_group_id) << where;
    EXPECT_EQ(a.selection, b.selection) << where;
    EXPECT_EQ(a.roi, b.roi) << where;
    EXPECT_EQ(settings_to_json(a.deform), settings_to_json(b.deform)) << where;
    EXPECT_EQ(a.field.kind, b.field.kind) << where;
    EXPECT_EQ(a.field.colormap, b.field.colormap) << where;
    EXPECT_EQ(a.view.uv_view, b.view.uv_view) << where;
    EXPECT_EQ(a.view.checker, b.view.checker) << where;
    EXPECT_EQ(camera_to_json(a.camera), camera_to_json(b.camera)) << where;
    EXPECT_TRUE(same_matrix(a.positions, b.positions)) << where;
    EXPECT_TRUE(same_matrix(a.normals, b.normals)) << where;
    EXPECT_TRUE(same_matrix(a.rest_positions, b.rest_positions)) << where;
    EXPECT_EQ(a.rest_id, b.rest_id) << where;
    EXPECT_TRUE(same_matrix(a.uv, b.uv)) << where;
    EXPECT_TRUE(same_vector(a.function_values, b.function_values)) << where;
    EXPECT_TRUE(same_vector(a.field_values, b.field_values)) << where;
    EXPECT_EQ(static_cast<bool>(a.membrane_fixed), static_cast<bool>(b.membrane_fixed)) << where;
    if (a.membrane_fixed && b.membrane_fixed)
        EXPECT_EQ(*a.membrane_fixed, *b.membrane_fixed) << where;
}

// A replay of the first `k` commands, waiting for each as `lapedit replay` does.
Document replay_prefix(const Mesh& mesh, const std::vector<CommandJson>& commands, size_t k) {
    Editor editor(mesh);
    for (size_t i = 0; i < k; ++i) {
        editor.execute(commands[i]);
        editor.finish();
    }
    return editor.document();
}

}  // namespace

TEST(History, undo_and_redo_of_every_command_kind_give_the_bits_of_a_replayed_prefix) {
    const Mesh mesh = bar(6);
    const std::vector<CommandJson> commands = every_kind(mesh);
    std::vector<std::string> kinds;
    for (const CommandJson& c : commands)
        kinds.push_back(c["type"]);
    for (const std::string& t : command_types())
        EXPECT_NE(std::find(kinds.begin(), kinds.end(), t), kinds.end()) << t << " not covered";

    std::vector<Document> replayed;
    for (size_t k = 0; k <= commands.size(); ++k)
        replayed.push_back(replay_prefix(mesh, commands, k));

    Editor editor(mesh);
    for (const CommandJson& c : commands) {
        editor.execute(c);
        editor.finish();
    }
    EXPECT_EQ(editor.take_error(), "");
    expect_same(editor.document(), replayed.back(), "after every command");
    for (size_t k = commands.size(); k-- > 0;) {
        ASSERT_TRUE(editor.undo());
        editor.finish();
        expect_same(editor.document(), replayed[k], "undone to " + std::to_string(k));
    }
    EXPECT_FALSE(editor.undo());
    for (size_t k = 1; k <= commands.size(); ++k) {
        ASSERT_TRUE(editor.redo());
        editor.finish();
        expect_same(editor.document(), replayed[k], "redone to " + std::to_string(k));
    }
    // Back and forth in the middle, then a new command there: the redo steps go, the delta of
    // the new step is against the state it was made from.
    for (int i = 0; i < 20; ++i)
        ASSERT_TRUE(editor.undo());
    editor.execute({{"type", "camera"}, {"yaw", 1.0}});
    editor.finish();
    ASSERT_TRUE(editor.undo());
    expect_same(editor.document(), replayed[commands.size() - 20], "after a new branch");
}

TEST(History, deltas_restore_lists_bitwise_both_ways) {
    Document a, b;
    a.anchors = {{1, Vector3d(0.0, 1, 2), AnchorKind::Fixed}, {5, Vector3d(3, 4, 5)}};
    b = a;
    b.anchors[0].target.x() = -0.0;  // equal as a value, not as bits
    b.anchors.push_back({7, Vector3d(1, 1, 1)});
    b.selection = {1, 2, 3};
    a.roi = {4, 5, 6, 7};
    b.roi = {4, 7};
    const ListsDelta d = diff_lists(a, b);
    EXPECT_EQ(d.anchors.at, 0u);
    EXPECT_EQ(d.anchors.before.size(), 2u);  // the -0.0 is a change
    EXPECT_EQ(d.roi.at, 1u);
    EXPECT_EQ(d.roi.before, (std::vector<int>{5, 6}));
    EXPECT_TRUE(d.roi.after.empty());
    Document x = a;
    apply_forward(d, x);
    EXPECT_EQ(std::signbit(x.anchors[0].target.x()), true);
    EXPECT_EQ(x.anchors.size(), 3u);
    EXPECT_EQ(x.roi, b.roi);
    EXPECT_EQ(x.selection, b.selection);
    apply_backward(d, x);
    EXPECT_EQ(std::signbit(x.anchors[0].target.x()), false);
    EXPECT_EQ(x.anchors.size(), 2u);
    EXPECT_EQ(x.roi, a.roi);
    EXPECT_TRUE(x.selection.empty());
    // A move is one anchor each way, whatever the list's length.
    Document many;
    for (int v = 0; v < 1000; ++v)
        many.anchors.push_back({v, Vector3d::Zero()});
    Document moved = many;
    moved.anchors[500].target = Vector3d(1, 2, 3);
    const ListsDelta m = diff_lists(many, moved);
    EXPECT_EQ(m.anchors.before.size(), 1u);
    EXPECT_EQ(m.anchors.after.size(), 1u);
    EXPECT_LE(m.bytes(), 2 * sizeof(Anchor));
}

// The stated bound: a step costs its Entry (a fixed size, the Document's scalars and pointers),
// its command and what it changed, at most kStepBytes for these commands, whatever the length
// of the lists. (Before, every step copied the anchor list: 8000 add_anchor held 32 million
// anchors, 1.3 GB, past the 512 MB budget.)
constexpr size_t kStepBytes = 2048;

TEST(History, eight_thousand_add_anchors_cost_linear_bytes) {
    const Mesh mesh = icosphere(5);  // 10242 vertices
    Editor editor(mesh);
    editor.set_history_budget(size_t(-1));
    editor.execute({{"type", "set_constraints"}, {"live", false}});
    const size_t start = editor.history_bytes();
    const int n = 8000;
    for (int v = 0; v < n; ++v)
        editor.execute({{"type", "add_anchor"}, {"vertex", v}, {"kind", "handle"}});
    const size_t bytes = editor.history_bytes() - start;
    const size_t list = n * sizeof(Anchor);  // the present state's own list
    std::printf("8000 add_anchor: %zu bytes of history, %.0f per step (bound %zu)\n", bytes,
                double(bytes - list) / n, kStepBytes);
    EXPECT_LE(bytes, n * kStepBytes + list);
    EXPECT_EQ(editor.dropped_steps(), 0u);
    // And every step still undoes: back to no anchor, then all the way forward again.
    for (int i = 0; i < n; ++i)
        ASSERT_TRUE(editor.undo());
    EXPECT_TRUE(editor.document().anchors.empty());
    for (int i = 0; i < n; ++i)
        ASSERT_TRUE(editor.redo());
    ASSERT_EQ(editor.document().anchors.size(), size_t(n));
    EXPECT_EQ(editor.document().anchors[4321].vertex, 4321);
    EXPECT_EQ(editor.history_bytes() - start, bytes) << "undo and redo moved the bytes around";
}

TEST(History, a_hundred_thousand_command_session_stays_within_its_bound) {
    const Mesh mesh = icosphere(3);
    Editor editor(mesh);
    editor.set_history_budget(size_t(-1));
    editor.execute({{"type", "set_constraints"}, {"live", false}});
    for (int v = 0; v < 200; ++v)
        editor.execute({{"type", "add_anchor"}, {"vertex", v}, {"kind", "handle"}});
    const size_t start = editor.history_bytes();
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        const int v = i % 200;
        switch (i % 4) {
            case 0:
            case 1:
                editor.execute(
                    {{"type", "move_anchor"}, {"vertex", v}, {"position", {1e-6 * i, 0.0, 1.0}}});
                break;
            case 2:
                editor.execute({{"type", "set_anchor"},
                                {"vertex", v},
                                {"kind", i % 8 == 2 ? "fixed" : "handle"}});
                break;
            default:
                editor.execute({{"type", "select"}, {"vertices", {v, v + 200}}});
        }
    }
    const size_t bytes = editor.history_bytes() - start;
    std::printf("100000 commands over 200 anchors: %zu bytes, %.0f per step (bound %zu)\n", bytes,
                double(bytes) / n, kStepBytes);
    EXPECT_LE(bytes, n * kStepBytes);
    EXPECT_EQ(editor.dropped_steps(), 0u);
    // The last steps undo to the states they came from.
    const Document last = editor.document();
    for (int i = 0; i < 8; ++i)
        ASSERT_TRUE(editor.undo());
    for (int i = 0; i < 8; ++i)
        ASSERT_TRUE(editor.redo());
    expect_same(editor.document(), last, "8 undos and redos");
}
