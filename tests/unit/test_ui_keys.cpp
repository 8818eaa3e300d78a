// The key table and what hangs on it: every key that does something is in the table, the help
// window and docs/editor.md list the whole table, G/R/S without an active group say so and
// change nothing else, one Esc has one effect, the tool and mode line, the wheel's zoom step and
// glide, the preset views' front, and the uv view's markers.
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/edit/editor.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/render/picking.h"
#include "engine/scene/document_scene.h"
#include "tests/unit/imgui_support.h"
#include "tests/unit/support.h"
#include "ui/panels/panels.h"
#include "ui/tools/key_bindings.h"
#include "ui/tools/tool_detail.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {
namespace {

constexpr double kViewX = 330, kViewY = 20;
constexpr int kViewW = 950, kViewH = 780;

//! An editor over a sphere with a fixed anchor (vertex 3, selected), a selection and a handle
//! group (the active one), and a headless ImGui frame around the keys and the viewport tools.
class KeysTest : public ::testing::Test {
public:
    KeysTest() : editor_(icosphere(2)), picker_(editor_.rest()) {
        ctx_ = test::create_headless_imgui(1280, 800);
        ImGuiIO& io = ImGui::GetIO();
        io.KeyMap[ImGuiKey_Escape] = GLFW_KEY_ESCAPE;
        io.KeyMap[ImGuiKey_Enter] = GLFW_KEY_ENTER;
        io.KeyMap[ImGuiKey_Backspace] = GLFW_KEY_BACKSPACE;
        view_.viewport_x = kViewX;
        view_.viewport_y = kViewY;
        view_.viewport_width = kViewW;
        view_.viewport_height = kViewH;
        view_.mesh_path = "/meshes/sphere.off";
        const MatrixXd& V = editor_.rest().positions();
        view_.bbox_diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
        view_.pick = [this](double x, double y) {
            return picker_.pick(ui_.camera.ray_through_pixel(x, y));
        };
        view_.geodesic_disk = [](int, double) { return std::vector<int>(); };
        ui_.camera.set_viewport(kViewW, kViewH);
        ui_.camera.fit_to_points(V);
        ui_.opening_camera = ui_.camera;
        frame();
    }
    ~KeysTest() override { ImGui::DestroyContext(ctx_); }

