// Picking, the brushes and the selection tools on polygon meshes, through a headless Dear ImGui
// context as tests/unit/test_ui_tools.cpp drives them on triangle meshes: a click picks the
// nearest corner of the clicked polygon (not of its fan triangle), the screen brushes and the
// box take exactly the visible vertices under them, the geodesic brush's disks do not depend on
// which way the fan's diagonals run. The expected vertices are computed here by brute force.
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <imgui.h>

#include "engine/edit/editor.h"
#include "engine/edit/selection.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/render/picking.h"
#include "tests/unit/imgui_support.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {
namespace {

using Eigen::Vector2d;

constexpr double kToolViewX = 330, kToolViewY = 20;
constexpr int kToolViewW = 950, kToolViewH = 780;

// The first hit of a ray over the faces F, none around `skip` (-1: all), by brute force.
struct Hit {
    double t;
    int face;
};
std::optional<Hit> first_hit(const MatrixXd& V, const MatrixXi& F, const Ray& ray, int skip) {
    std::optional<Hit> best;
    for (int f = 0; f < F.rows(); ++f) {
        if (F(f, 0) == skip || F(f, 1) == skip || F(f, 2) == skip)
            continue;
        const Vector3d a = row3(V, F(f, 0)), e1 = row3(V, F(f, 1)) - a, e2 = row3(V, F(f, 2)) - a;
        const Vector3d p = ray.direction.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-14)
            continue;
        const Vector3d s = ray.origin - a, q = s.cross(e1);
        const double u = s.dot(p) / det, w = ray.direction.dot(q) / det;
        if (u < 0 || w < 0 || u + w > 1)
            continue;
        const double t = e2.dot(q) / det;
        if (t >= 0 && (!best || t < best->t))
            best = Hit{t, f};
    }
    return best;
}

struct ToolInput {
    Vector2d mouse{-1e6, -1e6};
    bool left = false, right = false;
};

class PolygonTools : public ::testing::Test {
protected:
    explicit PolygonTools(Mesh mesh) : editor_(std::move(mesh)), picker_(editor_.rest()) {
        ctx_ = test::create_headless_imgui(1280, 800);
        view_.viewport_x = kToolViewX;
        view_.viewport_y = kToolViewY;
        view_.pixel_scale = 1.0f;
        view_.viewport_width = kToolViewW;
        view_.viewport_height = kToolViewH;
        ui_.camera.set_viewport(kToolViewW, kToolViewH);
        const MatrixXd& V = editor_.rest().positions();
        view_.bbox_diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
        view_.pick = [this](double x, double y) {
            return picker_.pick(ui_.camera.ray_through_pixel(x, y));
        };
        ui_.camera.fit_to_points(V);
        ui_.camera.orbit(37, 23);  // oblique: nothing lines up with the grid
        frame({});
    }
    ~PolygonTools() override { ImGui::DestroyContext(ctx_); }

    UiActions frame(const ToolInput& in) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(static_cast<float>(in.mouse.x()), static_cast<float>(in.mouse.y()));
        io.MouseDown[0] = in.left;
        io.MouseDown[1] = in.right;
        ImGui::NewFrame();
        UiActions out;
        viewport_tools(view_, ui_, out);
        ImGui::Render();
        return out;
    }
    // Press at `from`, move to `to` in `steps` frames, release: the commands of the gesture.
    UiActions gesture(const Vector2d& from, const Vector2d& to, int steps) {
        ToolInput in;
        in.mouse = from;
        frame(in);
        in.left = true;
        UiActions all = frame(in);
        for (int i = 1; i <= steps; ++i) {
            in.mouse = from + (to - from) * (static_cast<double>(i) / steps);
            frame(in);
        }
        in.left = false;
        const UiActions up = frame(in);
        all.commands.insert(all.commands.end(), up.commands.begin(), up.commands.end());
        return all;
    }
    Vector2d window_of(const Vector2d& p) const { return {kToolViewX + p.x(), kToolViewY + p.y()}; }
    Vector2d pixel_of(const Vector3d& p) const { return ui_.camera.project(p).head<2>(); }
    // What the tools see for a window position: ImGui::NewFrame floors the mouse position.
    Vector2d seen(const Vector2d& w) const {
        return view_.to_viewport(std::floor(static_cast<float>(w.x())),
                                 std::floor(static_cast<float>(w.y())));
    }
    const MatrixXd& V() const { return editor_.rest().positions(); }
    std::vector<int> vertices_of(const Command& c) const {
        return command_to_json(c)["vertices"].get<std::vector<int>>();
    }
    // Vertices whose projection passes `inside` and that no face other than their own hides.
    std::vector<int> visible_where(const std::function<bool(const Vector2d&)>& inside) const {
        std::vector<int> ids;
        const Camera& camera = ui_.camera;
        for (int v = 0; v < V().rows(); ++v) {
            const Vector3d q = camera.project(row3(V(), v));
            if (q.z() < 0 || q.z() > 1 || !inside(q.head<2>()))
                continue;
            const Ray ray{camera.eye(), (row3(V(), v) - camera.eye()).normalized()};
            const auto hit = first_hit(V(), editor_.rest().faces(), ray, v);
            if (!hit || hit->t >= (row3(V(), v) - camera.eye()).norm() - 1e-4 * view_.bbox_diagonal)
                ids.push_back(v);
        }
        return ids;
    }

    ImGuiContext* ctx_ = nullptr;
    Editor editor_;
    Picker picker_;
    UiState ui_;
    EditorView view_{editor_};
};

