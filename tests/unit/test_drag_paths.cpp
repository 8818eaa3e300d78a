// What answers a drag through the Editor and its SolveService (engine/edit/solve_path.h): each
// published result's path and how its structure was had, counted by the SolveService, as the
// bench's editor-path rows and `lapedit replay`'s report.json show them.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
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
    EXPECT_EQ(dragged.previews(SolvePath::Basis), moves);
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
    EXPECT_EQ(moved.previews(SolvePath::Basis), 0);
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