    void run(const CommandJson& c) {
        editor_.execute(c);
        editor_.finish();
    }
    //! Anchors, a selection and a group, the group active.
    void rich_document() {
        run({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
        run({{"type", "add_group"}, {"vertices", {20, 21, 22}}, {"kind", "handle"}});
        run({{"type", "select"}, {"vertices", {30, 31, 32}}});
        ui_.active_group = 0;
        ui_.selected_vertex = 3;
    }

    //! One frame: `draw` (default: the menu, then the keys and the viewport tools, as the
    //! editor orders them), the mouse over the viewport's centre unless `mouse` says otherwise.
    UiActions frame(const std::function<void()>& draw = {}) {
        ImGui::NewFrame();
        UiActions out;
        if (draw) {
            draw();
        } else {
            main_menu(view_, ui_, out);
            key_bindings(view_, ui_, out);
            viewport_tools(view_, ui_, out);
            tool_overlays(view_, ui_);
        }
        ImGui::Render();
        return out;
    }
    //! Presses and releases `key` with the modifiers (two frames); the first frame's actions.
    UiActions press(int key, bool ctrl = false, bool shift = false, bool alt = false) {
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = ctrl;
        io.KeyShift = shift;
        io.KeyAlt = alt;
        io.KeysDown[key] = true;
        UiActions out = frame();
        io.KeysDown[key] = false;
        frame();
        io.KeyCtrl = io.KeyShift = io.KeyAlt = false;
        return out;
    }
    void mouse_at(double x, double y) { ImGui::GetIO().MousePos = ImVec2(float(x), float(y)); }

    ImGuiContext* ctx_ = nullptr;
    Editor editor_;
    Picker picker_;
    UiState ui_;
    EditorView view_{editor_};
};

//! What a key can change in the UI state, as text (equal text: nothing changed).
std::string ui_keys_snapshot(const UiState& ui) {
    std::ostringstream s;
    const CameraPose& c = ui.camera.pose();
    s << int(ui.tools.tool) << ' ' << int(ui.tools.select_shape) << ' ' << ui.active_group << ' '
      << ui.selected_vertex << ' ' << ui.show_help << ' ' << ui.show_panels << " [" << ui.status
      << "] " << c.orientation.coeffs().transpose() << ' ' << c.target.transpose() << ' '
      << c.distance << ' ' << ui.uv_camera_initialized << ' ' << int(ui.file_browser.purpose) << ' '
      << ui.file_browser.open_requested << ' ' << ui.file_browser.quit_requested << ' '
      << ui.tools.roi_brush.radius_pixels << ' ' << ui.tools.function_brush.radius_pixels << ' '
      << ui.tools.select_brush.radius_pixels << ' ' << int(ui.tools.gizmo.mode) << ' '
      << ui.tools.gizmo.axis << ' ' << ui.tools.gizmo.plane << ' ' << ui.tools.gizmo.local << ' '
      << ui.tools.gizmo.trackball << ' ' << ui.tools.gizmo.typed;
    return s.str();
}

bool acted(const UiActions& a) {
    return !a.commands.empty() || a.preview || a.preview_group || a.cancel_preview || a.undo ||
           a.redo || a.open_mesh || a.open_session || a.save_session || a.save_mesh ||
           a.screenshot || a.quit;
}

//! Whether the table binds `key` with these modifiers in `scope`.
bool in_table(int key, bool ctrl, bool shift, bool alt, KeyScope scope) {
    for (const KeyBinding& b : key_table()) {
        if (b.scope != scope && !(scope == KeyScope::View && b.scope == KeyScope::Chord))
            continue;
        for (const KeyChord& c : b.chords) {
            if (c.key == key && c.ctrl == ctrl && c.alt == alt && (c.any_shift || c.shift == shift))
                return true;
        }
    }
    return false;
}

struct Mods {
    bool ctrl, shift, alt;
};
const Mods kMods[] = {{false, false, false},
                      {false, true, false},
                      {true, false, false},
                      {true, true, false},
                      {false, false, true}};

TEST_F(KeysTest, every_key_that_does_something_is_in_the_key_table) {
    rich_document();
    const UiState base = ui_;
    int effective = 0;
    for (int key = 32; key <= GLFW_KEY_LAST; ++key) {
        for (const Mods& m : kMods) {
            ui_ = base;
            frame();
            const std::string before = ui_keys_snapshot(ui_);
            const UiActions out = press(key, m.ctrl, m.shift, m.alt);
            if (!acted(out) && ui_keys_snapshot(ui_) == before)
                continue;
            ++effective;
            EXPECT_TRUE(in_table(key, m.ctrl, m.shift, m.alt, KeyScope::View))
                << "key " << key << (m.ctrl ? " +ctrl" : "") << (m.shift ? " +shift" : "")
                << (m.alt ? " +alt" : "") << " does something the key table does not list";
        }
    }
    EXPECT_GE(effective, 30);  // the probe itself works
}

TEST_F(KeysTest, during_a_transform_only_the_transform_keys_act_and_all_are_in_the_table) {
    rich_document();
    mouse_at(kViewX + 500, kViewY + 300);
    frame();
    press('G');
    ASSERT_EQ(ui_.tools.gizmo.mode, GizmoMode::Translate);
    const UiState base = ui_;
    int effective = 0;
    for (int key = 32; key <= GLFW_KEY_LAST; ++key) {
        for (const Mods& m : kMods) {
            ui_ = base;
            const std::string before = ui_keys_snapshot(ui_);
            const UiActions out = press(key, m.ctrl, m.shift, m.alt);
            if (!acted(out) && ui_keys_snapshot(ui_) == before)
                continue;
            ++effective;
            EXPECT_TRUE(in_table(key, m.ctrl, m.shift, m.alt, KeyScope::Transform))
                << "key " << key << (m.ctrl ? " +ctrl" : "") << (m.shift ? " +shift" : "")
                << (m.alt ? " +alt" : "") << " acts during a transform but is not listed";
        }
    }
    EXPECT_GE(effective, 20);
}

//! The text the help window shows, through ImGui's log: logging to the clipboard ends with the
//! window (End), which hands the text to the clipboard function, here a capture.
std::string help_text(KeysTest& t, UiState& ui, const EditorView& view) {
    ui.show_help = true;
    static std::string captured;
    ImGuiIO& io = ImGui::GetIO();
    io.SetClipboardTextFn = [](void*, const char* text) { captured = text; };
    for (int i = 0; i < 3; ++i) {
        captured.clear();
        t.frame([&] {
            ImGui::LogToClipboard();
            help_window(view, ui);
            ImGui::LogFinish();
        });
    }
    return captured;
}

TEST_F(KeysTest, the_help_window_lists_every_key_of_the_table) {
    // Tall enough that no row is clipped away (the log holds what is drawn).
    ImGui::GetIO().DisplaySize = ImVec2(1280, 6000);
    const std::string text = help_text(*this, ui_, view_);
    ASSERT_FALSE(text.empty());
    for (const KeyBinding& b : key_table()) {
        EXPECT_NE(text.find(b.keys), std::string::npos) << "help leaves out " << b.keys;
        EXPECT_NE(text.find(b.action), std::string::npos) << "help leaves out " << b.action;
        EXPECT_NE(text.find(b.section), std::string::npos) << "help leaves out " << b.section;
    }
    // The ones the issue found missing, by name.
    for (const char* k : {"V", "Ctrl+G", "Ctrl+Shift+G", "G / R / S", "X / Y / Z", "0 - 9, ., -",
                          "T", "Ctrl+O", "Ctrl+Shift+S", "Z"})
        EXPECT_NE(text.find(std::string(k)), std::string::npos) << k;
}

TEST(KeyTable, docs_editor_md_lists_every_key_of_the_table) {
    std::ifstream in(test::source_path("docs/editor.md"));
    ASSERT_TRUE(in);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string docs = buffer.str();
    std::string expected;
    for (const KeyBinding& b : key_table()) {
        const std::string row = std::string("| ") + b.keys + " | " + b.action + " |";
        if (docs.find(row) == std::string::npos)
            expected += row + "\n";
    }
    EXPECT_TRUE(expected.empty()) << "docs/editor.md lacks these rows of the key table:\n"
                                  << expected;
}

TEST(KeyTable, every_chord_is_bound_once_per_scope) {
    std::set<std::tuple<int, bool, bool, bool, int>> seen;
    for (const KeyBinding& b : key_table()) {
        ASSERT_FALSE(b.chords.empty()) << b.keys;
        const int scope = b.scope == KeyScope::Transform ? 1 : 0;
        for (const KeyChord& c : b.chords) {
            for (const bool shift : {false, true}) {
                if (!c.any_shift && shift != c.shift)
                    continue;
                EXPECT_TRUE(seen.insert({c.key, c.ctrl, shift, c.alt, scope}).second)
                    << b.keys << ": key " << c.key << " is bound twice";
            }
        }
    }
}

TEST_F(KeysTest, g_r_s_without_an_active_group_change_nothing_and_say_why) {
    run({{"type", "add_anchor"}, {"vertex", 3}, {"kind", "fixed"}});
    ui_.tools.tool = Tool::RoiBrush;
    ui_.camera.orbit(40, 10);
    const CameraPose pose = ui_.camera.pose();
    const struct {
        int key;
        const char* says;
    } cases[] = {{'G', "G moves the active group: none is active"},
                 {'R', "R rotates the active group: none is active"},
                 {'S', "S scales the active group: none is active"}};
    for (const auto& c : cases) {
        ui_.status.clear();
        const UiActions out = press(c.key);
        EXPECT_FALSE(acted(out));
        EXPECT_EQ(ui_.tools.tool, Tool::RoiBrush) << char(c.key) << " switched the tool";
        EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::None);
        EXPECT_EQ(ui_.camera.pose().orientation.coeffs(), pose.orientation.coeffs())
            << char(c.key) << " moved the camera";
        EXPECT_EQ(ui_.camera.pose().distance, pose.distance);
        EXPECT_NE(ui_.status.find(c.says), std::string::npos) << ui_.status;
        EXPECT_NE(ui_.status.find("Ctrl+G"), std::string::npos) << "says how to make one";
    }
    // With a group they transform it.
    run({{"type", "add_group"}, {"vertices", {20, 21, 22}}, {"kind", "handle"}});
    ui_.active_group = 0;
    press('R');
    EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::Rotate);
}

TEST_F(KeysTest, one_escape_closes_an_open_menu_and_keeps_the_active_group) {
    rich_document();
    ui_.tools.tool = Tool::Region;
    frame();
    // Open "View" in the menu bar by hovering until ImGui reports it, then clicking.
    ImGuiWindow* bar = ImGui::FindWindowByName("##MainMenuBar");
    ASSERT_NE(bar, nullptr);
    const ImGuiID id = ImHashStr("View", 0, ImHashStr("##menubar", 0, bar->ID));
    ImGuiIO& io = ImGui::GetIO();
    bool found = false;
    for (float x = 2; x < 300 && !found; x += 4) {
        mouse_at(x, bar->Pos.y + 5);
        frame();
        found = ImGui::GetCurrentContext()->HoveredId == id;
    }
    ASSERT_TRUE(found);
    io.MouseDown[0] = true;
    frame();
    io.MouseDown[0] = false;
    frame();
    ASSERT_TRUE(ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopup));
    press(GLFW_KEY_ESCAPE);
    EXPECT_FALSE(ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopup)) << "the menu stayed open";
    EXPECT_EQ(ui_.active_group, 0) << "the Esc that closed the menu dropped the group too";
    EXPECT_EQ(ui_.tools.tool, Tool::Region);
    // The next Esc is the select tool, with no group active.
    press(GLFW_KEY_ESCAPE);
    EXPECT_EQ(ui_.active_group, -1);
    EXPECT_EQ(ui_.tools.tool, Tool::Select);
}

