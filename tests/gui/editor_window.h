#pragma once

// The editor window of the GUI end-to-end tests (test_gui_e2e, test_gui_recovery): started as a
// child process under the test's Xvfb, driven by X input, and the geometry the tests need to aim
// at vertices: the camera the editor starts with and how window positions map to viewport
// pixels. Header-only: each test binary is one translation unit plus gui_driver.cpp.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/edit/editor.h"
#include "engine/geometry/io/io.h"
#include "engine/render/camera.h"
#include "engine/render/image.h"
#include "engine/render/picking.h"
#include "engine/scene/document_scene.h"
#include "tests/gui/gui_driver.h"
#include "tests/gui/gui_layout.h"
#include "tests/unit/support.h"

namespace lapedit::test {

using Clock = std::chrono::steady_clock;

constexpr int kWidth = 1280, kHeight = 800;
//! How long Z is held for Ctrl+Z: at least one frame, well under ImGui's key repeat delay
//! (0.25 s), since a repeat would undo twice.
constexpr Millis kRepeatableKeyHold(100);

inline double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

//! Where a cursor ray through viewport point `c` meets the plane through `through` parallel to
//! the screen: where a dragged point goes.
inline Vector3d on_view_plane(const Camera& camera, const Vector3d& through,
                              const Eigen::Vector2d& c) {
    const Ray ray = camera.ray_through_pixel(c.x(), c.y());
    const Vector3d n = camera.forward();
    return ray.at((through - ray.origin).dot(n) / ray.direction.dot(n));
}

inline Vector3d json_point(const nlohmann::json& j) {
    return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

inline std::string str(const Vector3d& p) {
    std::ostringstream s;
    s.precision(17);
    s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
    return s.str();
}

//! What the test knows about the window: the camera it starts with and how window positions
//! map to viewport pixels.
struct View {
    WindowLayout layout{kWidth, kHeight};
    Camera camera;
    //! Window position (cursor, integer) to the viewport pixel coordinates the tools use.
    Eigen::Vector2d to_viewport(const Eigen::Vector2i& w) const {
        return {double(w.x() - layout.viewport_x()), double(w.y() - layout.viewport_y())};
    }
    Eigen::Vector2i to_window(const Vector3d& p) const {
        const Vector3d q = camera.project(p);
        return {int(std::lround(q.x())) + layout.viewport_x(),
                int(std::lround(q.y())) + layout.viewport_y()};
    }
};

//! The window position over vertex `v` where picking finds `v` at that pixel and its eight
//! neighbours (so a press there selects it without depending on rounding), or nothing.
inline std::optional<Eigen::Vector2i> aim_at(const View& view, const Picker& picker,
                                             const Mesh& mesh, int v) {
    const Eigen::Vector2i w = view.to_window(mesh.positions().row(v).transpose());
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector2d c = view.to_viewport(w + Eigen::Vector2i(dx, dy));
            if (c.x() < 20 || c.y() < 20 || c.x() > view.layout.viewport_width() - 20 ||
                c.y() > view.layout.viewport_height() - 20) {
                return std::nullopt;
            }
            const auto hit = picker.pick(view.camera.ray_through_pixel(c.x(), c.y()));
            if (!hit || hit->vertex != v)
                return std::nullopt;
        }
    }
    return w;
}

//! The bar as the editor opens it: its rest mesh, the camera the editor starts with (as
//! EditorApp computes it) and a picker over the rest pose.
struct BarScene {
    std::string mesh_path = source_path("assets/meshes/bar.off");
    Mesh rest = read_mesh(mesh_path);
    double diag =
        (rest.positions().colwise().maxCoeff() - rest.positions().colwise().minCoeff()).norm();
    View view = [this] {
        View v;
        const Editor editor(rest);
        v.camera = document_camera(editor.document(), rest.positions(), v.layout.viewport_width(),
                                   v.layout.viewport_height());
        return v;
    }();
    Picker picker{rest};
};

//! The vertices the GUI tests click: the rightmost and the leftmost one of the picture that
//! aim_at can hit (vertex -1 if none can), with their window positions.
struct AimedEnds {
    int right = -1, left = -1;
    Eigen::Vector2i at_right, at_left;
};
inline AimedEnds aimed_ends(const BarScene& bar) {
    AimedEnds e;
    for (int v = 0; v < bar.rest.num_vertices(); ++v) {
        const auto w = aim_at(bar.view, bar.picker, bar.rest, v);
        if (!w)
            continue;
        if (e.right < 0 || w->x() > e.at_right.x())
            e.right = v, e.at_right = *w;
        if (e.left < 0 || w->x() < e.at_left.x())
            e.left = v, e.at_left = *w;
    }
    return e;
}

//! The editor window and the input it gets; every step logs what it does.
class EditorWindow {
public:
    //! \param env  more environment for the editor (e.g. LAPEDIT_TEST_FRAME_DELAY_MS).
    //! \param name  what its logs in `dir` are called (`name`.out, .err; a second editor
    //!              started in the same folder gets another name).
    EditorWindow(const std::string& dir, const std::string& mesh, std::vector<std::string> env = {},
                 const std::string& name = "lapedit")
        : dir_(dir), input_(dir + "/" + name + "-xdotool") {
        env.push_back("LAPEDIT_STATE_DIR=" + dir + "/state");
        app_ = std::make_unique<Process>(
            std::vector<std::string>{
                lapedit_binary(), mesh,
                "--window-size=" + std::to_string(kWidth) + "x" + std::to_string(kHeight),
                "--save-as=" + dir + "/e2e.json", "--dump-on-exit=" + dir + "/dump"},
            env, dir, dir + "/" + name + ".out", dir + "/" + name + ".err");
    }