// A quad grid whose interior vertices are moved in its plane so the quads are skewed: the fan
// triangle under the cursor is often nearer to another corner of the quad than to its own.
Mesh tools_skewed_quad_grid() {
    Mesh mesh = quad_grid(6, 6);
    MatrixXd V = mesh.positions();
    for (int v = 0; v < V.rows(); ++v) {
        const double x = V(v, 0), y = V(v, 1);
        if (x > 1e-9 && x < 1 - 1e-9 && y > 1e-9 && y < 1 - 1e-9) {
            V(v, 0) += 0.06 * std::sin(17.0 * v);
            V(v, 1) += 0.06 * std::cos(11.0 * v);
        }
    }
    mesh.set_positions(V);
    return mesh;
}

class QuadGridTools : public PolygonTools {
protected:
    QuadGridTools() : PolygonTools(tools_skewed_quad_grid()) {}
};

class QuadSphereTools : public PolygonTools {
protected:
    QuadSphereTools() : PolygonTools(quad_sphere(16)) {}
};

TEST(PolygonPicking, a_hit_names_the_nearest_corner_of_the_polygon) {
    // A convex quad whose fan triangle (0, 1, 2) passes close to corner 3.
    MatrixXd V(4, 3);
    V << 0, 0, 0, 2, -2, 0, 2, 0, 0, 1, 0.1, 0;
    const Mesh quad = polygon_mesh(V, {0, 4}, {0, 1, 2, 3});
    const Ray ray{Vector3d(1.0, -0.05, 1.0), Vector3d(0, 0, -1)};
    const auto hit = Picker(quad).pick(ray);
    ASSERT_TRUE(hit);
    EXPECT_EQ(quad.faces().row(hit->face), Eigen::RowVector3i(0, 1, 2)) << "the first triangle";
    EXPECT_EQ(hit->vertex, 3);
    // The triangles alone name a corner of the triangle.
    const auto fan = Picker(quad.positions(), quad.faces()).pick(ray);
    ASSERT_TRUE(fan);
    EXPECT_NE(fan->vertex, 3);
    // A refit keeps the polygons.
    Picker refitted(quad);
    refitted.refit(quad.positions() * 1.0);
    EXPECT_EQ(refitted.pick(ray)->vertex, 3);
}

TEST_F(QuadGridTools, a_click_picks_the_nearest_corner_of_the_clicked_quad) {
    const PolygonFaces& P = editor_.rest().polygons();
    const MatrixXi& F = editor_.rest().faces();
    int clicks = 0, off_fan = 0;
    // Clicks on a lattice of points inside every third quad (bilinear in its corners).
    for (int p = 0; p < P.num_polygons(); p += 3) {
        const std::span<const int> c = P.polygon(p);
        for (const double s : {0.2, 0.35, 0.5, 0.65, 0.8}) {
            for (const double r : {0.2, 0.35, 0.5, 0.65, 0.8}) {
                const Vector3d point = (1 - s) * (1 - r) * row3(V(), c[0]) +
                                       s * (1 - r) * row3(V(), c[1]) + s * r * row3(V(), c[2]) +
                                       (1 - s) * r * row3(V(), c[3]);
                const Vector2d w = window_of(pixel_of(point));
                const Vector2d px = seen(w);
                const Ray ray = ui_.camera.ray_through_pixel(px.x(), px.y());
                const auto hit = first_hit(V(), F, ray, -1);
                ASSERT_TRUE(hit);
                const int polygon = P.triangle_polygon[hit->face];
                const Vector3d at = ray.origin + hit->t * ray.direction;
                int nearest = -1, nearest_in_triangle = -1;
                for (const int q : P.polygon(polygon)) {
                    if (nearest < 0 ||
                        (row3(V(), q) - at).norm() < (row3(V(), nearest) - at).norm())
                        nearest = q;
                }
                for (int k = 0; k < 3; ++k) {
                    const int q = F(hit->face, k);
                    if (nearest_in_triangle < 0 ||
                        (row3(V(), q) - at).norm() < (row3(V(), nearest_in_triangle) - at).norm())
                        nearest_in_triangle = q;
                }
                const UiActions out = gesture(w, w, 0);
                ASSERT_EQ(out.commands.size(), 1u);
                // Not run: an anchor's marker would take the next press near it.
                EXPECT_EQ(command_to_json(out.commands[0])["vertex"], nearest) << "quad " << p;
                ++clicks;
                off_fan += nearest != nearest_in_triangle;
            }
        }
    }
    EXPECT_GT(clicks, 200);
    EXPECT_GT(off_fan, 0) << "some clicks must land on a fan triangle without the nearest corner";
}

