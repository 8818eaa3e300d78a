// What answers a drag through the Editor and its SolveService (engine/edit/solve_path.h): each
// published result's path and how its structure was had, counted by the SolveService, as the
// bench's editor-path rows and `lapedit replay`'s report.json show them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "engine/edit/deformers.h"
#include "engine/edit/editor.h"
#include "engine/geometry/linalg/system_correction.h"
#include "engine/geometry/mesh/shapes.h"

using namespace lapedit;
using nlohmann::json;

namespace {

json point(const Vector3d& p) {
    return {p.x(), p.y(), p.z()};
}

// Posts a preview by `post` and polls until it shows (previews coalesce: waiting for each one
// makes every preview a result of its own).
template <class Post>
void preview_and_wait(Editor& editor, Post&& post) {
    const auto before = editor.display_positions_shared();
    post();
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
        editor.poll();
        const auto shown = editor.display_positions_shared();
        if (editor.previewing() && shown && shown != before)
            return;
        ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60))
            << "a preview did not land";
        std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
}

void run(Editor& editor, const json& command) {
    editor.execute(command);
    editor.finish();
    ASSERT_EQ(editor.take_error(), "");
}

}  // namespace

TEST(DragPaths, a_least_squares_drag_is_counted_by_path_and_structure) {
    const Mesh mesh = bar(20);
    const int n = mesh.num_vertices();
    Editor editor(mesh);
    const std::vector<int> fixed = {0, 1, 2};
    const int handle = n - 1;
    for (const int v : fixed)
        run(editor, {{"type", "add_anchor"}, {"vertex", v}, {"kind", "fixed"}});
    run(editor, {{"type", "add_anchor"}, {"vertex", handle}, {"kind", "handle"}});
    const SolvePathCounts added = editor.solve_path_counts();
    EXPECT_EQ(added.commits(StructurePath::Prepared), 1);
    EXPECT_EQ(added.commits(StructurePath::Corrected), 3);
    EXPECT_EQ(added.commits(SolvePath::Basis) + added.commits(SolvePath::OffsetSolve), 4);
    EXPECT_EQ(editor.prepare_count(), 1);

    const Vector3d start = mesh.positions().row(handle).transpose();
    const int moves = 12;
    Vector3d target = start;
    for (int i = 1; i <= moves; ++i) {
        target = start + Vector3d(0, 0.02 * i, 0);
        preview_and_wait(editor, [&] { editor.preview_move(handle, target); });
    }
    run(editor, {{"type", "move_anchor"}, {"vertex", handle}, {"position", point(target)}});
    const SolvePathCounts dragged = editor.solve_path_counts() - added;
    // Each preview adds the handle's column to the last frame (the commit's, then the
    // previous preview's); the release is the full product.
    EXPECT_EQ(dragged.previews(SolvePath::Incremental), moves);
    EXPECT_EQ(dragged.previews(StructurePath::Cached), moves);
    EXPECT_EQ(dragged.commits(SolvePath::Basis), 1);
    EXPECT_EQ(dragged.commits(StructurePath::Cached), 1);
    EXPECT_EQ(editor.last_path(), SolvePath::Basis);
    EXPECT_EQ(editor.last_structure(), StructurePath::Cached);

    // Moving a fixed anchor solves the offset once, then the basis answers again.
    const SolvePathCounts before = editor.solve_path_counts();
    const Vector3d f0 = mesh.positions().row(0).transpose();
    preview_and_wait(editor, [&] { editor.preview_moves({0}, {f0 + Vector3d(0, 0.1, 0)}); });
    preview_and_wait(editor, [&] { editor.preview_move(handle, start); });
    const SolvePathCounts moved = editor.solve_path_counts() - before;
    // The second preview has the document's fixed anchors again: the offset once more.
    EXPECT_EQ(moved.previews(SolvePath::OffsetSolve), 2);
    EXPECT_EQ(moved.previews(SolvePath::Incremental), 0);
}

