// The viewport tools driven through a headless Dear ImGui context (no backend, no GL): mouse
// and keys are written into ImGuiIO as the GLFW backend would, and the commands, previews and
// camera changes that come out are checked against geometry computed here (projections, a
// brute-force ray/triangle visibility test, Dijkstra disks), not against the tools' own code.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <imgui.h>

#include "engine/edit/editor.h"
#include "engine/edit/groups.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/render/picking.h"
#include "engine/scene/document_scene.h"
#include "tests/unit/imgui_support.h"
#include "ui/tools/gizmo.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {
namespace {

using Eigen::Vector2d;

// A command as its session writes it: what the assertions below read.
nlohmann::json ui_tools_json_of(const Command& c) {
    return command_to_json(c);
}

// Window layout: a side panel on the left, the viewport the rest (window units).
constexpr double kUiToolsViewX = 330, kUiToolsViewY = 20;
constexpr int kUiToolsViewW = 950, kUiToolsViewH = 780;

struct Input {
    Vector2d mouse{-1e6, -1e6};  // window units; far away = "no mouse"
    bool left = false, right = false, middle = false;
    bool ctrl = false, shift = false, alt = false;
    float wheel = 0;
    std::vector<int> keys;  // down this frame (a press if not down the frame before)
};

// Brute-force first hit of a ray over all faces except those around `skip` (Möller–Trumbore),
// independent of the BVH picker.
std::optional<double> first_hit_excluding(const MatrixXd& V, const MatrixXi& F, const Ray& ray,
                                          int skip) {
    std::optional<double> best;
    for (int f = 0; f < F.rows(); ++f) {
        if (F(f, 0) == skip || F(f, 1) == skip || F(f, 2) == skip)
            continue;
        const Vector3d a = row3(V, F(f, 0)), b = row3(V, F(f, 1)), c = row3(V, F(f, 2));
        const Vector3d e1 = b - a, e2 = c - a;
        const Vector3d p = ray.direction.cross(e2);
        const double det = e1.dot(p);
        if (std::abs(det) < 1e-14)
            continue;
        const Vector3d s = ray.origin - a;
        const double u = s.dot(p) / det;
        const Vector3d q = s.cross(e1);
        const double w = ray.direction.dot(q) / det;
        if (u < 0 || w < 0 || u + w > 1)
            continue;
        const double t = e2.dot(q) / det;
        if (t >= 0 && (!best || t < *best))
            best = t;
    }
    return best;
}

class ToolsTest : public ::testing::Test {
protected:
    explicit ToolsTest(Mesh mesh = icosphere(3))
        : editor_(std::move(mesh)), picker_(editor_.rest()) {
        ctx_ = test::create_headless_imgui(1280, 800);

        view_.viewport_x = kUiToolsViewX;
        view_.viewport_y = kUiToolsViewY;
        set_scale(1.0f);
        const MatrixXd& V = editor_.rest().positions();
        view_.bbox_diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
        // Picks the displayed positions, as the app does (refit when a solve moved them).
        view_.pick = [this](double x, double y) {
            if (editor_.display_positions().data() != picked_positions_) {
                picker_.refit(editor_.display_positions());
                picked_positions_ = editor_.display_positions().data();
            }
            return picker_.pick(ui_.camera.ray_through_pixel(x, y));
        };
        ui_.camera.fit_to_points(V);
        frame({});  // a first frame, so the next press is a transition
    }
    ~ToolsTest() override { ImGui::DestroyContext(ctx_); }

    void set_scale(float s) {
        view_.pixel_scale = s;
        view_.viewport_width = static_cast<int>(kUiToolsViewW * s);
        view_.viewport_height = static_cast<int>(kUiToolsViewH * s);
        ui_.camera.set_viewport(view_.viewport_width, view_.viewport_height);
    }

    UiActions frame(const Input& in, const std::function<void()>& extra = {}) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(static_cast<float>(in.mouse.x()), static_cast<float>(in.mouse.y()));
        io.MouseDown[0] = in.left;
        io.MouseDown[1] = in.right;
        io.MouseDown[2] = in.middle;
        io.KeyCtrl = in.ctrl;
        io.KeyShift = in.shift;
        io.KeyAlt = in.alt;
        io.MouseWheel = in.wheel;
        std::fill(std::begin(io.KeysDown), std::end(io.KeysDown), false);
        for (const int k : in.keys)
            io.KeysDown[k] = true;
        ImGui::NewFrame();
        if (extra)
            extra();
        UiActions out;
        key_bindings(view_, ui_, out);
        viewport_tools(view_, ui_, out);
        tool_overlays(view_, ui_);
        ImGui::Render();
        return out;
    }
    UiActions key(int k, bool ctrl = false, bool shift = false) {
        Input in;
        in.keys = {k};
        in.ctrl = ctrl;
        in.shift = shift;
        UiActions out = frame(in);
        frame({});
        return out;
    }

    // Frames until a wheel zoom has glided to its end (a fraction of a second at 60 Hz).
    void settle_zoom(const Input& in) {
        for (int i = 0; i < 60 && ui_.tools.wheel_zoom.active(); ++i)
            frame(in);
        EXPECT_FALSE(ui_.tools.wheel_zoom.active());
    }

    // Window position of viewport pixel p.
    Vector2d window_of(const Vector2d& p) const {
        return {kUiToolsViewX + p.x() / view_.pixel_scale,
                kUiToolsViewY + p.y() / view_.pixel_scale};
    }
    Vector2d pixel_of(const Vector3d& point) const { return ui_.camera.project(point).head<2>(); }
    Vector2d window_of_vertex(int v) const { return window_of(pixel_of(row3(positions(), v))); }
    // What the tools see for a window position: ImGui::NewFrame floors the mouse position.
    Vector2d seen(const Vector2d& window) const {
        return view_.to_viewport(std::floor(static_cast<float>(window.x())),
                                 std::floor(static_cast<float>(window.y())));
    }
    const MatrixXd& positions() const { return editor_.display_positions(); }

    // The vertex of the sphere nearest to direction d (front-facing for the default view).
    int vertex_toward(const Vector3d& d) const {
        int best = 0;
        (positions() * d.normalized()).maxCoeff(&best);
        return best;
    }

    // Press, release on a window point (a click), with modifiers.
    UiActions click(const Vector2d& at, bool shift = false) {
        Input in;
        in.mouse = at;
        in.shift = shift;
        frame(in);
        in.left = true;
        UiActions out = frame(in);
        in.left = false;
        UiActions up = frame(in);
        for (auto& c : up.commands)
            out.commands.push_back(c);
        return out;
    }

    void run(const Command& c) {
        editor_.execute(c);
        editor_.finish();
    }
    //! A command in its session form, through the Editor's JSON door.
    void run(const CommandJson& c) {
        editor_.execute(c);
        editor_.finish();
    }

    ImGuiContext* ctx_ = nullptr;
    Editor editor_;
    Picker picker_;
    const double* picked_positions_ = nullptr;
    UiState ui_;
    EditorView view_{editor_};
};

double depth_of(const Camera& camera, const Vector3d& p) {
    return (p - camera.eye()).dot(camera.forward());
}

// ---- clicks ---------------------------------------------------------------------------------

TEST_F(ToolsTest, click_on_a_vertex_adds_a_handle_and_selects_it) {
    const int k = vertex_toward({0.3, 0.2, 1.0});
    const UiActions out = click(window_of_vertex(k));
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "add_anchor"}, {"vertex", k}, {"kind", "handle"}}));
    EXPECT_EQ(ui_.selected_vertex, k);
    EXPECT_NO_THROW(run(out.commands[0]));  // the command is valid for the editor
}

TEST_F(ToolsTest, shift_click_adds_a_fixed_anchor) {
    const int k = vertex_toward({-0.4, 0.1, 1.0});
    const UiActions out = click(window_of_vertex(k), /*shift=*/true);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "add_anchor"}, {"vertex", k}, {"kind", "fixed"}}));
}

TEST_F(ToolsTest, click_on_an_anchored_vertex_selects_it_without_a_command) {
    const int k = vertex_toward({0.1, -0.3, 1.0});
    const int other = vertex_toward({-0.5, 0.5, 1.0});
    run({{"type", "add_anchor"}, {"vertex", k}, {"kind", "fixed"}});
    click(window_of_vertex(other));
    ASSERT_EQ(ui_.selected_vertex, other);
    const UiActions out = click(window_of_vertex(k));
    EXPECT_TRUE(out.commands.empty());
    EXPECT_EQ(ui_.selected_vertex, k);
}

TEST_F(ToolsTest, click_on_empty_space_deselects) {
    ui_.selected_vertex = 5;
    const UiActions out = click(window_of({10, 10}));
    EXPECT_TRUE(out.commands.empty());
    EXPECT_EQ(ui_.selected_vertex, -1);
}

TEST_F(ToolsTest, the_uv_view_has_no_3d_tools) {
    const int k = vertex_toward({0.3, 0.2, 1.0});
    run({{"type", "set_view"}, {"mode", "uv"}});
    const CameraPose before = ui_.camera.pose();
    EXPECT_TRUE(click(window_of_vertex(k)).commands.empty());
    EXPECT_EQ(ui_.tools.hovered_vertex, -1);
    EXPECT_EQ(ui_.camera.pose().distance, before.distance);
    run({{"type", "set_view"}, {"mode", "3d"}});
    EXPECT_EQ(click(window_of_vertex(k)).commands.size(), 1u);
}

