// GUI smoke test: the real editor window under Xvfb opens a mesh, draws frames and writes its
// window (--window-shot) once idle, then quits by itself. The picture is checked for the
// layout the end-to-end test relies on: the side panel on the left, the 3D view below the menu
// bar's height and above the status bar, the mesh drawn in it.

#include <chrono>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/render/image_diff.h"
#include "tests/gui/gui_driver.h"
#include "tests/gui/gui_layout.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using test::Millis;
using test::WindowLayout;

constexpr int kWidth = 1100, kHeight = 720;

bool dark(const std::uint8_t* p) {
    return p[0] < 90 && p[1] < 90 && p[2] < 90;
}

void check_window_shot(const std::string& mesh) {
    const std::string dir = test::temp_dir();
    const std::string shot = dir + "/window.png";
    const auto start = std::chrono::steady_clock::now();
    test::Process app({test::lapedit_binary(), mesh, "--window-shot=" + shot, "--no-autosave",
                       "--window-size=" + std::to_string(kWidth) + "x" + std::to_string(kHeight)},
                      {"LAPEDIT_STATE_DIR=" + dir + "/state"}, dir, dir + "/lapedit.out",
                      dir + "/lapedit.err");
    const std::optional<int> rc = app.wait_for_exit(Millis(60000));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(rc) << "lapedit did not quit within 60 s of --window-shot\n" << app.describe();
    ASSERT_EQ(*rc, 0) << app.describe();
    std::cout << "  " << fs::path(mesh).filename().string() << ": window shot after " << seconds
              << " s\n";
    ASSERT_TRUE(fs::exists(shot)) << app.describe();

    const Image image = read_image(shot);
    ASSERT_EQ(image.width, kWidth);
    ASSERT_EQ(image.height, kHeight);
    const WindowLayout layout{kWidth, kHeight};
    const Image view = test::viewport_of(image, layout);

    // The 3D view: white background around a shaded mesh in the middle.
    EXPECT_FALSE(is_uniform(view));
    const test::Coverage mesh = test::coverage(view);
    const int area = view.width * view.height;
    EXPECT_GT(mesh.count, area / 50) << "the mesh should cover a good part of the view";
    EXPECT_LT(mesh.count, area * 9 / 10) << "the background should show around the mesh";
    EXPECT_GT(count_colors(view), 100) << "a shaded mesh has many colours";
    // Framed: the mesh's box is about centred in the view and inside it.
    EXPECT_GT(mesh.x0, 0);
    EXPECT_GT(mesh.y0, 0);
    EXPECT_LT(mesh.x1, view.width - 1);
    EXPECT_LT(mesh.y1, view.height - 1);
    EXPECT_NEAR((mesh.x0 + mesh.x1) / 2.0, view.width / 2.0, view.width / 8.0);
    EXPECT_NEAR((mesh.y0 + mesh.y1) / 2.0, view.height / 2.0, view.height / 8.0);

    // The view's edges, from the picture: background just inside each edge (near the corners,
    // where the framed mesh never is), the window's menu bar, side panel and status bar just
    // outside.
    const int right = kWidth - 1, bottom = layout.viewport_y() + layout.viewport_height();
    for (const int x : {layout.viewport_x() + 3, right - 3}) {
        EXPECT_TRUE(test::is_background(image.pixel(x, layout.viewport_y()))) << x;
        EXPECT_FALSE(test::is_background(image.pixel(x, layout.viewport_y() - 1)))
            << x << ": menu bar row";
        EXPECT_TRUE(test::is_background(image.pixel(x, bottom - 1))) << x;
        EXPECT_FALSE(test::is_background(image.pixel(x, bottom))) << x << ": status bar row";
    }
    for (const int y : {layout.viewport_y() + 3, bottom - 4}) {
        EXPECT_TRUE(test::is_background(image.pixel(layout.viewport_x(), y))) << y;
        EXPECT_FALSE(test::is_background(image.pixel(layout.viewport_x() - 1, y)))
            << y << ": side panel edge";
    }
    // The side panel: a dark window with blue section headers and light text on them.
    const Image panel = test::crop(image, 0, 0, layout.viewport_x(), kHeight);
    EXPECT_TRUE(dark(panel.pixel(panel.width / 2, kHeight * 3 / 4)));
    int header = 0, text = 0;
    for (int y = 0; y < panel.height; ++y) {
        for (int x = 0; x < panel.width; ++x) {
            const std::uint8_t* p = panel.pixel(x, y);
            header += p[2] > p[0] + 30;
            text += p[0] > 200 && p[1] > 200 && p[2] > 200;
        }
    }
    EXPECT_GT(header, 20 * panel.width) << "the side panel should show its section headers";
    EXPECT_GT(text, 200) << "the side panel should show text";
}

TEST(GuiSmoke, the_window_shows_the_bar) {
    check_window_shot(test::source_path("assets/meshes/bar.off"));
}

TEST(GuiSmoke, the_window_shows_a_cgal_mesh) {
    check_window_shot(test::cgal_mesh_path("homer.off"));
}

}  // namespace
}  // namespace lapedit
