#pragma once

// The whole editor (EditorApp: ImGui interface, tools, scene) running in a headless EGL
// context: frames are drawn into an offscreen "window", and input is simulated through ImGui's
// IO exactly as the GLFW backend would feed it.

#include <memory>

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include "app/lapedit/editor_app.h"
#include "engine/render/context.h"
#include "engine/render/render_target.h"

namespace lapedit::test {

class HeadlessEditor {
public:
    HeadlessEditor(AppOptions options, int width = 1280, int height = 800)
        : width_(width), height_(height) {
        context_ = create_headless_context(width, height);
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        // The GLFW backend's key map (GLFW key codes index KeysDown).
        io.KeyMap[ImGuiKey_Space] = 32;
        io.KeyMap[ImGuiKey_Delete] = 261;
        io.KeyMap[ImGuiKey_Backspace] = 259;
        io.KeyMap[ImGuiKey_Escape] = 256;
        io.KeyMap[ImGuiKey_Enter] = 257;
        io.KeyMap[ImGuiKey_Z] = 'Z';
        io.KeyMap[ImGuiKey_Y] = 'Y';
        ImGui_ImplOpenGL3_Init("#version 330 core");
        window_ = std::make_unique<RenderTarget>(width, height, 0);
        app_ = std::make_unique<EditorApp>(std::move(options));
    }
    ~HeadlessEditor() {
        app_.reset();
        window_.reset();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui::DestroyContext();
    }

    EditorApp& app() { return *app_; }
    ImGuiIO& io() { return ImGui::GetIO(); }

    //! One frame at 60 Hz nominal.
    void frame() {
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(float(width_), float(height_));
        io.DisplayFramebufferScale = ImVec2(1, 1);
        io.DeltaTime = 1.0f / 60.0f;
        ImGui_ImplOpenGL3_NewFrame();
        app_->frame({width_, height_, width_, height_, window_->framebuffer_id()});
    }
    void frames(int n) {
        for (int i = 0; i < n; ++i)
            frame();
    }
    //! Frames until the editor has no background work (at most `limit` frames).
    void settle(int limit = 2000) {
        for (int i = 0; i < limit && app_->animating(); ++i)
            frame();
        frames(2);
    }
    //! The whole window, panels included.
    Image window_image() {
        return read_default_framebuffer(width_, height_, window_->framebuffer_id());
    }

private:
    int width_, height_;
    std::unique_ptr<RenderContext> context_;
    std::unique_ptr<RenderTarget> window_;
    std::unique_ptr<EditorApp> app_;
};

}  // namespace lapedit::test
