#include "app/lapedit/gui_main.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <iostream>
#include <vector>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#define GLFW_INCLUDE_NONE
#include <filesystem>

#include <GLFW/glfw3.h>

#include "engine/render/context.h"
#include "engine/render/image.h"
#include "engine/render/render_target.h"

namespace lapedit {
namespace {

//! ImGui's context and backends, shut down in reverse order even when a frame throws.
struct ImGuiSession {
    explicit ImGuiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;  // layout is code: no imgui.ini next to the user's files
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init(GlfwWindow::glsl_version());
    }
    ~ImGuiSession() {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

//! lapedit-window-N.png with the first N not taken, in the working directory.
std::string next_window_shot_name() {
    for (int i = 1;; ++i) {
        const std::string name = "lapedit-window-" + std::to_string(i) + ".png";
        if (!std::filesystem::exists(name))
            return name;
    }
}

//! What the window's callbacks reach through glfwGetWindowUserPointer.
struct WindowHooks {
    EditorApp* app = nullptr;
    //! ImGui 1.86 reads key state once per frame, so a key pressed and released within one
    //! event poll (a quick tap on a slow llvmpipe frame, or xdotool) would never be seen: such
    //! a release is held back until the frame has run.
    GLFWkeyfun imgui_key_callback = nullptr;
    std::vector<int> pressed_this_poll;
    std::vector<std::array<int, 4>> held_releases;  // key, scancode, action, mods
};

void on_drop(GLFWwindow* window, int count, const char** paths) {
    auto* hooks = static_cast<WindowHooks*>(glfwGetWindowUserPointer(window));
    for (int i = 0; hooks && hooks->app && i < count; ++i)
        hooks->app->request_open(paths[i]);  // the first one that can be opened is
}

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
    auto* hooks = static_cast<WindowHooks*>(glfwGetWindowUserPointer(window));
    if (!hooks || !hooks->imgui_key_callback)
        return;
    auto& pressed = hooks->pressed_this_poll;
    if (action == GLFW_PRESS) {
        pressed.push_back(key);
    } else if (action == GLFW_RELEASE &&
               std::find(pressed.begin(), pressed.end(), key) != pressed.end()) {
        hooks->held_releases.push_back({key, scancode, action, mods});
        return;
    }
    hooks->imgui_key_callback(window, key, scancode, action, mods);
}

void release_held_keys(GLFWwindow* window, WindowHooks& hooks) {
    for (const auto& [key, scancode, action, mods] : hooks.held_releases)
        hooks.imgui_key_callback(window, key, scancode, action, mods);
    hooks.held_releases.clear();
    hooks.pressed_this_poll.clear();
}

}  // namespace

int run_editor_window(AppOptions options) {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) {
        std::cerr << "lapedit: no display (DISPLAY is unset). Replay a session headlessly with\n"
                     "  lapedit replay session.json --out DIR\n";
        return 1;
    }
    try {
        WindowOptions wo;
        wo.width = options.window_width;
        wo.height = options.window_height;
        wo.title = "lapedit";
        GlfwWindow window(wo);
        ImGuiSession imgui(window.handle());
        const std::string window_shot = options.window_shot;
        const std::string dump_dir = options.dump_on_exit;
        int idle_frames = 0;
        EditorApp app(std::move(options));
        WindowHooks hooks;
        hooks.app = &app;
        glfwSetWindowUserPointer(window.handle(), &hooks);
        glfwSetDropCallback(window.handle(), on_drop);
        // ImGui installed its callbacks; ours goes in front of its key callback.
        hooks.imgui_key_callback = glfwSetKeyCallback(window.handle(), on_key);
        std::string title;
        while (!window.should_close() && !app.quit_requested()) {
            // Idle: sleep until an event (or a short timeout for background results).
            if (app.animating()) {
                glfwPollEvents();
            } else {
                glfwWaitEventsTimeout(0.1);
            }
            const std::string want = "lapedit - " +
                                     (app.mesh_path().empty() ? "untitled" : app.mesh_path()) +
                                     (app.unsaved() ? " *" : "");
            if (want != title) {
                title = want;
                glfwSetWindowTitle(window.handle(), title.c_str());
            }
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            const Size2i win = window.window_size(), fb = window.framebuffer_size();
            app.frame({win.width, win.height, fb.width, fb.height});
            // F12: the whole window (with panels) as a PNG; --window-shot: once idle, then quit.
            const bool f12 = ImGui::IsKeyPressed(GLFW_KEY_F12, false);
            idle_frames = app.animating() ? 0 : idle_frames + 1;
            if (f12 || (!window_shot.empty() && idle_frames >= 3)) {
                const std::string path = f12 ? next_window_shot_name() : window_shot;
                try {
                    write_png(path, read_default_framebuffer(fb.width, fb.height));
                    std::cout << "lapedit: wrote " << path << "\n";
                } catch (const std::exception& e) {
                    std::cerr << "lapedit: " << e.what() << "\n";
                }
                if (!f12)
                    break;
            }
            // Ctrl+Q quits (the window manager's close button does too).
            const bool quit_key = ImGui::GetIO().KeyCtrl && !ImGui::GetIO().WantTextInput &&
                                  ImGui::IsKeyPressed(GLFW_KEY_Q, false);
            const bool exiting = quit_key || window.should_close() || app.quit_requested();
            if (!dump_dir.empty() && exiting) {
                // The frame just drawn is the last one the person saw.
                std::string error = app.dump(dump_dir);
                try {
                    write_png(dump_dir + "/window.png",
                              read_default_framebuffer(fb.width, fb.height));
                } catch (const std::exception& e) {
                    error = e.what();
                }
                if (!error.empty())
                    std::cerr << "lapedit: --dump-on-exit: " << error << "\n";
            }
            window.present();
            release_held_keys(window.handle(), hooks);
            if (quit_key)
                break;
        }
        glfwSetWindowUserPointer(window.handle(), nullptr);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "lapedit: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace lapedit