TEST_F(ToolsTest, hover_tracks_the_vertex_under_the_cursor) {
    const int k = vertex_toward({0.2, 0.4, 1.0});
    Input in;
    in.mouse = window_of_vertex(k);
    frame(in);
    EXPECT_EQ(ui_.tools.hovered_vertex, k);
    in.mouse = window_of({5, 5});
    frame(in);
    EXPECT_EQ(ui_.tools.hovered_vertex, -1);
}

// ---- handle drags ---------------------------------------------------------------------------

class HandleDragTest : public ToolsTest {
protected:
    // Drags from `press` by `steps` × `step` (window units); checks every preview; returns the
    // release frame's actions and the number of previews.
    UiActions drag(int k, const Vector2d& press, const Vector2d& step, int steps, int& previews) {
        const Vector3d start = editor_.document().anchors[editor_.document().find_anchor(k)].target;
        const double start_depth = depth_of(ui_.camera, start);
        Input in;
        in.mouse = press;
        frame(in);
        in.left = true;
        EXPECT_FALSE(frame(in).preview) << "no preview on the press";
        previews = 0;
        for (int i = 1; i <= steps; ++i) {
            in.mouse = press + i * step;
            const UiActions out = frame(in);
            EXPECT_TRUE(out.commands.empty());
            const bool beyond_slop = (i * step).norm() > kClickSlop;
            EXPECT_EQ(out.preview.has_value(), beyond_slop) << "step " << i;
            if (!out.preview)
                continue;
            ++previews;
            EXPECT_EQ(out.preview->vertex, k);
            const Vector2d cursor = seen(in.mouse);
            EXPECT_LT((pixel_of(out.preview->target) - cursor).norm(), 1e-6) << "step " << i;
            EXPECT_NEAR(depth_of(ui_.camera, out.preview->target), start_depth, 1e-9);
        }
        // A frame without motion: no new preview.
        EXPECT_FALSE(frame(in).preview);
        in.left = false;
        return frame(in);
    }
};

TEST_F(HandleDragTest, previews_follow_the_cursor_in_the_screen_plane_and_release_commits) {
    const int k = vertex_toward({0.3, 0.3, 1.0});
    run({{"type", "add_anchor"}, {"vertex", k}, {"kind", "handle"}});
    const Vector2d press = window_of_vertex(k);
    int previews = 0;
    const UiActions up = drag(k, press, {5, -2}, 8, previews);  // 40 px right, 16 up
    EXPECT_EQ(previews, 8);
    ASSERT_EQ(up.commands.size(), 1u);
    const CommandJson c = ui_tools_json_of(up.commands[0]);
    EXPECT_EQ(c["type"], "move_anchor");
    EXPECT_EQ(c["vertex"], k);
    const Vector3d p(c["position"][0].get<double>(), c["position"][1].get<double>(),
                     c["position"][2].get<double>());
    EXPECT_LT((pixel_of(p) - seen(press + 8 * Vector2d(5, -2))).norm(), 1e-6);
    const Vector3d start = editor_.document().anchors[0].target;
    EXPECT_NEAR(depth_of(ui_.camera, p), depth_of(ui_.camera, start), 1e-9);
    EXPECT_FALSE(up.preview);
    EXPECT_FALSE(ui_.tools.drag.active);
    EXPECT_EQ(ui_.selected_vertex, k);
    EXPECT_NO_THROW(run(up.commands[0]));
}

TEST_F(HandleDragTest, works_on_a_hidpi_viewport) {
    set_scale(2.0f);
    const int k = vertex_toward({-0.2, 0.3, 1.0});
    run({{"type", "add_anchor"}, {"vertex", k}, {"kind", "handle"}});
    int previews = 0;
    const UiActions up = drag(k, window_of_vertex(k), {3, 3}, 6, previews);
    EXPECT_EQ(previews, 6);  // 3·√2 window units exceed the slop at once
    ASSERT_EQ(up.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(up.commands[0])["type"], "move_anchor");
}

TEST_F(HandleDragTest, a_marker_away_from_the_surface_is_grabbed_within_its_radius) {
    // No solve: the mesh stays where it is while the target is elsewhere.
    run({{"type", "set_constraints"}, {"live", false}});
    const int k = vertex_toward({0.0, 0.0, 1.0});
    // Put the handle's target off the surface, towards the camera and to the side.
    const Vector3d target = row3(positions(), k) + Vector3d(0.3, 0.2, 0.5);
    run({{"type", "add_anchor"},
         {"vertex", k},
         {"kind", "handle"},
         {"position", {target.x(), target.y(), target.z()}}});
    const Vector2d marker = window_of(pixel_of(target));
    int previews = 0;
    const UiActions up = drag(k, marker + Vector2d(6, 5), {0, 5}, 4, previews);
    EXPECT_EQ(previews, 4);
    ASSERT_EQ(up.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(up.commands[0])["type"], "move_anchor");

    // Farther than the grab radius from the marker (and over empty space): an orbit instead.
    const Eigen::Quaterniond before = ui_.camera.pose().orientation;
    Input in;
    in.mouse = marker + Vector2d(kHandleGrabRadius + 4, 0);
    frame(in);
    in.left = true;
    frame(in);
    in.mouse += Vector2d(20, 0);
    const UiActions moved = frame(in);
    EXPECT_FALSE(moved.preview);
    in.left = false;
    EXPECT_TRUE(frame(in).commands.empty());
    EXPECT_GT(before.angularDistance(ui_.camera.pose().orientation), 1e-3);
}

TEST_F(HandleDragTest, a_press_and_release_on_a_handle_without_motion_commits_nothing) {
    const int k = vertex_toward({0.2, -0.2, 1.0});
    run({{"type", "add_anchor"}, {"vertex", k}, {"kind", "handle"}});
    int previews = 0;
    const UiActions up = drag(k, window_of_vertex(k), {1, 1}, 2, previews);  // inside the slop
    EXPECT_EQ(previews, 0);
    EXPECT_TRUE(up.commands.empty());
    EXPECT_EQ(ui_.selected_vertex, k);
}

TEST_F(HandleDragTest, a_fixed_anchor_drags_too) {
    // Fixed anchors are moved like handles; they only differ in what they are for.
    const int k = vertex_toward({0.1, 0.3, 1.0});
    run({{"type", "add_anchor"}, {"vertex", k}, {"kind", "fixed"}});
    int previews = 0;
    const UiActions up = drag(k, window_of_vertex(k), {4, 3}, 5, previews);
    EXPECT_EQ(previews, 5);
    ASSERT_EQ(up.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(up.commands[0])["type"], "move_anchor");
    EXPECT_EQ(ui_tools_json_of(up.commands[0])["vertex"], k);
    EXPECT_NO_THROW(run(up.commands[0]));
    EXPECT_EQ(editor_.document().anchors[0].kind, AnchorKind::Fixed);
}

TEST_F(HandleDragTest, a_selected_anchor_drags_the_other_selected_anchors_with_it) {
    // Several handles at once: the selection's anchors move by the grabbed one's offset, as one
    // move_anchors (one undo step, one solve); previews carry them all.
    const int a = vertex_toward({0.2, 0.2, 1.0}), b = vertex_toward({-0.3, 0.1, 1.0}),
              c = vertex_toward({0.0, -0.4, 1.0});
    run({{"type", "add_anchor"}, {"vertex", a}, {"kind", "handle"}});
    run({{"type", "add_anchor"}, {"vertex", b}, {"kind", "handle"}});
    run({{"type", "add_anchor"}, {"vertex", c}, {"kind", "fixed"}});
    std::vector<int> selected = {a, b, c + 1};  // c + 1 has no anchor: it stays out
    std::sort(selected.begin(), selected.end());
    run({{"type", "select"}, {"vertices", selected}});
    const Vector3d ta = editor_.document().anchors[0].target;
    const Vector3d tb = editor_.document().anchors[1].target;
    const Vector3d tc = editor_.document().anchors[2].target;
    Input in;
    in.mouse = window_of_vertex(a);
    frame(in);
    in.left = true;
    frame(in);
    in.mouse += Vector2d(30, -10);
    const UiActions moving = frame(in);
    ASSERT_TRUE(moving.preview);
    EXPECT_EQ(moving.preview->others, (std::vector<int>{b}));
    ASSERT_EQ(moving.preview->other_targets.size(), 1u);
    EXPECT_LT((moving.preview->other_targets[0] - tb - (moving.preview->target - ta)).norm(),
              1e-12);
    in.left = false;
    const UiActions up = frame(in);
    ASSERT_EQ(up.commands.size(), 1u);
    const CommandJson m = ui_tools_json_of(up.commands[0]);
    EXPECT_EQ(m["type"], "move_anchors");
    EXPECT_EQ(m["vertices"], (nlohmann::json{a, b}));
    run(up.commands[0]);
    const Document& doc = editor_.document();
    const Vector3d offset = doc.anchors[0].target - ta;
    EXPECT_GT(offset.norm(), 1e-3);
    EXPECT_LT((doc.anchors[1].target - tb - offset).norm(), 1e-12);
    EXPECT_EQ(doc.anchors[2].target, tc);  // not selected: stays
    EXPECT_EQ(editor_.commands().size(), 5u);
    // One undo step puts both back.
    ASSERT_TRUE(editor_.undo());
    EXPECT_EQ(editor_.document().anchors[0].target, ta);
    EXPECT_EQ(editor_.document().anchors[1].target, tb);
}