TEST_F(KeysTest, the_mode_line_names_the_tool_and_the_transform) {
    EXPECT_EQ(tool_mode_line(view_, ui_), "Select");
    press('V');
    EXPECT_EQ(tool_mode_line(view_, ui_), "Box select");
    ui_.tools.select_shape = SelectShape::Lasso;
    EXPECT_EQ(tool_mode_line(view_, ui_), "Lasso select");
    press('B');
    EXPECT_EQ(tool_mode_line(view_, ui_), "ROI brush");
    press('B', false, true);
    EXPECT_EQ(tool_mode_line(view_, ui_), "Function brush: value 1");
    press(GLFW_KEY_ESCAPE);
    rich_document();
    EXPECT_NE(tool_mode_line(view_, ui_).find("group 0"), std::string::npos);
    mouse_at(kViewX + 500, kViewY + 300);
    press('R');
    EXPECT_EQ(tool_mode_line(view_, ui_), "Rotate");
    press('Z');
    EXPECT_EQ(tool_mode_line(view_, ui_), "Rotate Z");
    press('4');
    press('5');
    EXPECT_EQ(tool_mode_line(view_, ui_), "Rotate Z: 45\xc2\xb0");
    press('S');
    press('X', false, true);
    EXPECT_EQ(tool_mode_line(view_, ui_), "Scale plane X: 45");
    press(GLFW_KEY_ESCAPE);
    EXPECT_EQ(ui_.tools.gizmo.mode, GizmoMode::None);
}