    Process& app() { return *app_; }
    XInput& input() { return input_; }

    //! Waits for the window and its first frames; gives it the keyboard focus.
    void open() {
        // Polls: generous limits cost nothing on an idle machine and ride out a loaded one
        // (a CI machine building in parallel took more than 30 s to map the second window).
        window_ = input_.wait_for_window("^lapedit", Millis(120000));
        // The main loop names the window after the mesh before its first frame.
        require(wait_until([&] { return title().rfind("lapedit - ", 0) == 0; }, Millis(120000)),
                "the window title never named the mesh");
        geometry_ = input_.window_geometry(window_);
        if (geometry_.width != kWidth || geometry_.height != kHeight) {
            throw GuiTestError("window is " + std::to_string(geometry_.width) + "x" +
                               std::to_string(geometry_.height) + ", asked for " +
                               std::to_string(kWidth) + "x" + std::to_string(kHeight));
        }
        input_.xdotool({"windowfocus", "--sync", std::to_string(window_)});
        pause_step(2);
    }

    std::string title() { return input_.window_name(window_); }
    bool unsaved() {
        const std::string t = title();
        return t.size() >= 2 && t.substr(t.size() - 2) == " *";
    }
    void require(bool ok, const std::string& what) {
        if (!ok)
            throw GuiTestError(what);
    }
    bool wait_until(const std::function<bool()>& c, Millis timeout) {
        return test::wait_until(
            [&] {
                if (!app_->running())
                    throw GuiTestError("lapedit exited early");
                return c();
            },
            timeout);
    }

    //! Moves the pointer to a window position (steps > 1: along a line, a frame per step).
    void move_to(const Eigen::Vector2i& w, int steps = 1) {
        const Eigen::Vector2d from = cursor_.cast<double>();
        for (int i = 1; i <= steps; ++i) {
            const Eigen::Vector2d p = from + (w.cast<double>() - from) * (double(i) / steps);
            const Eigen::Vector2i q(int(std::lround(p.x())), int(std::lround(p.y())));
            input_.move(geometry_.x + q.x(), geometry_.y + q.y());
            pause_step();
        }
        cursor_ = w;
    }
    void press() {
        input_.button_down(1);
        pause_step();
    }
    void release() {
        input_.button_up(1);
        pause_step();
    }
    void hold(const std::string& key) {
        input_.key_down(key);
        pause_step();
    }
    void let_go(const std::string& key) {
        input_.key_up(key);
        pause_step();
    }
    void tap(const std::string& key, Millis hold) {
        input_.key_down(key);
        std::this_thread::sleep_for(hold);
        input_.key_up(key);
        pause_step();
    }
    void tap(const std::string& key) { tap(key, input_step()); }

    //! One xdotool run of `steps` ("mousemove" steps take window positions, made screen
    //! positions here): its events follow each other by the `sleep` steps only, with no pause
    //! for a frame, as fast input does.
    void burst(const std::vector<std::vector<std::string>>& steps) {
        std::vector<std::string> args;
        for (const auto& step : steps) {
            if (step.at(0) == "mousemove") {
                args.push_back("mousemove");
                args.push_back(std::to_string(geometry_.x + std::stoi(step.at(1))));
                args.push_back(std::to_string(geometry_.y + std::stoi(step.at(2))));
            } else {
                args.insert(args.end(), step.begin(), step.end());
            }
        }
        input_.xdotool(args);
    }

    //! Ctrl+S, then waits until the session file exists and the title shows no change.
    void save(const std::string& session_path) {
        hold("ctrl");
        tap("s");
        let_go("ctrl");
        require(wait_until([&] { return std::filesystem::exists(session_path) && !unsaved(); },
                           Millis(60000)),
                "Ctrl+S did not save " + session_path);
    }
    //! Ctrl+Q (no pause after it: the window may be gone).
    void quit() {
        hold("ctrl");
        input_.key_down("q");
        std::this_thread::sleep_for(input_step());
        input_.key_up("q");
        input_.key_up("ctrl");
    }

    //! F12: the editor writes lapedit-window-N.png into its working directory, N the first
    //! number not taken (also by an earlier editor in the same folder).
    Image window_shot() {
        std::string path;
        for (int n = 1; path.empty() || std::filesystem::exists(path); ++n)
            path = dir_ + "/lapedit-window-" + std::to_string(n) + ".png";
        tap("F12");
        Image image;
        const bool ok = wait_until(
            [&] {
                if (!std::filesystem::exists(path))
                    return false;
                try {
                    image = read_image(path);  // written in one frame: retried until complete
                    return image.width == kWidth && image.height == kHeight;
                } catch (const std::exception&) {
                    return false;
                }
            },
            Millis(20000));
        require(ok, "F12 did not write " + path);
        return image;
    }

private:
    std::string dir_;
    XInput input_;
    std::unique_ptr<Process> app_;
    unsigned long window_ = 0;
    XInput::Geometry geometry_;
    Eigen::Vector2i cursor_ = Eigen::Vector2i(kWidth / 2, kHeight / 2);
};

}  // namespace lapedit::test