TEST_F(ToolsTest, t_switches_the_selected_anchor_between_handle_and_fixed) {
    run({{"type", "add_anchor"}, {"vertex", 5}, {"kind", "handle"}});
    ui_.selected_vertex = 5;
    UiActions out = key('T');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "set_anchor"}, {"vertex", 5}, {"kind", "fixed"}}));
    run(out.commands[0]);
    out = key('T');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["kind"], "handle");
    ui_.selected_vertex = 6;  // no anchor there: nothing
    EXPECT_TRUE(key('T').commands.empty());
}

// ---- CTRL placement ---------------------------------------------------------------------------

TEST_F(ToolsTest, ctrl_drag_places_a_handle_at_the_release_point) {
    const int k = vertex_toward({-0.3, -0.2, 1.0});
    const Vector3d vertex = row3(positions(), k);
    Input in;
    in.mouse = window_of_vertex(k);
    in.ctrl = true;
    frame(in);
    in.left = true;
    frame(in);
    for (int i = 1; i <= 6; ++i) {
        in.mouse += Vector2d(-4, 6);
        const UiActions out = frame(in);
        EXPECT_TRUE(out.commands.empty());
        EXPECT_FALSE(out.preview) << "placement draws a line, it does not solve";
    }
    EXPECT_TRUE(ui_.tools.drag.active && ui_.tools.drag.placing);
    in.left = false;
    const UiActions up = frame(in);
    ASSERT_EQ(up.commands.size(), 1u);
    const CommandJson c = ui_tools_json_of(up.commands[0]);
    EXPECT_EQ(c["type"], "add_anchor");
    EXPECT_EQ(c["vertex"], k);
    EXPECT_EQ(c["kind"], "handle");
    const Vector3d p(c["position"][0].get<double>(), c["position"][1].get<double>(),
                     c["position"][2].get<double>());
    EXPECT_LT((pixel_of(p) - seen(in.mouse)).norm(), 1e-6);
    EXPECT_NEAR(depth_of(ui_.camera, p), depth_of(ui_.camera, vertex), 1e-9);
    EXPECT_GT((p - vertex).norm(), 0.05);
    EXPECT_NO_THROW(run(up.commands[0]));

    // The same on the now anchored vertex moves its anchor.
    in.mouse = window_of_vertex(k);
    frame(in);
    in.left = true;
    frame(in);
    in.mouse += Vector2d(10, 0);
    frame(in);
    in.left = false;
    const UiActions again = frame(in);
    ASSERT_EQ(again.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(again.commands[0])["type"], "move_anchor");
    EXPECT_EQ(ui_tools_json_of(again.commands[0])["vertex"], k);
}

// ---- ImGui owns the mouse over its windows ----------------------------------------------------

TEST_F(ToolsTest, a_press_over_an_imgui_window_does_nothing) {
    const int k = vertex_toward({0.0, 0.1, 1.0});
    const Vector2d at = window_of_vertex(k);
    auto window = [&] {
        ImGui::SetNextWindowPos(
            ImVec2(static_cast<float>(at.x() - 60), static_cast<float>(at.y() - 60)));
        ImGui::SetNextWindowSize(ImVec2(120, 120));
        ImGui::Begin("Covering");
        ImGui::Text("over the vertex");
        ImGui::End();
    };
    const CameraPose before = ui_.camera.pose();
    Input in;
    in.mouse = at;
    frame(in, window);
    frame(in, window);
    EXPECT_TRUE(ImGui::GetIO().WantCaptureMouse);
    std::vector<UiActions> outs;
    in.left = true;
    outs.push_back(frame(in, window));
    // Drag out of the window onto the viewport: still ImGui's press.
    for (int i = 0; i < 5; ++i) {
        in.mouse += Vector2d(30, 0);
        outs.push_back(frame(in, window));
    }
    in.left = false;
    outs.push_back(frame(in, window));
    in.wheel = 1;
    in.mouse = at;
    outs.push_back(frame(in, window));
    for (const UiActions& o : outs) {
        EXPECT_TRUE(o.commands.empty());
        EXPECT_FALSE(o.preview);
    }
    EXPECT_EQ(ui_.camera.pose().target, before.target);
    EXPECT_EQ(ui_.camera.pose().orientation.coeffs(), before.orientation.coeffs());
    EXPECT_EQ(ui_.camera.pose().distance, before.distance);
    EXPECT_EQ(ui_.selected_vertex, -1);

    // The control: the same click without the window adds a handle.
    EXPECT_EQ(click(at).commands.size(), 1u);
}

// ---- camera -------------------------------------------------------------------------------------

TEST_F(ToolsTest, wheel_zoom_keeps_the_surface_point_under_the_cursor) {
    const int k = vertex_toward({0.5, 0.4, 1.0});
    Input in;
    in.mouse = window_of_vertex(k) + Vector2d(1.5, -2.25);
    frame(in);
    const Vector2d cursor = seen(in.mouse);
    const auto hit = view_.pick(cursor.x(), cursor.y());
    ASSERT_TRUE(hit);
    const double before = ui_.camera.pose().distance;
    in.wheel = 2;
    frame(in);
    in.wheel = 0;
    settle_zoom(in);
    EXPECT_NEAR(ui_.camera.pose().distance, before * kWheelZoom * kWheelZoom, 1e-12 * before);
    EXPECT_LT((pixel_of(hit->point) - cursor).norm(), 1e-6);
    in.wheel = -1;
    frame(in);
    in.wheel = 0;
    settle_zoom(in);
    EXPECT_LT((pixel_of(hit->point) - cursor).norm(), 1e-6);
}

TEST_F(ToolsTest, wheel_zoom_over_empty_space_keeps_the_target_plane_point) {
    Input in;
    in.mouse = window_of({40, 700});
    frame(in);
    const Vector2d cursor = seen(in.mouse);
    ASSERT_FALSE(view_.pick(cursor.x(), cursor.y()));
    const Vector3d p =
        point_on_view_plane(ui_.camera, ui_.camera.pose().target, cursor.x(), cursor.y());
    const double before = ui_.camera.pose().distance;
    in.wheel = 1;
    frame(in);
    in.wheel = 0;
    settle_zoom(in);
    EXPECT_LT((pixel_of(p) - cursor).norm(), 1e-6);
    EXPECT_NEAR(ui_.camera.pose().distance, before * kWheelZoom, 1e-12 * before);
}

TEST_F(ToolsTest, left_drag_on_empty_space_orbits_about_the_target) {
    const CameraPose before = ui_.camera.pose();
    Input in;
    in.mouse = window_of({30, 30});
    frame(in);
    in.left = true;
    frame(in);
    for (int i = 0; i < 10; ++i) {
        in.mouse += Vector2d(5, 0);
        EXPECT_TRUE(frame(in).commands.empty());
    }
    in.left = false;
    EXPECT_TRUE(frame(in).commands.empty());
    const CameraPose after = ui_.camera.pose();
    EXPECT_EQ(after.target, before.target);
    EXPECT_EQ(after.distance, before.distance);
    // Turntable: 50 px about +y, π per viewport height (Camera::orbit's documented rate).
    EXPECT_NEAR(before.orientation.angularDistance(after.orientation),
                50 * std::numbers::pi / kUiToolsViewH, 1e-9);
    const Vector3d up = after.orientation * Vector3d::UnitY();
    EXPECT_NEAR(up.y(), 1.0, 1e-12) << "a horizontal drag only yaws";
}

TEST_F(ToolsTest, alt_drag_on_the_surface_orbits_with_the_trackball) {
    ui_.tools.trackball = true;
    const CameraPose before = ui_.camera.pose();
    Input in;
    in.mouse = window_of_vertex(vertex_toward({0.1, 0.1, 1.0}));
    in.alt = true;
    frame(in);
    in.left = true;
    frame(in);
    in.mouse += Vector2d(0, 40);
    frame(in);
    in.left = false;
    EXPECT_TRUE(frame(in).commands.empty());
    EXPECT_EQ(ui_.camera.pose().target, before.target);
    EXPECT_GT(before.orientation.angularDistance(ui_.camera.pose().orientation), 0.05);
    EXPECT_TRUE(editor_.document().anchors.empty());
}

TEST_F(ToolsTest, right_and_middle_drag_pan_with_the_cursor) {
    for (const bool middle : {false, true}) {
        const CameraPose before = ui_.camera.pose();
        Input in;
        in.mouse = window_of({400, 300});
        frame(in);
        const Vector2d a = seen(in.mouse);
        const Vector3d grabbed = point_on_view_plane(ui_.camera, before.target, a.x(), a.y());
        (middle ? in.middle : in.right) = true;
        frame(in);
        for (int i = 0; i < 4; ++i) {
            in.mouse += Vector2d(10, -7);
            frame(in);
        }
        (middle ? in.middle : in.right) = false;
        EXPECT_TRUE(frame(in).commands.empty());
        EXPECT_LT((pixel_of(grabbed) - seen(in.mouse)).norm(), 1e-6) << "middle " << middle;
        EXPECT_EQ(ui_.camera.pose().orientation.coeffs(), before.orientation.coeffs());
    }
}