//! Background draw-list rectangles drawn behind text: the mode line's box holds its text.
TEST_F(KeysTest, the_transform_label_sits_on_a_dark_box) {
    rich_document();
    mouse_at(kViewX + 500, kViewY + 300);
    press('S');
    press('1');
    frame();
    // The first vertices of the background list after the dots: find a filled dark quad.
    const ImDrawList* list = ImGui::GetBackgroundDrawList();
    int dark = 0;
    for (const ImDrawVert& v : list->VtxBuffer) {
        const ImU32 c = v.col;
        const int r = c & 0xff, g = (c >> 8) & 0xff, b = (c >> 16) & 0xff, a = (c >> 24) & 0xff;
        if (r < 40 && g < 40 && b < 40 && a >= 180)
            ++dark;
    }
    // Two boxes (the mode line, the label by the cursor), each several vertices.
    EXPECT_GE(dark, 8);
}

TEST_F(KeysTest, a_wheel_notch_zooms_twelve_percent_gliding_over_a_few_frames) {
    EXPECT_GE(kWheelZoom, 0.85);
    EXPECT_LE(kWheelZoom, 0.90);
    mouse_at(kViewX + 20, kViewY + 20);  // empty space: about the target plane
    frame();
    const double before = ui_.camera.pose().distance;
    ImGuiIO& io = ImGui::GetIO();
    io.MouseWheel = 1;
    frame();
    io.MouseWheel = 0;
    const double first = ui_.camera.pose().distance / before;
    EXPECT_LT(first, 1.0) << "nothing moved on the notch's frame";
    EXPECT_GT(first, kWheelZoom + 0.01) << "the whole step at once: no glide";
    double last = first;
    int frames = 1;
    while (ui_.tools.wheel_zoom.active() && frames < 100) {
        frame();
        const double now = ui_.camera.pose().distance / before;
        EXPECT_LE(now, last);
        last = now;
        ++frames;
    }
    EXPECT_NEAR(last, kWheelZoom, 1e-12);
    EXPECT_LE(frames, 15) << "a glide longer than a quarter second at 60 Hz";
    // Two notches are two steps.
    io.MouseWheel = -2;
    frame();
    io.MouseWheel = 0;
    finish_wheel_zoom(ui_);
    EXPECT_NEAR(ui_.camera.pose().distance / before, kWheelZoom / (kWheelZoom * kWheelZoom), 1e-12);
}

