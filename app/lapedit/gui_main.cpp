#include "app/lapedit/gui_main.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/render/context.h"
#include "engine/render/image.h"
#include "engine/render/render_target.h"
#include "ui/input_queue.h"

namespace lapedit {
namespace {

//! ImGui's context and backends, shut down in reverse order even when a frame throws. The GLFW
//! backend installs no callbacks: ours queue the events (ui/input_queue.h).
struct ImGuiSession {
    explicit ImGuiSession(GLFWwindow* window) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;  // layout is code: no imgui.ini next to the user's files
        // A blinking text cursor would need a frame twice a second in an idle editor.
        io.ConfigInputTextCursorBlink = false;
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForOpenGL(window, false);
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
    ui::InputQueue input;
};

WindowHooks* hooks_of(GLFWwindow* window) {
    return static_cast<WindowHooks*>(glfwGetWindowUserPointer(window));
}

void push(GLFWwindow* window, const ui::InputEvent& e) {
    if (WindowHooks* hooks = hooks_of(window))
        hooks->input.push(e);
}

using Type = ui::InputEvent::Type;

void on_cursor_pos(GLFWwindow* window, double x, double y) {
    push(window, {.type = Type::CursorPos, .x = x, .y = y});
}
void on_cursor_enter(GLFWwindow* window, int entered) {
    ImGui_ImplGlfw_CursorEnterCallback(window, entered);
    if (!entered) {
        push(window, {.type = Type::CursorLeave});
    } else {
        double x = 0, y = 0;
        glfwGetCursorPos(window, &x, &y);
        push(window, {.type = Type::CursorPos, .x = x, .y = y});
    }
}
void on_mouse_button(GLFWwindow* window, int button, int action, int) {
    push(window, {.type = Type::MouseButton, .code = button, .down = action == GLFW_PRESS});
}
void on_scroll(GLFWwindow* window, double dx, double dy) {
    push(window, {.type = Type::Scroll, .x = dx, .y = dy});
}
void on_key(GLFWwindow* window, int key, int, int action, int) {
    if (action == GLFW_REPEAT) {
        // ImGui repeats held keys itself; the event only has to wake the loop for a frame.
        glfwPostEmptyEvent();
        if (WindowHooks* hooks = hooks_of(window); hooks && hooks->app)
            hooks->app->note_input();
        return;
    }
    push(window, {.type = Type::Key, .code = key, .down = action == GLFW_PRESS});
}
void on_char(GLFWwindow* window, unsigned int c) {
    push(window, {.type = Type::Char, .code = static_cast<int>(c)});
}
void on_focus(GLFWwindow* window, int focused) {
    ImGui_ImplGlfw_WindowFocusCallback(window, focused);
    if (!focused)
        push(window, {.type = Type::FocusLost});
}
void on_drop(GLFWwindow* window, int count, const char** paths) {
    WindowHooks* hooks = hooks_of(window);
    for (int i = 0; hooks && hooks->app && i < count; ++i)
        hooks->app->request_open(paths[i]);  // the first one that can be opened is
}
//! The window manager's close button asks as File > Quit and Ctrl+Q do.
void on_close(GLFWwindow* window) {
    glfwSetWindowShouldClose(window, GLFW_FALSE);
    if (WindowHooks* hooks = hooks_of(window); hooks && hooks->app)
        hooks->app->request_quit();
}

void install_callbacks(GLFWwindow* window) {
    glfwSetCursorPosCallback(window, on_cursor_pos);
    glfwSetCursorEnterCallback(window, on_cursor_enter);
    glfwSetMouseButtonCallback(window, on_mouse_button);
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, on_char);
    glfwSetWindowFocusCallback(window, on_focus);
    glfwSetDropCallback(window, on_drop);
    glfwSetWindowCloseCallback(window, on_close);
}

//! LAPEDIT_TEST_FRAME_DELAY_MS: a pause added to every drawn frame, so the GUI tests can make
//! frames as slow as a 104K mesh on llvmpipe makes them (input must survive them).
std::chrono::milliseconds test_frame_delay() {
    const char* value = std::getenv("LAPEDIT_TEST_FRAME_DELAY_MS");
    return std::chrono::milliseconds(value ? std::max(0, std::atoi(value)) : 0);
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
        const auto frame_delay = test_frame_delay();
        int idle_frames = 0;
        EditorApp app(std::move(options));
        WindowHooks hooks;
        hooks.app = &app;
        glfwSetWindowUserPointer(window.handle(), &hooks);
        install_callbacks(window.handle());
        {
            double x = 0, y = 0;
            glfwGetCursorPos(window.handle(), &x, &y);
            hooks.input.push({.type = Type::CursorPos, .x = x, .y = y});
        }
        std::string title;
        while (!app.quit_requested()) {
            // Draw only when something changed: queued input, a drag, a new result, a job's
            // progress, ImGui settling after a change. Otherwise sleep until an event, waking
            // for background work and autosave (EditorApp::idle_timeout).
            const bool forced = !window_shot.empty();
            if (!hooks.input.empty() || forced || app.frame_needed()) {
                glfwPollEvents();
            } else {
                const double timeout = app.idle_timeout();
                if (std::isfinite(timeout))
                    glfwWaitEventsTimeout(timeout);
                else
                    glfwWaitEvents();
            }
            app.idle();
            if (hooks.input.empty() && !forced && !app.frame_needed())
                continue;

            const std::string want = "lapedit - " +
                                     (app.mesh_path().empty() ? "untitled" : app.mesh_path()) +
                                     (app.unsaved() ? " *" : "");
            if (want != title) {
                title = want;
                glfwSetWindowTitle(window.handle(), title.c_str());
            }
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();  // display size, time step, cursor shape
            // Also with nothing queued: next_frame() then keeps the held keys and buttons but not
            // the last frame's characters and wheel steps, which would otherwise count twice.
            const bool input = !hooks.input.empty();
            ui::apply_input_frame(hooks.input.next_frame());
            if (input)
                app.note_input();
            const Size2i win = window.window_size(), fb = window.framebuffer_size();
            app.frame({win.width, win.height, fb.width, fb.height});
            if (frame_delay.count() > 0)
                std::this_thread::sleep_for(frame_delay);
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
            if (!dump_dir.empty() && app.quit_requested()) {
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
        }
        glfwSetWindowUserPointer(window.handle(), nullptr);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "lapedit: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace lapedit