TEST_F(ToolsTest, camera_keys_fit_reset_and_presets) {
    ui_.camera.orbit(100, 40);
    key('5');
    const Eigen::Quaterniond top = ui_.camera.pose().orientation;
    Camera reference = ui_.camera;
    reference.set_preset(ViewPreset::Top);
    EXPECT_LT(top.angularDistance(reference.pose().orientation), 1e-12);
    key('2');
    reference.set_preset(ViewPreset::Back);
    EXPECT_LT(ui_.camera.pose().orientation.angularDistance(reference.pose().orientation), 1e-12);

    ui_.camera.pan(100, 50);
    ui_.camera.zoom(0.3);
    key(GLFW_KEY_HOME);
    const MatrixXd& V = positions();
    const Vector3d center = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff()).transpose();
    EXPECT_LT((ui_.camera.pose().target - center).norm(), 1e-12);
    ui_.camera.pan(100, 50);
    key('F');
    EXPECT_LT((ui_.camera.pose().target - center).norm(), 1e-12);
}

// ---- keys -------------------------------------------------------------------------------------

TEST_F(ToolsTest, editing_keys_emit_their_commands) {
    UiActions out = key(GLFW_KEY_SPACE);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]), (CommandJson{{"type", "update"}}));

    out = key('Z', /*ctrl=*/true);
    EXPECT_TRUE(out.undo);
    EXPECT_FALSE(out.redo);
    EXPECT_TRUE(out.commands.empty());
    out = key('Z', true, /*shift=*/true);
    EXPECT_TRUE(out.redo);
    EXPECT_FALSE(out.undo);
    out = key('Y', true);
    EXPECT_TRUE(out.redo);

    ui_.selected_vertex = 17;
    out = key('P');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "parameterize"}, {"method", "square_cut"}, {"vertex", 17}}));
    ui_.panels.parameterize_method = ParameterizationMethod::Harmonic;
    ui_.panels.parameterize_boundary = BoundaryShape::Circle;
    ui_.selected_vertex = -1;
    out = key('P');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]), (CommandJson{{"type", "parameterize"},
                                                              {"method", "harmonic"},
                                                              {"vertex", 0},
                                                              {"boundary", "circle"}}));

    ui_.panels.membrane_count = 40;
    ui_.panels.membrane_seed = 7;
    out = key('M');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "membrane"}, {"count", 40}, {"seed", 7}}));
    // Over one anchor the membrane would collapse the mesh onto it: `m` asks, the Editor
    // refuses with the engine's reason and nothing is recorded (the rule is the engine's).
    run({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    out = key('M');
    ASSERT_EQ(out.commands.size(), 1u);
    const size_t recorded = editor_.commands().size();
    try {
        editor_.execute(out.commands[0]);
        ADD_FAILURE() << "a membrane over one anchor was accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("membrane: only one fixed vertex (vertex 3)"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(editor_.commands().size(), recorded);
    run({{"type", "add_anchor"}, {"vertex", 9}, {"kind", "fixed"}});
    out = key('M');
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]), (CommandJson{{"type", "membrane"}}));
    run({{"type", "remove_anchor"}, {"vertex", 9}});

    // Delete removes the selected anchor, and only an anchor.
    ui_.selected_vertex = 4;
    EXPECT_TRUE(key(GLFW_KEY_DELETE).commands.empty());
    ui_.selected_vertex = 3;
    out = key(GLFW_KEY_BACKSPACE);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0]),
              (CommandJson{{"type", "remove_anchor"}, {"vertex", 3}}));

    // Every emitted command is one the editor accepts.
    for (const CommandJson& c :
         {CommandJson{{"type", "update"}}, CommandJson{{"type", "remove_anchor"}, {"vertex", 3}}})
        EXPECT_NO_THROW(run(c));
}

TEST_F(ToolsTest, a_held_key_fires_once_and_ctrl_letters_do_not_fall_through) {
    Input in;
    in.keys = {GLFW_KEY_SPACE};
    EXPECT_EQ(frame(in).commands.size(), 1u);
    EXPECT_TRUE(frame(in).commands.empty());
    frame({});
    // Ctrl+P and Ctrl+M are not bindings.
    EXPECT_TRUE(key('P', true).commands.empty());
    EXPECT_TRUE(key('M', true).commands.empty());
    EXPECT_EQ(ui_.tools.tool, Tool::Select);
    key('B');
    EXPECT_EQ(ui_.tools.tool, Tool::RoiBrush);
    key('S', /*ctrl=*/true);  // save, not the select tool
    EXPECT_EQ(ui_.tools.tool, Tool::RoiBrush);
}

TEST_F(ToolsTest, save_help_and_tool_keys) {
    UiActions out = key('S', true);
    EXPECT_FALSE(out.save_session);
    EXPECT_TRUE(ui_.file_browser.open_requested);
    EXPECT_EQ(ui_.file_browser.purpose, FileBrowserState::Purpose::SaveSession);
    // While the browser is (about to be) open the keys are its own.
    EXPECT_FALSE(key('H').commands.size());
    EXPECT_FALSE(ui_.show_help);
    ui_.file_browser = {};  // the person cancelled it
    view_.session_path = "/tmp/x.json";
    out = key('S', true);
    EXPECT_EQ(out.save_session, "/tmp/x.json");

    key('H');
    EXPECT_TRUE(ui_.show_help);
    key('H');
    EXPECT_FALSE(ui_.show_help);

    key('B', false, /*shift=*/true);
    EXPECT_EQ(ui_.tools.tool, Tool::FunctionBrush);
    const float r = ui_.tools.function_brush.radius_pixels;
    key(GLFW_KEY_RIGHT_BRACKET);
    EXPECT_GT(ui_.tools.function_brush.radius_pixels, r);
    key(GLFW_KEY_LEFT_BRACKET);
    key(GLFW_KEY_LEFT_BRACKET);
    EXPECT_LT(ui_.tools.function_brush.radius_pixels, r);
    EXPECT_EQ(ui_.tools.roi_brush.radius_pixels, BrushSettings{}.radius_pixels);
    key('B');
    ui_.tools.roi_brush.geodesic = true;
    const double g = ui_.tools.roi_brush.radius_geodesic;
    key(GLFW_KEY_RIGHT_BRACKET);
    EXPECT_GT(ui_.tools.roi_brush.radius_geodesic, g);
    key(GLFW_KEY_ESCAPE);
    EXPECT_EQ(ui_.tools.tool, Tool::Select);
    // Without an active group S scales nothing: it says so and the tool stays.
    key('B');
    key('S');
    EXPECT_EQ(ui_.tools.tool, Tool::RoiBrush);
    EXPECT_NE(ui_.status.find("S scales the active group: none is active"), std::string::npos)
        << ui_.status;
}

TEST_F(ToolsTest, keys_do_nothing_while_a_text_field_has_focus) {
    char text[64] = "";
    auto field = [&] {
        ImGui::SetNextWindowPos(ImVec2(900, 600));
        ImGui::Begin("Typing");
        if (!ImGui::IsAnyItemActive())
            ImGui::SetKeyboardFocusHere();
        ImGui::InputText("name", text, sizeof(text));
        ImGui::End();
    };
    Input in;
    frame(in, field);
    frame(in, field);
    frame(in, field);
    ASSERT_TRUE(ImGui::GetIO().WantTextInput);
    for (const int k : {GLFW_KEY_SPACE, int('P'), int('M'), int('H'), int('B')}) {
        in.keys = {k};
        const UiActions out = frame(in, field);
        EXPECT_TRUE(out.commands.empty());
        in.keys.clear();
        frame(in, field);
    }
    in.keys = {'Z'};
    in.ctrl = true;
    EXPECT_FALSE(frame(in, field).undo);
    EXPECT_FALSE(ui_.show_help);
    EXPECT_EQ(ui_.tools.tool, Tool::Select);
}

TEST_F(ToolsTest, keys_do_nothing_while_a_popup_is_open) {
    auto popup = [] {
        ImGui::OpenPopup("menu");
        if (ImGui::BeginPopup("menu")) {
            ImGui::Text("open");
            ImGui::EndPopup();
        }
    };
    Input in;
    frame(in, popup);
    in.keys = {GLFW_KEY_SPACE};
    EXPECT_TRUE(frame(in, popup).commands.empty());
    // Control: with the popup gone the same key works.
    in.keys.clear();
    frame(in);
    in.keys = {GLFW_KEY_SPACE};
    EXPECT_EQ(frame(in).commands.size(), 1u);
}

// ---- brushes ------------------------------------------------------------------------------------

