// A quad mesh in the real editor window under Xvfb: Z turns the wireframe on, and the window's
// picture shows the quads' sides and none of the diagonals of their fan triangles. The same
// grid opened as triangles (the same fan, face for face) shows its diagonals where the quads
// show surface, so the pixels read here do see a diagonal when one is drawn.
//
// Where the lines are comes from the camera the editor starts with (document_camera on the
// rest pose, as editor_window.h computes it for the bar) and the window layout.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/editor.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/render/camera.h"
#include "engine/scene/document_scene.h"
#include "tests/gui/editor_window.h"
#include "tests/gui/gui_driver.h"
#include "tests/gui/gui_layout.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using test::EditorWindow;
using test::View;

constexpr int kCells = 4;

// The darkest red channel within one pixel of window position w (a 1-pixel line may round to
// either neighbour).
int darkest_near(const Image& image, const Eigen::Vector2i& w) {
    int darkest = 255;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            darkest = std::min<int>(darkest, image.pixel(w.x() + dx, w.y() + dy)[0]);
    return darkest;
}

struct Lines {
    int sides_drawn = 0, sides = 0;
    int diagonals_drawn = 0, diagonals = 0;
};

// The grid's cells are [i/n, (i+1)/n] × [j/n, (j+1)/n]; the fan diagonal of cell (i, j) runs
// from its corner (i, j) to (i+1, j+1). Samples: each cell's sides at a third and two thirds,
// its fan diagonal at 0.3 … 0.7 of its length. A sample is a line where it is darker than the
// cell's surface away from every line (antialiased 1-pixel lines can be light).
Lines read_lines(const Image& shot, const View& view) {
    const double h = 1.0 / kCells;
    const auto at = [&](double x, double y) { return view.to_window(Vector3d(x, y, 0.0)); };
    Lines l;
    for (int i = 0; i < kCells; ++i) {
        for (int j = 0; j < kCells; ++j) {
            const double x0 = i * h, y0 = j * h;
            const Eigen::Vector2i off = at(x0 + 0.8 * h, y0 + 0.2 * h);
            EXPECT_FALSE(test::is_background(shot.pixel(off.x(), off.y()))) << i << " " << j;
            const int surface = darkest_near(shot, off);
            EXPECT_GT(surface, 100) << "the surface, not a line, at cell " << i << " " << j;
            const auto line = [&](const Eigen::Vector2i& w) {
                return darkest_near(shot, w) < surface - 10;
            };
            for (const double s : {1.0 / 3, 2.0 / 3}) {
                for (const Eigen::Vector2i w : {at(x0 + s * h, y0), at(x0, y0 + s * h)}) {
                    ++l.sides;
                    l.sides_drawn += line(w);
                }
            }
            for (const double t : {0.3, 0.4, 0.5, 0.6, 0.7}) {
                ++l.diagonals;
                l.diagonals_drawn += line(at(x0 + t * h, y0 + t * h));
            }
        }
    }
    return l;
}

// Opens `mesh_path` in the editor, presses Z, and reads the lines of the window shot.
Lines wireframe_of(const std::string& dir, const std::string& mesh_path) {
    std::filesystem::create_directories(dir);
    const Mesh rest = read_mesh(mesh_path);
    View view;
    const Editor editor(rest);
    view.camera = document_camera(editor.document(), rest.positions(), view.layout.viewport_width(),
                                  view.layout.viewport_height());
    EditorWindow s(dir, mesh_path);
    Lines lines;
    try {
        s.open();
        s.move_to({view.layout.viewport_x() + 10, view.layout.viewport_y() + 10});
        const Lines before = read_lines(s.window_shot(), view);
        EXPECT_EQ(before.sides_drawn, 0) << "no wireframe before Z";
        s.tap("z");
        lines = read_lines(s.window_shot(), view);
    } catch (const std::exception& e) {
        ADD_FAILURE() << e.what() << "\n" << s.app().describe();
    }
    return lines;  // the editor is killed with `s` (its unsaved view change asks nothing)
}

void write_grid(const std::string& path, bool quads) {
    const double h = 1.0;
    write_mesh(quads ? quad_grid(kCells, kCells, h, h) : grid(kCells, kCells, h, h), path);
}

TEST(PolygonGui, the_wireframe_of_a_quad_mesh_has_no_diagonals) {
    const std::string dir = test::temp_dir();
    write_grid(dir + "/quads.off", true);
    write_grid(dir + "/triangles.off", false);
    ASSERT_TRUE(read_mesh(dir + "/quads.off").has_polygons());
    ASSERT_EQ(read_mesh(dir + "/quads.off").faces(), read_mesh(dir + "/triangles.off").faces());

    const Lines q = wireframe_of(dir + "/q", dir + "/quads.off");
    std::cout << "  quads: " << q.sides_drawn << " of " << q.sides << " side samples drawn, "
              << q.diagonals_drawn << " of " << q.diagonals << " diagonal samples\n";
    EXPECT_EQ(q.sides_drawn, q.sides) << "every quad side is drawn";
    EXPECT_EQ(q.diagonals_drawn, 0) << "no fan diagonal is drawn";

    const Lines t = wireframe_of(dir + "/t", dir + "/triangles.off");
    std::cout << "  triangles: " << t.sides_drawn << " of " << t.sides << " side samples drawn, "
              << t.diagonals_drawn << " of " << t.diagonals << " diagonal samples\n";
    EXPECT_EQ(t.sides_drawn, t.sides);
    EXPECT_EQ(t.diagonals_drawn, t.diagonals) << "the triangles' diagonals are drawn";
}

}  // namespace
}  // namespace lapedit