//! A sphere with a nose toward +z: the mesh's front.
Mesh nosed_sphere() {
    Mesh m = icosphere(3);
    MatrixXd V = m.positions();
    for (int v = 0; v < V.rows(); ++v) {
        if (V(v, 2) > 0.9)
            V(v, 2) += 0.5;
    }
    m.set_positions(V);
    return m;
}

int nearest_to_eye(const Camera& camera, const MatrixXd& V) {
    int best = 0;
    (V.rowwise() - camera.eye().transpose()).rowwise().squaredNorm().minCoeff(&best);
    return best;
}

TEST(PresetViews, front_faces_plus_z_for_a_bare_mesh_and_the_sessions_own_side_otherwise) {
    const Mesh mesh = nosed_sphere();
    const MatrixXd& V = mesh.positions();
    int nose = 0, tail = 0;
    V.col(2).maxCoeff(&nose);
    V.col(2).minCoeff(&tail);
    Document doc;  // a bare mesh: the default three-quarter camera
    UiState ui;
    ui.camera = document_camera(doc, V, 800, 600);
    ui.opening_camera = ui.camera;
    ui.camera.orbit(300, -80);
    preset_view(ui, ViewPreset::Front);
    EXPECT_LT((ui.camera.forward() - Vector3d(0, 0, -1)).norm(), 1e-12);
    EXPECT_EQ(nearest_to_eye(ui.camera, V), nose) << "front does not face the nose";
    preset_view(ui, ViewPreset::Back);
    EXPECT_EQ(nearest_to_eye(ui.camera, V), tail);

    // A session that opens looking at the mesh from -z (yaw 200): that side is its front.
    doc.camera.yaw = 200;
    doc.camera.pitch = 10;
    ui.camera = document_camera(doc, V, 800, 600);
    ui.opening_camera = ui.camera;
    preset_view(ui, ViewPreset::Front);
    EXPECT_LT((ui.camera.forward() - Vector3d(0, 0, 1)).norm(), 1e-12);
    EXPECT_EQ(nearest_to_eye(ui.camera, V), tail);
    preset_view(ui, ViewPreset::Top);
    EXPECT_LT((ui.camera.forward() - Vector3d(0, -1, 0)).norm(), 1e-12);
    preset_view(ui, ViewPreset::Back);
    EXPECT_EQ(nearest_to_eye(ui.camera, V), nose);
}

