// GLFW must not pull in GL/gl.h: the core prototypes come from glcorearb.h.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "engine/render/context.h"
#include "engine/render/render_error.h"

namespace lapedit {

namespace {

std::string glfw_reason() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description ? description : "unknown reason";
}

}  // namespace

GlfwWindow::GlfwWindow(const WindowOptions& options) {
    if (!glfwInit())
        throw RenderException("GlfwWindow: glfwInit failed: " + glfw_reason());
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    // The scene is drawn into a RenderTarget and blitted: the window needs no depth or MSAA.
    glfwWindowHint(GLFW_DEPTH_BITS, 0);
    glfwWindowHint(GLFW_STENCIL_BITS, 8);
    glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
    window_ =
        glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
    if (!window_) {
        const std::string reason = glfw_reason();
        glfwTerminate();
        throw RenderException("GlfwWindow: cannot create a " + std::to_string(options.width) + "x" +
                              std::to_string(options.height) +
                              " window with OpenGL 3.3 core: " + reason);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(options.swap_interval);
}

GlfwWindow::~GlfwWindow() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

void GlfwWindow::make_current() {
    glfwMakeContextCurrent(window_);
}

Size2i GlfwWindow::framebuffer_size() const {
    Size2i size;
    glfwGetFramebufferSize(window_, &size.width, &size.height);
    return size;
}

void GlfwWindow::present() {
    glfwSwapBuffers(window_);
}

Size2i GlfwWindow::window_size() const {
    Size2i size;
    glfwGetWindowSize(window_, &size.width, &size.height);
    return size;
}

float GlfwWindow::content_scale() const {
    float x = 1.0f, y = 1.0f;
    glfwGetWindowContentScale(window_, &x, &y);
    return x;
}

bool GlfwWindow::should_close() const {
    return glfwWindowShouldClose(window_) != 0;
}

}  // namespace lapedit
