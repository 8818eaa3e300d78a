#pragma once

//! \file Where GL runs: a window (GLFW) or headless (EGL surfaceless, the replay and test
//! path). Both draw the scene into the same offscreen RenderTarget; a window then blits it to
//! its back buffer, so the two give the same image. One thread owns a context.

#include <memory>
#include <string>

struct GLFWwindow;

namespace lapedit {

struct Size2i {
    int width = 0;
    int height = 0;
};

//! The narrow interface the renderer needs from a context backend.
class RenderContext {
public:
    virtual ~RenderContext() = default;
    RenderContext() = default;
    RenderContext(const RenderContext&) = delete;
    RenderContext& operator=(const RenderContext&) = delete;

    //! Binds the context to the calling thread.
    virtual void make_current() = 0;
    //! Size in pixels of what is presented (window back buffer; the requested size headless).
    virtual Size2i framebuffer_size() const = 0;
    //! Shows the back buffer (a buffer swap); a no-op headless.
    virtual void present() = 0;

    //! GL_VERSION and GL_RENDERER of the current context, e.g. "4.5 (Core Profile) Mesa
    //! 22.3.6 / llvmpipe (LLVM 15.0.6, 256 bits)". Call with the context current.
    std::string description() const;
};

//! An OpenGL 3.3+ core context on Mesa's surfaceless EGL platform: needs no display server
//! (DISPLAY may be unset) and renders only into framebuffer objects. It is current on return.
//! \throw RenderException naming the EGL call that failed and its error code.
std::unique_ptr<RenderContext> create_headless_context(int width, int height);

struct WindowOptions {
    int width = 1280;  //!< window units (the framebuffer may be larger on HiDPI screens)
    int height = 800;
    std::string title = "lapedit";
    bool visible = true;
    //! 1 = wait for vertical sync, 0 = present immediately.
    int swap_interval = 1;
};

//! A GLFW window with an OpenGL 3.3 core, forward-compatible context (the hints of Dear
//! ImGui's example_glfw_opengl3), current on return. It initializes GLFW and terminates it on
//! destruction, so keep one window per process. Events, input and ImGui belong to the caller
//! (ui/, app/): use handle() for them.
class GlfwWindow final : public RenderContext {
public:
    //! \throw RenderException if GLFW cannot initialize or the window cannot be created (the
    //! message carries GLFW's description).
    explicit GlfwWindow(const WindowOptions& options = {});
    ~GlfwWindow() override;

    void make_current() override;
    //! Framebuffer pixels (glfwGetFramebufferSize).
    Size2i framebuffer_size() const override;
    void present() override;

    GLFWwindow* handle() const { return window_; }
    //! Window units (glfwGetWindowSize); cursor positions come in these.
    Size2i window_size() const;
    //! Content scale of the monitor (glfwGetWindowContentScale): the ViewState pixel_scale.
    float content_scale() const;
    bool should_close() const;
    //! The shader version line for ImGui's OpenGL3 backend.
    static constexpr const char* glsl_version() { return "#version 330 core"; }

private:
    GLFWwindow* window_ = nullptr;
};

}  // namespace lapedit