TEST_F(QuadSphereTools, box_select_takes_exactly_the_visible_vertices_inside) {
    ui_.tools.tool = Tool::Region;
    const Vector2d o = window_of(pixel_of(Vector3d::Zero()));
    const Vector2d a = o + Vector2d(40, -150), b = o + Vector2d(420, 140);
    const UiActions out = gesture(a, b, 3);
    ASSERT_EQ(out.commands.size(), 1u);
    const Vector2d lo = seen(a).cwiseMin(seen(b)), hi = seen(a).cwiseMax(seen(b));
    const auto inside = [&](const Vector2d& q) {
        return q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y();
    };
    const std::vector<int> expected = visible_where(inside);
    EXPECT_GT(expected.size(), 20u);
    EXPECT_EQ(vertices_of(out.commands[0]), expected);
    // The box covers hidden back vertices too, which are out.
    int under = 0;
    for (int v = 0; v < V().rows(); ++v)
        under += inside(pixel_of(row3(V(), v)));
    EXPECT_GT(under, static_cast<int>(expected.size()) + 10);
    editor_.execute(out.commands[0]);
    editor_.finish();
    EXPECT_EQ(editor_.document().selection, expected);
}

TEST_F(QuadSphereTools, roi_and_function_brushes_take_the_visible_vertices_under_them) {
    const Vector2d c = pixel_of(Vector3d::Zero()) + Vector2d(80, -40);
    for (const Tool tool : {Tool::RoiBrush, Tool::FunctionBrush}) {
        ui_.tools.tool = tool;
        ui_.tools.roi_brush.radius_pixels = ui_.tools.function_brush.radius_pixels = 150;
        ui_.tools.function_brush.value = 0.5;
        const UiActions out = gesture(window_of(c), window_of(c), 0);
        ASSERT_EQ(out.commands.size(), 1u);
        const Vector2d s = seen(window_of(c));
        const std::vector<int> expected =
            visible_where([&](const Vector2d& q) { return (q - s).norm() <= 150; });
        EXPECT_GT(expected.size(), 15u);
        EXPECT_EQ(vertices_of(out.commands[0]), expected);
        EXPECT_EQ(command_to_json(out.commands[0])["type"],
                  tool == Tool::RoiBrush ? "roi_paint" : "paint_function");
        editor_.execute(out.commands[0]);
        editor_.finish();
    }
    EXPECT_FALSE(editor_.document().roi.empty());
}

TEST(PolygonGeodesic, the_disk_on_a_quad_grid_is_symmetric_whichever_way_the_fan_runs) {
    // On the fan one diagonal of each cell is an edge and the other is not; a polygon mesh's
    // distances take every corner pair of a polygon, so both diagonals count.
    const Mesh quads = quad_grid(10, 10);
    const int n = 11, centre = 5 * n + 5;  // the middle vertex (ids row by row)
    ASSERT_NEAR(quads.positions()(centre, 0), 0.5, 1e-12);
    ASSERT_NEAR(quads.positions()(centre, 1), 0.5, 1e-12);
    const double h = 0.1, r = 1.5 * h;
    const std::vector<int> disk = vertices_within(quads, centre, r);
    // The 3 × 3 block around the centre: sides h, diagonals h √2 < 1.5 h.
    std::vector<int> block;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
            block.push_back(centre + dy * n + dx);
    std::sort(block.begin(), block.end());
    EXPECT_EQ(disk, block);
    const VectorXd d = dijkstra_distances(quads, {centre});
    EXPECT_NEAR(d[centre + n + 1], h * std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(d[centre + n - 1], h * std::sqrt(2.0), 1e-12);
    // The fan triangulation reaches one diagonal neighbour only.
    const Mesh fan(quads.positions(), quads.faces());
    const VectorXd df = dijkstra_distances(fan, {centre});
    EXPECT_NE(std::min(df[centre + n + 1], df[centre + n - 1]),
              std::max(df[centre + n + 1], df[centre + n - 1]));
}

TEST(PolygonSelection, grow_and_shrink_take_whole_polygons_around_a_vertex) {
    const Mesh quads = quad_grid(10, 10);
    const int n = 11, centre = 5 * n + 5;
    const auto block = [&](int radius) {
        std::vector<int> ids;
        for (int dy = -radius; dy <= radius; ++dy)
            for (int dx = -radius; dx <= radius; ++dx)
                ids.push_back(centre + dy * n + dx);
        std::sort(ids.begin(), ids.end());
        return ids;
    };
    EXPECT_EQ(grow_selection(quads, {centre}), block(1)) << "the 4 quads around it, both diagonals";
    EXPECT_EQ(grow_selection(quads, block(1)), block(2));
    EXPECT_EQ(shrink_selection(quads, block(2)), block(1));
    EXPECT_EQ(shrink_selection(quads, block(1)), std::vector<int>{centre});
    // The fan triangulation has one diagonal per cell: 7 of the 9.
    const Mesh fan(quads.positions(), quads.faces());
    EXPECT_EQ(grow_selection(fan, {centre}).size(), 7u);
    EXPECT_EQ(connected_part(quads, block(2), {centre}), block(2));
}

}  // namespace
}  // namespace lapedit::ui
