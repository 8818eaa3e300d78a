// The window path under Xvfb: a GLFW window with a 3.3 core context draws the scene into the
// same offscreen target and blits it; the window's back buffer must hold exactly the
// offscreen image, and that image must match the headless golden. Registered in ctest as
// render_window_under_xvfb (label "xvfb"), run through xvfb-run.
#include <cstring>
#include <iostream>

// GLFW must not pull in GL/gl.h: the core prototypes come from glcorearb.h.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "engine/geometry/mesh/shapes.h"
#include "engine/render/context.h"
#include "engine/render/gl.h"
#include "engine/render/image_diff.h"
#include "engine/render/renderer.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

Image read_back_buffer(int w, int h) {
    Image image(w, h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    Image flipped(w, h);
    for (int y = 0; y < h; ++y)
        std::memcpy(flipped.pixel(0, y), image.pixel(0, h - 1 - y), 4 * size_t(w));
    return flipped;
}

TEST(RenderWindow, window_shows_the_offscreen_image) {
    ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "run under xvfb-run";
    WindowOptions options;
    options.width = 320;
    options.height = 240;
    options.swap_interval = 0;
    GlfwWindow window(options);
    ASSERT_NE(window.handle(), nullptr);
    EXPECT_EQ(std::string(GlfwWindow::glsl_version()), "#version 330 core");
    const Size2i fb = window.framebuffer_size();
    const Size2i win = window.window_size();
    EXPECT_GT(window.content_scale(), 0.0f);
    ASSERT_GT(fb.width, 0);
    EXPECT_GE(fb.width, win.width);  // HiDPI: the framebuffer is at least the window size
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_GE(major * 10 + minor, 33);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);

    // The same scene as the headless golden_shaded_wireframe test.
    const Mesh mesh = icosphere(2);
    Renderer renderer;
    renderer.set_mesh(mesh);
    Camera camera;
    camera.set_viewport(fb.width, fb.height);
    camera.fit_to_points(mesh.positions());
    camera.orbit(30, -20);
    ViewState view;
    view.show_wireframe = true;
    view.wireframe_width = 1.5f;

    RenderTarget target(fb.width, fb.height);
    for (int frame = 0; frame < 3; ++frame) {
        glfwPollEvents();
        renderer.draw(view, camera, target);
        target.blit_to_default_framebuffer(fb.width, fb.height);
        if (frame < 2)
            window.present();
    }
    glFinish();
    const Image shown = read_back_buffer(fb.width, fb.height);
    const Image offscreen = target.read_pixels();
    const ImageDiffResult same = compare_images(offscreen, shown, {0, 0.0});
    EXPECT_TRUE(same.match) << same.summary();
    EXPECT_FALSE(is_uniform(shown));

    if (fb.width == 320 && fb.height == 240) {
        const Image golden =
            read_image(test::source_path("tests/golden/render_shaded_wireframe.png"));
        ImageDiffOptions options_diff;
        options_diff.channel_threshold = 16;
        options_diff.max_differing_fraction = 0.005;
        const ImageDiffResult r = compare_images(golden, shown, options_diff);
        std::cout << "window vs headless golden: " << r.summary() << "\n";
        if (!r.match) {
            const std::string dir = test::temp_dir();
            write_png(dir + "/window.png", shown);
            write_png(dir + "/diff.png", r.diff);
            ADD_FAILURE() << "window differs from the headless golden: " << r.summary() << " ("
                          << dir << ")";
        }
    }
}

}  // namespace
}  // namespace lapedit