// The reference for the screen brush: vertices whose projection is within `radius` of the
// segment [a, b] and that no face (other than their own) hides, by brute force over all faces.
std::vector<int> reference_brush(const MatrixXd& V, const MatrixXi& F, const Camera& camera,
                                 const Vector2d& a, const Vector2d& b, double radius,
                                 double tolerance) {
    std::vector<int> ids;
    for (int v = 0; v < V.rows(); ++v) {
        const Vector3d q = camera.project(row3(V, v));
        if (q.z() < 0 || q.z() > 1)
            continue;
        const Vector2d p = q.head<2>();
        const Vector2d ab = b - a;
        const double s =
            ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
        if ((a + s * ab - p).norm() > radius)
            continue;
        const Ray ray{camera.eye(), (row3(V, v) - camera.eye()).normalized()};
        const double t_v = (row3(V, v) - camera.eye()).norm();
        const auto hit = first_hit_excluding(V, F, ray, v);
        if (!hit || *hit >= t_v - tolerance)
            ids.push_back(v);
    }
    return ids;
}

class BrushTest : public ToolsTest {
protected:
    BrushTest() {
        // An oblique view, so nothing lines up with the mesh's symmetry.
        ui_.camera.orbit(37, 23);
        ui_.tools.tool = Tool::RoiBrush;
    }
    // Press at `from`, move to `to` in `steps` frames with `button` held, release.
    UiActions stroke(const Vector2d& from, const Vector2d& to, int steps, int button = 0) {
        Input in;
        in.mouse = from;
        frame(in);
        bool* b = button == 0 ? &in.left : button == 1 ? &in.right : &in.middle;
        *b = true;
        UiActions all = frame(in);
        for (int i = 1; i <= steps; ++i) {
            in.mouse = from + (to - from) * (static_cast<double>(i) / steps);
            const UiActions o = frame(in);
            EXPECT_TRUE(o.commands.empty()) << "one command per stroke, on release";
            EXPECT_FALSE(o.preview);
        }
        *b = false;
        const UiActions up = frame(in);
        all.commands.insert(all.commands.end(), up.commands.begin(), up.commands.end());
        return all;
    }
    std::vector<int> vertices_of(const Command& c) {
        return ui_tools_json_of(c)["vertices"].get<std::vector<int>>();
    }
};

TEST_F(BrushTest, screen_brush_takes_exactly_the_visible_vertices_under_the_circle) {
    // A circle over the sphere's edge: front, silhouette and (hidden) back vertices under it.
    const Vector2d centre = pixel_of(Vector3d::Zero()) + Vector2d(260, -100);
    ui_.tools.roi_brush.radius_pixels = 150;
    const UiActions out = stroke(window_of(centre), window_of(centre), 0);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["type"], "roi_paint");
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["erase"], false);
    const std::vector<int> got = vertices_of(out.commands[0]);
    const Vector2d c = seen(window_of(centre));
    const MatrixXd& V = positions();
    const MatrixXi& F = editor_.rest().faces();
    const std::vector<int> expected =
        reference_brush(V, F, ui_.camera, c, c, 150, 1e-4 * view_.bbox_diagonal);
    EXPECT_EQ(got, expected);

    // Not vacuous: the circle covers hidden back-side vertices, which must be out.
    int under = 0, back = 0;
    const Vector3d eye = ui_.camera.eye();
    for (int v = 0; v < V.rows(); ++v) {
        if ((pixel_of(row3(V, v)) - c).norm() > 150)
            continue;
        ++under;
        // On a convex sphere a vertex is hidden when its normal points away from the eye.
        const Vector3d n = row3(V, v).normalized();
        if (n.dot((eye - row3(V, v)).normalized()) < -0.1) {
            ++back;
            EXPECT_FALSE(std::binary_search(got.begin(), got.end(), v)) << v;
        } else if (n.dot((eye - row3(V, v)).normalized()) > 0.1) {
            EXPECT_TRUE(std::binary_search(got.begin(), got.end(), v)) << v;
        }
    }
    EXPECT_GT(back, 20);
    EXPECT_GT(static_cast<int>(got.size()), 20);
    EXPECT_LT(static_cast<int>(got.size()), under);
    // The pure function agrees with the tool.
    EXPECT_EQ(screen_brush_vertices(view_, ui_.camera, c, c, 150), expected);
}

TEST_F(BrushTest, a_stroke_collects_the_swept_capsule_and_right_drag_erases) {
    ui_.tools.roi_brush.radius_pixels = 60;
    const Vector2d a = pixel_of(Vector3d::Zero()) + Vector2d(-200, -100);
    const Vector2d b = a + Vector2d(300, 180);
    const UiActions out = stroke(window_of(a), window_of(b), 12);
    ASSERT_EQ(out.commands.size(), 1u);
    const std::vector<int> expected =
        reference_brush(positions(), editor_.rest().faces(), ui_.camera, seen(window_of(a)),
                        seen(window_of(b)), 60, 1e-4 * view_.bbox_diagonal);
    EXPECT_GT(expected.size(), 10u);
    EXPECT_EQ(vertices_of(out.commands[0]), expected);
    EXPECT_NO_THROW(run(out.commands[0]));
    EXPECT_EQ(editor_.document().roi, expected);

    // Right-drag: the same path erases.
    const UiActions erase = stroke(window_of(a), window_of(b), 12, 1);
    ASSERT_EQ(erase.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(erase.commands[0])["erase"], true);
    EXPECT_EQ(vertices_of(erase.commands[0]), expected);
    // The checkbox makes the left button erase too.
    ui_.tools.brush_erase = true;
    const UiActions left_erase = stroke(window_of(a), window_of(b), 3);
    ASSERT_EQ(left_erase.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(left_erase.commands[0])["erase"], true);
}

TEST_F(BrushTest, middle_drag_pans_and_a_stroke_off_the_mesh_emits_nothing) {
    const CameraPose before = ui_.camera.pose();
    const UiActions pan = stroke(window_of({500, 400}), window_of({540, 420}), 4, 2);
    EXPECT_TRUE(pan.commands.empty());
    EXPECT_GT((ui_.camera.pose().target - before.target).norm(), 1e-3);
    const UiActions empty = stroke(window_of({5, 5}), window_of({10, 5}), 2);
    EXPECT_TRUE(empty.commands.empty());
}

TEST_F(BrushTest, function_brush_paints_its_value_and_ignores_the_right_button) {
    ui_.tools.tool = Tool::FunctionBrush;
    ui_.tools.function_brush.value = 0.25;
    ui_.tools.function_brush.radius_pixels = 40;
    const Vector2d c = pixel_of(Vector3d::Zero());
    const UiActions out = stroke(window_of(c), window_of(c), 0);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["type"], "paint_function");
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["value"], 0.25);
    EXPECT_EQ(vertices_of(out.commands[0]),
              reference_brush(positions(), editor_.rest().faces(), ui_.camera, seen(window_of(c)),
                              seen(window_of(c)), 40, 1e-4 * view_.bbox_diagonal));
    EXPECT_NO_THROW(run(out.commands[0]));
    const CameraPose before = ui_.camera.pose();
    EXPECT_TRUE(stroke(window_of(c), window_of(c + Vector2d(30, 0)), 3, 1).commands.empty());
    EXPECT_EQ(ui_.camera.pose().target, before.target);
}

TEST_F(BrushTest, geodesic_brush_unites_geodesic_disks_around_the_picked_vertices) {
    ui_.tools.roi_brush.geodesic = true;
    ui_.tools.roi_brush.radius_geodesic = 0.08;
    std::vector<std::pair<int, double>> calls;
    view_.geodesic_disk = [&](int v, double r) {
        calls.emplace_back(v, r);
        return vertices_within(editor_.rest(), v, r);
    };
    const int k = vertex_toward({0.2, 0.1, 1.0});
    const UiActions out = stroke(window_of_vertex(k), window_of_vertex(k), 0);
    ASSERT_EQ(out.commands.size(), 1u);
    ASSERT_EQ(calls.size(), 1u);
    EXPECT_EQ(calls[0].first, k);
    EXPECT_DOUBLE_EQ(calls[0].second, 0.08 * view_.bbox_diagonal);
    const std::vector<int> disk = vertices_within(editor_.rest(), k, 0.08 * view_.bbox_diagonal);
    EXPECT_GT(disk.size(), 3u);
    EXPECT_EQ(vertices_of(out.commands[0]), disk);

    // A drag: the union of the disks it stamped, each around a vertex the cursor passed over.
    calls.clear();
    const int j = vertex_toward({-0.3, 0.3, 1.0});
    const UiActions drag = stroke(window_of_vertex(k), window_of_vertex(j), 10);
    ASSERT_EQ(drag.commands.size(), 1u);
    ASSERT_GE(calls.size(), 2u);
    std::vector<int> uni;
    for (const auto& [v, r] : calls) {
        const std::vector<int> d = vertices_within(editor_.rest(), v, r);
        uni.insert(uni.end(), d.begin(), d.end());
    }
    std::sort(uni.begin(), uni.end());
    uni.erase(std::unique(uni.begin(), uni.end()), uni.end());
    EXPECT_EQ(vertices_of(drag.commands[0]), uni);
    EXPECT_TRUE(std::binary_search(uni.begin(), uni.end(), j));
}

// ---- pure helpers -------------------------------------------------------------------------------

TEST(ViewPlane, the_point_projects_to_the_pixel_at_the_depth_of_the_plane) {
    for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        Camera camera;
        camera.set_viewport(640, 480);
        camera.set_projection(projection);
        camera.fit_to_sphere(Vector3d(1, 2, 3), 2.0);
        camera.orbit(50, -30);
        const Vector3d through(1.5, 2.5, 2.0);
        const Vector3d p = point_on_view_plane(camera, through, 100.25, 300.5);
        const Vector3d q = camera.project(p);
        EXPECT_NEAR(q.x(), 100.25, 1e-9);
        EXPECT_NEAR(q.y(), 300.5, 1e-9);
        EXPECT_NEAR((p - through).dot(camera.forward()), 0.0, 1e-12);
    }
}