TEST_F(KeysTest, the_uv_view_draws_markers_at_their_uvs_not_where_the_3d_view_had_them) {
    run({{"type", "parameterize"}, {"method", "harmonic"}, {"vertex", 0}});
    std::vector<int> group;
    for (int v = 0; v < 40; ++v)
        group.push_back(v);
    run({{"type", "add_group"}, {"vertices", group}, {"kind", "handle"}});
    run({{"type", "set_view"}, {"mode", "uv"}});
    ASSERT_TRUE(view_.doc().uv);
    ASSERT_EQ(view_.doc().uv->rows(), editor_.rest().num_vertices());
    ui_.uv_camera = document_camera(view_.doc(), editor_.rest().positions(), kViewW, kViewH);
    ui_.uv_camera_initialized = true;
    mouse_at(-1e6, -1e6);
    frame();
    const ImDrawList* list = ImGui::GetBackgroundDrawList();
    const MatrixXd& uv = *view_.doc().uv;
    const auto window_of = [&](const Camera& camera, const Vector3d& p) {
        const Vector3d q = camera.project(p);
        return Eigen::Vector2d(kViewX + q.x(), kViewY + q.y());
    };
    // Every dot vertex is near a uv marker; a group vertex's 3-D place holds none.
    int dot_vertices = 0;
    for (const ImDrawVert& v : list->VtxBuffer) {
        const Eigen::Vector2d p(v.pos.x, v.pos.y);
        if (p.y() < kViewY + 30)
            continue;  // the mode line
        double nearest = 1e9;
        for (const int g : group)
            nearest = std::min(
                nearest, (p - window_of(ui_.uv_camera, Vector3d(uv(g, 0), uv(g, 1), 0))).norm());
        EXPECT_LE(nearest, 4.0) << "a marker away from every uv";
        ++dot_vertices;
    }
    EXPECT_GE(dot_vertices, 40) << "no markers at all";
    // A group vertex whose 3-D place is far from every uv marker: nothing is drawn there.
    int checked = 0;
    for (const int g : group) {
        const Eigen::Vector2d at3d = window_of(ui_.camera, row3(editor_.rest().positions(), g));
        double nearest_uv = 1e9;
        for (const int h : group)
            nearest_uv =
                std::min(nearest_uv,
                         (at3d - window_of(ui_.uv_camera, Vector3d(uv(h, 0), uv(h, 1), 0))).norm());
        if (nearest_uv < 12)
            continue;
        ++checked;
        for (const ImDrawVert& v : list->VtxBuffer) {
            EXPECT_GT((Eigen::Vector2d(v.pos.x, v.pos.y) - at3d).norm(), 4.0)
                << "vertex " << g << " drawn where the 3-D view had it";
        }
    }
    EXPECT_GE(checked, 5);
}

}  // namespace
}  // namespace lapedit::ui
