// Headless OpenGL through EGL on Mesa's surfaceless platform (no X, no Wayland, no GBM device):
// the context has no default framebuffer and everything is drawn into FBOs.
#include <cstdio>
#include <string>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "engine/render/context.h"
#include "engine/render/render_error.h"

namespace lapedit {

namespace {

[[noreturn]] void fail(const char* call) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
    throw RenderException(std::string("create_headless_context: ") + call + " failed (EGL error " +
                          code + ")");
}

class EglContext final : public RenderContext {
public:
    EglContext(int width, int height) : size_{width, height} {
        const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!get_platform_display)
            fail("eglGetProcAddress(eglGetPlatformDisplayEXT)");
        display_ =
            get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display_ == EGL_NO_DISPLAY)
            fail("eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA)");
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor))
            fail("eglInitialize");
        if (!eglBindAPI(EGL_OPENGL_API))
            fail("eglBindAPI(EGL_OPENGL_API)");

        // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which surfaceless has none of.
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                            EGL_PBUFFER_BIT,
                                            EGL_RENDERABLE_TYPE,
                                            EGL_OPENGL_BIT,
                                            EGL_RED_SIZE,
                                            8,
                                            EGL_GREEN_SIZE,
                                            8,
                                            EGL_BLUE_SIZE,
                                            8,
                                            EGL_ALPHA_SIZE,
                                            8,
                                            EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count < 1)
            fail("eglChooseConfig");

        const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                             3,
                                             EGL_CONTEXT_MINOR_VERSION,
                                             3,
                                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                             EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                             EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
        if (context_ == EGL_NO_CONTEXT)
            fail("eglCreateContext(OpenGL 3.3 core)");
        make_current();
    }

    ~EglContext() override {
        if (eglGetCurrentContext() == context_)
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
        // No eglTerminate: the display is shared by every context of the process.
    }

    void make_current() override {
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            fail("eglMakeCurrent(surfaceless)");
    }
    Size2i framebuffer_size() const override { return size_; }
    void present() override {}

private:
    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    Size2i size_;
};

}  // namespace

std::unique_ptr<RenderContext> create_headless_context(int width, int height) {
    if (width < 1 || height < 1)
        throw RenderException("create_headless_context: size must be positive, got " +
                              std::to_string(width) + " by " + std::to_string(height));
    return std::make_unique<EglContext>(width, height);
}

}  // namespace lapedit