TEST(HandleNearCursor, takes_the_nearest_handle_marker_within_the_radius) {
    Camera camera;
    camera.set_viewport(400, 400);
    camera.fit_to_sphere(Vector3d::Zero(), 1.0);
    Document doc;
    doc.anchors = {{0, Vector3d(0, 0, 0), AnchorKind::Handle},
                   {1, Vector3d(0.05, 0, 0), AnchorKind::Handle},
                   {2, Vector3d(0.01, 0, 0), AnchorKind::Fixed}};
    const Vector2d c = camera.project(Vector3d(0.012, 0, 0)).head<2>();
    EXPECT_EQ(handle_near_cursor(doc, camera, c, 10), 0);  // the fixed anchor is not a handle
    const Vector2d d = camera.project(Vector3d(0.04, 0, 0)).head<2>();
    EXPECT_EQ(handle_near_cursor(doc, camera, d, 10), 1);
    EXPECT_EQ(handle_near_cursor(doc, camera, d + Vector2d(50, 0), 10), -1);
}

// ---- the 2D uv view --------------------------------------------------------------------------

TEST_F(ToolsTest, the_uv_view_zooms_about_the_cursor_pans_with_any_button_and_r_frames_it) {
    run({{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 0}});
    run({{"type", "set_view"}, {"mode", "uv"}});
    ASSERT_TRUE(view_.doc().view.uv_view);
    ASSERT_TRUE(view_.doc().uv);
    // What the app does on entering the view: the uv camera framed on the chart.
    ui_.uv_camera =
        document_camera(view_.doc(), positions(), view_.viewport_width, view_.viewport_height);
    ui_.uv_camera_initialized = true;
    const CameraPose framed = ui_.uv_camera.pose();
    const Camera camera3d = ui_.camera;

    // The wheel zooms in about the cursor: the chart point under it stays under it.
    const Vector2d at = window_of({300, 200});
    const Ray before = ui_.uv_camera.ray_through_pixel(seen(at).x(), seen(at).y());
    Input in;
    in.mouse = at;
    frame(in);
    in.wheel = 2;
    frame(in);
    in.wheel = 0;
    settle_zoom(in);
    EXPECT_LT(ui_.uv_camera.pose().distance, framed.distance);
    const Ray after = ui_.uv_camera.ray_through_pixel(seen(at).x(), seen(at).y());
    const auto on_chart = [](const Ray& r) {  // where the ray meets the uv plane z = 0
        return Vector3d(r.at(-r.origin.z() / r.direction.z()));
    };
    EXPECT_LE((on_chart(before) - on_chart(after)).norm(), 1e-9);

    // Any button drags the chart: the point under the press follows the cursor.
    for (int button = 0; button < 3; ++button) {
        SCOPED_TRACE(button);
        const Vector2d from = window_of({400, 300}), to = window_of({460, 250});
        const Vector3d grabbed =
            on_chart(ui_.uv_camera.ray_through_pixel(seen(from).x(), seen(from).y()));
        Input drag;
        drag.mouse = from;
        frame(drag);
        (button == 0 ? drag.left : button == 1 ? drag.right : drag.middle) = true;
        EXPECT_TRUE(frame(drag).commands.empty());
        drag.mouse = to;
        EXPECT_TRUE(frame(drag).commands.empty());
        drag.left = drag.right = drag.middle = false;
        EXPECT_TRUE(frame(drag).commands.empty());
        const Vector3d now = on_chart(ui_.uv_camera.ray_through_pixel(seen(to).x(), seen(to).y()));
        EXPECT_LE((now - grabbed).norm(), 1e-9);
    }
    // Nothing of it touched the 3D camera.
    EXPECT_TRUE(ui_.camera.pose().orientation.isApprox(camera3d.pose().orientation));
    EXPECT_EQ(ui_.camera.pose().distance, camera3d.pose().distance);

    // Home: the whole chart again (the app frames it anew at the next frame).
    key(GLFW_KEY_HOME);
    EXPECT_FALSE(ui_.uv_camera_initialized);
}

// ---- vertex selection (Region tool) -------------------------------------------------------------

// Brute-force reference for box and lasso: vertices whose projection passes `inside` and that
// no face (other than their own) hides, unless `through`.
std::vector<int> reference_select(const MatrixXd& V, const MatrixXi& F, const Camera& camera,
                                  const std::function<bool(const Vector2d&)>& inside,
                                  double tolerance, bool through) {
    std::vector<int> ids;
    for (int v = 0; v < V.rows(); ++v) {
        const Vector3d q = camera.project(row3(V, v));
        if (q.z() < 0 || q.z() > 1 || !inside(q.head<2>()))
            continue;
        const Ray ray{camera.eye(), (row3(V, v) - camera.eye()).normalized()};
        const double t_v = (row3(V, v) - camera.eye()).norm();
        const auto hit = through ? std::nullopt : first_hit_excluding(V, F, ray, v);
        if (!hit || *hit >= t_v - tolerance)
            ids.push_back(v);
    }
    return ids;
}

bool reference_inside(const std::vector<Vector2d>& poly, const Vector2d& q) {
    // Winding number (a second rule; the tool uses even-odd): the same for a simple polygon.
    double winding = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const Vector2d a = poly[i] - q, b = poly[(i + 1) % poly.size()] - q;
        winding += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
    }
    return std::abs(winding) > std::numbers::pi;
}

class SelectionTest : public BrushTest {
protected:
    SelectionTest() { ui_.tools.tool = Tool::Region; }
    // Press at the first point, pass through every other one (one frame each), release.
    UiActions gesture(const std::vector<Vector2d>& points, bool shift = false, bool ctrl = false) {
        Input in;
        in.shift = shift;
        in.ctrl = ctrl;
        in.mouse = points[0];
        frame(in);
        in.left = true;
        UiActions all = frame(in);
        for (size_t i = 1; i < points.size(); ++i) {
            in.mouse = points[i];
            const UiActions o = frame(in);
            EXPECT_TRUE(o.commands.empty()) << "one command, on release";
        }
        in.left = false;
        const UiActions up = frame(in);
        all.commands.insert(all.commands.end(), up.commands.begin(), up.commands.end());
        return all;
    }
    double tolerance() const { return 1e-4 * view_.bbox_diagonal; }
    std::vector<int> box_reference(const Vector2d& a, const Vector2d& b, bool through) {
        const Vector2d lo = seen(a).cwiseMin(seen(b)), hi = seen(a).cwiseMax(seen(b));
        return reference_select(
            positions(), editor_.rest().faces(), ui_.camera,
            [&](const Vector2d& q) {
                return q.x() >= lo.x() && q.y() >= lo.y() && q.x() <= hi.x() && q.y() <= hi.y();
            },
            tolerance(), through);
    }
};

TEST_F(SelectionTest, a_box_selects_exactly_the_visible_vertices_inside_it) {
    // Over the sphere's right edge: front, silhouette and hidden back vertices in the box.
    const Vector2d o = window_of(pixel_of(Vector3d::Zero()));
    const Vector2d a = o + Vector2d(60, -150), b = o + Vector2d(400, 120);
    const UiActions out = gesture({a, a + Vector2d(100, 100), b});
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["type"], "select");
    const std::vector<int> expected = box_reference(a, b, false);
    EXPECT_EQ(vertices_of(out.commands[0]), expected);
    const std::vector<int> all = box_reference(a, b, true);
    EXPECT_GT(expected.size(), 20u);
    EXPECT_GT(all.size(), expected.size() + 20) << "the box must cover hidden vertices";
    EXPECT_EQ(box_select_vertices(view_, ui_.camera, seen(a), seen(b), false), expected);
    run(out.commands[0]);
    EXPECT_EQ(editor_.document().selection, expected);

    // Through the mesh: the hidden ones too.
    ui_.tools.through = true;
    const UiActions through = gesture({a, b});
    ASSERT_EQ(through.commands.size(), 1u);
    EXPECT_EQ(vertices_of(through.commands[0]), all);
}

TEST_F(SelectionTest, shift_adds_and_ctrl_removes_a_box) {
    const Vector2d o = window_of(pixel_of(Vector3d::Zero()));
    const Vector2d a = o + Vector2d(-200, -200), b = o + Vector2d(0, 0);
    const Vector2d c = o + Vector2d(-100, -100), d = o + Vector2d(150, 50);
    run(gesture({a, b}).commands.at(0));
    const std::vector<int> first = box_reference(a, b, false);
    ASSERT_EQ(editor_.document().selection, first);
    const std::vector<int> second = box_reference(c, d, false);
    run(gesture({c, d}, /*shift=*/true).commands.at(0));
    std::vector<int> uni;
    std::set_union(first.begin(), first.end(), second.begin(), second.end(),
                   std::back_inserter(uni));
    EXPECT_EQ(editor_.document().selection, uni);
    run(gesture({c, d}, false, /*ctrl=*/true).commands.at(0));
    std::vector<int> diff;
    std::set_difference(uni.begin(), uni.end(), second.begin(), second.end(),
                        std::back_inserter(diff));
    EXPECT_EQ(editor_.document().selection, diff);
    EXPECT_LT(diff.size(), first.size());
}