TEST(DragPaths, arap_previews_and_commits_are_iterations) {
    const Mesh mesh = bar(10);
    const int top = mesh.num_vertices() - 1;
    Editor editor(mesh);
    run(editor, {{"type", "set_method"}, {"method", "arap"}, {"iterations", 3}});
    run(editor, {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    run(editor, {{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
    const SolvePathCounts added = editor.solve_path_counts();
    EXPECT_EQ(added.commits(StructurePath::Prepared), 1);
    EXPECT_EQ(added.commits(StructurePath::Corrected), 1);
    const Vector3d start = mesh.positions().row(top).transpose();
    for (int i = 1; i <= 3; ++i)
        preview_and_wait(editor,
                         [&] { editor.preview_move(top, start + Vector3d(0.1 * i, 0, 0)); });
    const SolvePathCounts dragged = editor.solve_path_counts() - added;
    EXPECT_EQ(dragged.previews(SolvePath::Iterations), 3);
    EXPECT_EQ(editor.last_path(), SolvePath::Iterations);
}

// Previews are the last frame plus the moved columns: close to the full product for the same
// targets (a commit of them in another Editor), and the commit at the release is bitwise the
// commit of an Editor that saw no previews (what replay gives).
TEST(DragPaths, incremental_previews_match_the_full_product_and_the_commit_is_replays) {
    const Mesh mesh = bar(30);
    const int n = mesh.num_vertices();
    const double diagonal = mesh.bounding_box_diagonal();
    for (const bool hard : {false, true}) {
        SCOPED_TRACE(hard ? "hard" : "least squares");
        DeformSettings settings;
        settings.hard = hard;
        const std::vector<json> anchors = {
            {{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}},
            {{"type", "add_anchor"}, {"vertex", 1}, {"kind", "fixed"}},
            {{"type", "add_anchor"}, {"vertex", n / 2}, {"kind", "handle"}},
            {{"type", "add_anchor"}, {"vertex", n - 1}, {"kind", "handle"}},
            {{"type", "add_group"},
             {"vertices", {n - 2, n - 3, n - 4, n - 5, n - 6, n - 7}},
             {"kind", "handle"}}};
        Editor dragged(mesh, settings), full(mesh, settings), replayed(mesh, settings);
        for (const json& c : anchors) {
            run(dragged, c);
            run(replayed, c);
            run(full, c);
        }
        const Vector3d start = mesh.positions().row(n / 2).transpose();
        double worst = 0;
        Vector3d target = start;
        for (int i = 1; i <= 30; ++i) {
            target = start + Vector3d(0.01 * i, 0.03 * i, -0.02 * i);
            preview_and_wait(dragged, [&] { dragged.preview_move(n / 2, target); });
            run(full, {{"type", "move_anchor"}, {"vertex", n / 2}, {"position", point(target)}});
            worst = std::max(
                worst,
                (dragged.display_positions() - *full.document().positions).cwiseAbs().maxCoeff());
        }
        EXPECT_LT(worst, 1e-13 * diagonal);
        EXPECT_EQ(dragged.solve_path_counts().previews(SolvePath::Incremental), 30);
        const json release = {
            {"type", "move_anchor"}, {"vertex", n / 2}, {"position", point(target)}};
        run(dragged, release);
        run(replayed, release);
        EXPECT_EQ(*dragged.document().positions, *replayed.document().positions);
        EXPECT_EQ(*dragged.document().positions, *full.document().positions);
        // The group's affine map moves its four columns.
        const int id = dragged.document().groups.back().id;
        Affine34d affine = Affine34d::Identity();
        for (int i = 1; i <= 5; ++i) {
            affine(1, 3) = 0.05 * i;
            affine(0, 1) = 0.01 * i;
            preview_and_wait(dragged, [&] { dragged.preview_group(id, affine); });
        }
        EXPECT_EQ(dragged.solve_path_counts().previews(SolvePath::Incremental), 35);
        json rows = json::array();
        for (int r = 0; r < 3; ++r)
            rows.push_back({affine(r, 0), affine(r, 1), affine(r, 2), affine(r, 3)});
        const json transform = {{"type", "transform_group"}, {"group", id}, {"matrix", rows}};
        const MatrixXd preview = dragged.display_positions();
        run(dragged, transform);
        run(replayed, transform);
        EXPECT_EQ(*dragged.document().positions, *replayed.document().positions);
        EXPECT_LT((preview - *dragged.document().positions).cwiseAbs().maxCoeff(),
                  1e-13 * diagonal);
    }
}

// Anchors added one by one past the correction's bound (kMaxChangedAnchors) twice: the
// structure's factorization is made in the background and swapped in, never prepared on the
// worker's path after the first anchor; the result is a fresh preparation's within rounding,
// the same bits in two replays (each command waited for, whenever the background work ends).
// Commands that come at once (interactive) take over at the same anchors too (their fixed
// anchors' targets differ: an anchor added before the last result landed holds the vertex
// where it was then).
TEST(DragPaths, anchors_past_the_correction_bound_swap_in_a_background_factorization) {
    const Mesh mesh = bar(40);
    const int n = mesh.num_vertices();
    const int count = 2 * kMaxChangedAnchors + 6;
    ASSERT_GT(n, 2 * count);
    for (const bool hard : {false, true}) {
        SCOPED_TRACE(hard ? "hard" : "least squares");
        DeformSettings settings;
        settings.hard = hard;
        std::vector<json> commands;
        for (int i = 0; i < count; ++i) {
            const int v = (i * 2) % n;
            const Vector3d p = mesh.positions().row(v).transpose();
            // Every third anchor a handle moved off its rest position, so the shape bends.
            const bool handle = i % 3 == 2;
            json c = {{"type", "add_anchor"}, {"vertex", v}, {"kind", handle ? "handle" : "fixed"}};
            if (handle)
                c["position"] = point(p + Vector3d(0.05 * std::sin(i), 0.1, 0));
            commands.push_back(c);
        }
        Editor interactive(mesh, settings), replayed(mesh, settings), again(mesh, settings);
        for (const json& c : commands) {
            interactive.execute(c);
            interactive.poll();
            run(replayed, c);
        }
        for (const json& c : commands) {
            run(again, c);
            std::this_thread::sleep_for(std::chrono::microseconds(200));  // other timings
        }
        interactive.finish();
        ASSERT_EQ(interactive.take_error(), "");
        for (Editor* e : {&interactive, &replayed, &again}) {
            EXPECT_EQ(e->prepare_count(), 1);
            const SolvePathCounts paths = e->solve_path_counts();
            EXPECT_EQ(paths.commits(StructurePath::Prepared), 1);
            EXPECT_GE(paths.commits(StructurePath::Swapped), 2);
            EXPECT_EQ(paths.commits(StructurePath::Prepared) +
                          paths.commits(StructurePath::Corrected) +
                          paths.commits(StructurePath::Swapped),
                      count);
        }
        EXPECT_EQ(*again.document().positions, *replayed.document().positions);
        const Document& doc = replayed.document();
        const MatrixXd fresh =
            run_editing(mesh, structure_key(doc), anchor_targets(doc, mesh.positions()),
                        make_solve_values(doc.deform));
        const double moved = (fresh - mesh.positions()).cwiseAbs().maxCoeff();
        EXPECT_GT(moved, 0.01);
        EXPECT_LT((*doc.positions - fresh).cwiseAbs().maxCoeff(),
                  1e-10 * mesh.bounding_box_diagonal());
    }
}