TEST_F(SelectionTest, a_lasso_selects_the_visible_vertices_inside_the_path) {
    ui_.tools.select_shape = SelectShape::Lasso;
    const Vector2d o = window_of(pixel_of(Vector3d::Zero()));
    // A concave path (an L shape) over the front and the left edge.
    const std::vector<Vector2d> corners = {o + Vector2d(-420, -200), o + Vector2d(50, -200),
                                           o + Vector2d(50, -40),    o + Vector2d(-200, -40),
                                           o + Vector2d(-200, 220),  o + Vector2d(-420, 220)};
    std::vector<Vector2d> path;
    for (size_t i = 0; i < corners.size(); ++i) {
        const Vector2d a = corners[i], b = corners[(i + 1) % corners.size()];
        for (int k = 0; k < 8; ++k)
            path.push_back(a + (b - a) * (k / 8.0));
    }
    const UiActions out = gesture(path);
    ASSERT_EQ(out.commands.size(), 1u);
    std::vector<Vector2d> seen_path;
    for (const Vector2d& p : path)
        seen_path.push_back(seen(p));
    const std::vector<int> expected = reference_select(
        positions(), editor_.rest().faces(), ui_.camera,
        [&](const Vector2d& q) { return reference_inside(seen_path, q); }, tolerance(), false);
    EXPECT_GT(expected.size(), 20u);
    EXPECT_EQ(vertices_of(out.commands[0]), expected);
    EXPECT_EQ(lasso_select_vertices(view_, ui_.camera, seen_path, false), expected);
}

TEST_F(SelectionTest, clicks_set_add_and_remove_and_an_empty_click_clears) {
    const int a = vertex_toward({0.3, 0.2, 1.0}), b = vertex_toward({-0.3, 0.1, 1.0});
    const auto click_with = [&](const Vector2d& at, bool shift, bool ctrl) {
        const UiActions out = gesture({at}, shift, ctrl);
        for (const Command& c : out.commands)
            run(c);
        return out.commands.size();
    };
    click_with(window_of_vertex(a), false, false);
    EXPECT_EQ(editor_.document().selection, std::vector<int>{a});
    click_with(window_of_vertex(b), true, false);
    EXPECT_EQ(editor_.document().selection, (std::vector<int>{std::min(a, b), std::max(a, b)}));
    click_with(window_of_vertex(a), false, true);
    EXPECT_EQ(editor_.document().selection, std::vector<int>{b});
    EXPECT_EQ(click_with(window_of_vertex(a), false, true), 0u) << "no change, no command";
    click_with(window_of({5, 5}), false, false);
    EXPECT_TRUE(editor_.document().selection.empty());
}

TEST_F(SelectionTest, the_selection_brush_adds_and_right_drag_removes) {
    ui_.tools.select_shape = SelectShape::Brush;
    ui_.tools.select_brush.radius_pixels = 60;
    const Vector2d a = window_of(pixel_of(Vector3d::Zero())) + Vector2d(-100, 0);
    const Vector2d b = a + Vector2d(200, 30);
    const UiActions out = stroke(a, b, 10);
    ASSERT_EQ(out.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(out.commands[0])["type"], "select");
    const std::vector<int> expected = reference_brush(
        positions(), editor_.rest().faces(), ui_.camera, seen(a), seen(b), 60, tolerance());
    EXPECT_EQ(vertices_of(out.commands[0]), expected);
    run(out.commands[0]);
    const UiActions erase = stroke(a, a, 0, 1);
    ASSERT_EQ(erase.commands.size(), 1u);
    run(erase.commands[0]);
    const std::vector<int> disk = reference_brush(positions(), editor_.rest().faces(), ui_.camera,
                                                  seen(a), seen(a), 60, tolerance());
    std::vector<int> rest;
    std::set_difference(expected.begin(), expected.end(), disk.begin(), disk.end(),
                        std::back_inserter(rest));
    EXPECT_EQ(editor_.document().selection, rest);
}

TEST_F(SelectionTest, keys_select_all_none_invert_grow_shrink_and_the_connected_part) {
    const int n = editor_.rest().num_vertices();
    const int k = vertex_toward({0.1, 0.1, 1.0});
    run({{"type", "select"}, {"vertices", {k}}});
    const auto press = [&](int key, bool ctrl, bool shift = false, bool alt = false) {
        Input in;
        in.keys = {key};
        in.ctrl = ctrl;
        in.shift = shift;
        in.alt = alt;
        const UiActions out = frame(in);
        frame({});
        for (const Command& c : out.commands)
            run(c);
    };
    press(GLFW_KEY_EQUAL, true);
    const Topology& t = editor_.rest().topology();
    std::vector<int> ring(t.neighbors(k).begin(), t.neighbors(k).end());
    ring.push_back(k);
    std::sort(ring.begin(), ring.end());
    EXPECT_EQ(editor_.document().selection, ring);
    press(GLFW_KEY_MINUS, true);
    EXPECT_EQ(editor_.document().selection, std::vector<int>{k});
    press('I', true);
    EXPECT_EQ(static_cast<int>(editor_.document().selection.size()), n - 1);
    press('A', false, false, true);
    EXPECT_TRUE(editor_.document().selection.empty());
    press('A', true);
    EXPECT_EQ(static_cast<int>(editor_.document().selection.size()), n);
    // L over a vertex outside an empty selection: its connected part (the whole sphere).
    press('A', false, false, true);
    Input hover;
    hover.mouse = window_of_vertex(k);
    frame(hover);
    hover.keys = {'L'};
    for (const Command& c : frame(hover).commands)
        run(c);
    EXPECT_EQ(static_cast<int>(editor_.document().selection.size()), n);
}

// ---- the group gizmo ---------------------------------------------------------------------------

class GizmoTest : public ToolsTest {
protected:
    GizmoTest() {
        // A cap of the sphere facing the camera (which looks down -z) as handle group 0.
        std::vector<int> cap;
        for (int v = 0; v < positions().rows(); ++v) {
            if (positions()(v, 2) > 0.85)
                cap.push_back(v);
        }
        run({{"type", "add_group"}, {"vertices", cap}, {"kind", "handle"}});
        ui_.active_group = 0;
        pivot_ = group_pivot(view_, editor_.document().groups[0], Vector3d::Zero());
    }
    // The pivot's window position, and a key press with the mouse at `at`.
    Vector2d pivot_window() const { return window_of(pixel_of(pivot_)); }
    UiActions press_key(int key, const Vector2d& at, bool shift = false) {
        Input in;
        in.mouse = at;
        in.keys = {key};
        in.shift = shift;
        UiActions out = frame(in);
        in.keys = {};
        const UiActions after = frame(in);
        out.commands.insert(out.commands.end(), after.commands.begin(), after.commands.end());
        return out;
    }
    UiActions move_to(const Vector2d& at) {
        Input in;
        in.mouse = at;
        return frame(in);
    }
    static Affine34d matrix_of(const Command& c) {
        const nlohmann::json j = ui_tools_json_of(c);
        Affine34d m;
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 4; ++k)
                m(r, k) = j["matrix"][r][k].get<double>();
        }
        return m;
    }
    Vector3d pivot_;
};

TEST_F(GizmoTest, g_moves_the_group_with_the_cursor_in_the_view_plane_and_enter_confirms) {
    const Vector2d start = pivot_window();
    EXPECT_TRUE(press_key('G', start).commands.empty());
    ASSERT_EQ(ui_.tools.gizmo.mode, GizmoMode::Translate);
    for (int i = 1; i <= 5; ++i) {
        const UiActions out = move_to(start + Vector2d(17 * i, -9 * i));
        ASSERT_TRUE(out.preview_group) << "a preview on every motion";
        EXPECT_EQ(out.preview_group->group, 0);
        const Vector3d p = apply_affine(out.preview_group->affine, pivot_);
        EXPECT_LT((pixel_of(p) - seen(start + Vector2d(17 * i, -9 * i))).norm(), 1e-6);
        EXPECT_NEAR(depth_of(ui_.camera, p), depth_of(ui_.camera, pivot_), 1e-9);
    }
    const UiActions done = press_key(GLFW_KEY_ENTER, start + Vector2d(85, -45));
    ASSERT_EQ(done.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(done.commands[0])["type"], "transform_group");
    EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::None);
    run(done.commands[0]);
    const Vector3d moved = apply_affine(editor_.document().groups[0].affine, pivot_);
    EXPECT_LT((pixel_of(moved) - seen(start + Vector2d(85, -45))).norm(), 1e-6);
}

// The point of the line through `p` along `a` nearest the ray through viewport pixel `q`, by
// minimizing |p + t a - o - s u|² over t and s (a 2 by 2 system).
Vector3d nearest_on_line(const Camera& camera, const Vector3d& p, const Vector3d& a,
                         const Vector2d& q) {
    const Ray ray = camera.ray_through_pixel(q.x(), q.y());
    Eigen::Matrix2d M;
    M << a.dot(a), -a.dot(ray.direction), -a.dot(ray.direction), ray.direction.dot(ray.direction);
    const Eigen::Vector2d rhs(-a.dot(p - ray.origin), ray.direction.dot(p - ray.origin));
    const Eigen::Vector2d ts = M.fullPivLu().solve(rhs);
    return p + ts[0] * a;
}

TEST_F(GizmoTest, an_axis_lock_moves_the_pivot_along_the_axis_as_the_cursor_ray_does) {
    ui_.camera.orbit(40, 25);  // an oblique view: no axis is seen end on
    pivot_ = group_pivot(view_, editor_.document().groups[0], Vector3d::Zero());
    const Vector2d start = pivot_window();
    press_key('G', start);
    for (int k = 0; k < 3; ++k) {
        press_key('X' + k, start);
        ASSERT_EQ(ui_.tools.gizmo.axis, k);
        const Vector2d at = start + Vector2d(40, 25);
        const UiActions out = move_to(at);
        ASSERT_TRUE(out.preview_group);
        const Vector3d p = apply_affine(out.preview_group->affine, pivot_);
        // The grab point (nearest the press's ray) goes to the point nearest the cursor's ray.
        const Vector3d a = Vector3d::Unit(k);
        const Vector3d expected = pivot_ + nearest_on_line(ui_.camera, pivot_, a, seen(at)) -
                                  nearest_on_line(ui_.camera, pivot_, a, seen(start));
        EXPECT_LT((p - expected).norm(), 1e-9 * view_.bbox_diagonal) << "axis " << k;
        EXPECT_LT((p - pivot_).cross(a).norm(), 1e-9) << "on the axis";
        EXPECT_GT((p - pivot_).norm(), 1e-3);
        move_to(start);
    }
    // Shift+Z: in the plane normal to z; the grab point stays under the cursor.
    press_key('Z', start, /*shift=*/true);
    const Vector2d at = start + Vector2d(-30, 50);
    const UiActions out = move_to(at);
    ASSERT_TRUE(out.preview_group);
    const Vector3d p = apply_affine(out.preview_group->affine, pivot_);
    EXPECT_NEAR(p.z(), pivot_.z(), 1e-9);
    const auto on_plane = [&](const Vector2d& q) {
        const Ray ray = ui_.camera.ray_through_pixel(q.x(), q.y());
        return ray.at((pivot_.z() - ray.origin.z()) / ray.direction.z());
    };
    const Vector3d grab = on_plane(seen(start));
    EXPECT_LT((pixel_of(grab + (p - pivot_)) - seen(at)).norm(), 1e-6);
    EXPECT_LT((pixel_of(p) - seen(at)).norm(), 2.0) << "pressed within a pixel of the pivot";
    // Esc cancels: no command, the preview is dropped.
    const UiActions esc = press_key(GLFW_KEY_ESCAPE, at);
    EXPECT_TRUE(esc.commands.empty());
    EXPECT_TRUE(esc.cancel_preview);
    EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::None);
}

TEST_F(GizmoTest, r_rotates_by_the_swept_screen_angle_and_typed_degrees_are_exact) {
    // Free rotation: about the view axis, by the angle the cursor sweeps about the pivot.
    const Vector2d c = pivot_window();
    press_key('R', c + Vector2d(100, 0));
    ASSERT_EQ(ui_.tools.gizmo.mode, GizmoMode::Rotate);
    const UiActions out = move_to(c + Vector2d(0, -100));  // a quarter turn counter-clockwise
    ASSERT_TRUE(out.preview_group);
    // The point of the view plane right of the pivot follows the cursor's direction.
    const Vector3d right = pivot_ + 0.3 * ui_.camera.right();
    const Vector2d q = pixel_of(apply_affine(out.preview_group->affine, right)) - seen(c);
    const Vector2d cursor_dir = seen(c + Vector2d(0, -100)) - seen(c);
    EXPECT_LT(std::abs(q.normalized().x() * cursor_dir.normalized().y() -
                       q.normalized().y() * cursor_dir.normalized().x()),
              1e-9);
    EXPECT_GT(q.dot(cursor_dir), 0);
    press_key(GLFW_KEY_ESCAPE, c);

    // R, Z, 4, 5, Enter: exactly 45 degrees about z through the pivot.
    press_key('R', c + Vector2d(50, 20));
    press_key('Z', c + Vector2d(50, 20));
    press_key('4', c + Vector2d(70, 90));
    const UiActions typed = press_key('5', c + Vector2d(10, 90));
    ASSERT_TRUE(typed.preview_group);
    const UiActions done = press_key(GLFW_KEY_ENTER, c);
    ASSERT_EQ(done.commands.size(), 1u);
    const Affine34d expected =
        compose_affine(Vector3d::Zero(), Vector3d::UnitZ(), 45, Vector3d::Ones(), pivot_);
    EXPECT_LT((matrix_of(done.commands[0]) - expected).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((typed.preview_group->affine - expected).cwiseAbs().maxCoeff(), 1e-12);
    run(done.commands[0]);
}

TEST_F(GizmoTest, s_scales_by_the_cursor_distance_ratio_and_typed_values_move_and_scale) {
    const Vector2d c = pivot_window();
    press_key('S', c + Vector2d(40, 0));
    const UiActions out = move_to(c + Vector2d(0, 80));
    ASSERT_TRUE(out.preview_group);
    const double ratio = (seen(c + Vector2d(0, 80)) - pixel_of(pivot_)).norm() /
                         (seen(c + Vector2d(40, 0)) - pixel_of(pivot_)).norm();
    EXPECT_LT((out.preview_group->affine.leftCols<3>() - ratio * Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_LT((apply_affine(out.preview_group->affine, pivot_) - pivot_).norm(), 1e-12);
    // Typed: 0.5 along y only.
    press_key('Y', c);
    press_key('0', c);
    press_key(GLFW_KEY_PERIOD, c);
    press_key('5', c);
    const UiActions done = press_key(GLFW_KEY_ENTER, c);
    ASSERT_EQ(done.commands.size(), 1u);
    const Affine34d m = matrix_of(done.commands[0]);
    EXPECT_LT((m.leftCols<3>() - Eigen::Vector3d(1, 0.5, 1).asDiagonal().toDenseMatrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    run(done.commands[0]);

    // G, X, minus, 2, Backspace, 3, Enter: -3 along x, after the scale.
    const Affine34d before = editor_.document().groups[0].affine;
    press_key('G', c);
    for (const int k : {int('X'), GLFW_KEY_MINUS, int('2'), GLFW_KEY_BACKSPACE, int('3')})
        press_key(k, c);
    const UiActions moved = press_key(GLFW_KEY_ENTER, c);
    ASSERT_EQ(moved.commands.size(), 1u);
    Affine34d expected = before;
    expected.col(3) += Vector3d(-3, 0, 0);
    EXPECT_LT((matrix_of(moved.commands[0]) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(GizmoTest, dragging_an_axis_of_the_gizmo_moves_along_it_and_release_commits) {
    ui_.camera.orbit(30, 20);
    pivot_ = group_pivot(view_, editor_.document().groups[0], Vector3d::Zero());
    // The end of the x axis as drawn: kGizmoAxisLength window units long on screen.
    const Vector2d c = pixel_of(pivot_);
    const double per_pixel =
        (point_on_view_plane(ui_.camera, pivot_, c.x() + 1, c.y()) - pivot_).norm();
    const Vector2d end = pixel_of(pivot_ + kGizmoAxisLength * per_pixel * Vector3d::UnitX());
    const Vector2d grab = window_of(c + 0.8 * (end - c));
    Input in;
    in.mouse = grab;
    frame(in);
    in.left = true;
    frame(in);
    ASSERT_EQ(ui_.tools.gizmo.mode, GizmoMode::Translate);
    EXPECT_EQ(ui_.tools.gizmo.axis, 0);
    in.mouse = grab + Vector2d(30, 4);
    const UiActions drag = frame(in);
    ASSERT_TRUE(drag.preview_group);
    const Vector3d p = apply_affine(drag.preview_group->affine, pivot_);
    EXPECT_LT((p - pivot_).cross(Vector3d::UnitX()).norm(), 1e-9);
    EXPECT_GT((p - pivot_).x(), 0) << "the cursor went right, along +x on screen";
    in.left = false;
    const UiActions up = frame(in);
    ASSERT_EQ(up.commands.size(), 1u);
    EXPECT_EQ(ui_tools_json_of(up.commands[0])["type"], "transform_group");
    EXPECT_NO_THROW(run(up.commands[0]));
}

TEST_F(GizmoTest, without_an_active_group_r_says_so_and_home_resets_the_view) {
    ui_.active_group = -1;
    const Eigen::Quaterniond home = ui_.camera.pose().orientation;
    ui_.camera.orbit(40, 10);
    const Eigen::Quaterniond orbited = ui_.camera.pose().orientation;
    press_key('R', pivot_window());
    EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::None);
    EXPECT_EQ(ui_.camera.pose().orientation.coeffs(), orbited.coeffs());
    EXPECT_NE(ui_.status.find("R rotates the active group: none is active"), std::string::npos)
        << ui_.status;
    press_key(GLFW_KEY_HOME, pivot_window());
    EXPECT_LT((ui_.camera.pose().orientation.coeffs() - home.coeffs()).norm(), 1e-12);
}

}  // namespace
}  // namespace lapedit::ui
