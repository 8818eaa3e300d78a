#include "engine/render/render_target.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "engine/render/gl.h"
#include "engine/render/render_error.h"

namespace lapedit {

RenderTarget::RenderTarget(int width, int height, int samples) {
    if (width < 1 || height < 1)
        throw RenderException("RenderTarget: size must be positive, got " + std::to_string(width) +
                              " by " + std::to_string(height));
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples_ = std::clamp(samples, 0, static_cast<int>(max_samples));
    width_ = width;
    height_ = height;
    allocate();
}

RenderTarget::~RenderTarget() {
    release();
}

void RenderTarget::release() {
    if (draw_fbo_ && draw_fbo_ != resolve_fbo_)
        glDeleteFramebuffers(1, &draw_fbo_);
    if (resolve_fbo_)
        glDeleteFramebuffers(1, &resolve_fbo_);
    for (GLuint rb : {draw_color_, draw_depth_, resolve_color_})
        if (rb)
            glDeleteRenderbuffers(1, &rb);
    draw_fbo_ = draw_color_ = draw_depth_ = resolve_fbo_ = resolve_color_ = 0;
}

void RenderTarget::allocate() {
    auto check = [&](const char* which) {
        const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            release();
            throw RenderException(std::string("RenderTarget: ") + which + " framebuffer of " +
                                  std::to_string(width_) + "x" + std::to_string(height_) +
                                  " is incomplete (status " + std::to_string(status) + ")");
        }
    };

    // Resolve buffer: what screenshots read and windows blit from.
    glGenFramebuffers(1, &resolve_fbo_);
    glGenRenderbuffers(1, &resolve_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_, height_);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_color_);

    if (samples_ > 0) {
        glGenFramebuffers(1, &draw_fbo_);
        glGenRenderbuffers(1, &draw_color_);
        glBindRenderbuffer(GL_RENDERBUFFER, draw_color_);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width_, height_);
        glGenRenderbuffers(1, &draw_depth_);
        glBindRenderbuffer(GL_RENDERBUFFER, draw_depth_);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH_COMPONENT24, width_,
                                         height_);
        glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  draw_color_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  draw_depth_);
        check("multisampled");
        glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        check("resolve");
    } else {
        // Single-sampled: draw straight into the resolve buffer, with a depth attachment.
        draw_fbo_ = resolve_fbo_;
        glGenRenderbuffers(1, &draw_depth_);
        glBindRenderbuffer(GL_RENDERBUFFER, draw_depth_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_, height_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  draw_depth_);
        check("single-sampled");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void RenderTarget::resize(int width, int height) {
    if (width == width_ && height == height_)
        return;
    if (width < 1 || height < 1)
        throw RenderException("RenderTarget::resize: size must be positive, got " +
                              std::to_string(width) + " by " + std::to_string(height));
    release();
    width_ = width;
    height_ = height;
    allocate();
}

void RenderTarget::bind_for_drawing() const {
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    glViewport(0, 0, width_, height_);
}

void RenderTarget::resolve() const {
    if (draw_fbo_ == resolve_fbo_)
        return;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image RenderTarget::read_pixels() const {
    Image image(width_, height_);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    // GL's first row is the bottom one.
    const size_t row = 4 * static_cast<size_t>(width_);
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < height_ / 2; ++y) {
        std::uint8_t* a = &image.rgba[y * row];
        std::uint8_t* b = &image.rgba[(height_ - 1 - y) * row];
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
    return image;
}

void RenderTarget::blit_to_default_framebuffer(int width, int height) const {
    blit_to_default_framebuffer(0, 0, width, height);
}

void RenderTarget::blit_to_default_framebuffer(int x, int y, int width, int height) const {
    blit_to_framebuffer(0, x, y, width, height);
}

void RenderTarget::blit_to_framebuffer(unsigned int framebuffer, int x, int y, int width,
                                       int height) const {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    const bool same = width == width_ && height == height_;
    glBlitFramebuffer(0, 0, width_, height_, x, y, x + width, y + height, GL_COLOR_BUFFER_BIT,
                      same ? GL_NEAREST : GL_LINEAR);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void clear_default_framebuffer(int width, int height, float r, float g, float b,
                               unsigned int framebuffer) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, width, height);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
}

void bind_window_framebuffer(unsigned int framebuffer, int width, int height) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, width, height);
}

Image read_default_framebuffer(int width, int height, unsigned int framebuffer) {
    Image image(width, height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glReadBuffer(framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    // GL's rows go bottom-up; images go top-down.
    const size_t row = static_cast<size_t>(width) * 4;
    for (int y = 0; y < height / 2; ++y) {
        std::swap_ranges(image.rgba.begin() + y * row, image.rgba.begin() + (y + 1) * row,
                         image.rgba.begin() + (height - 1 - y) * row);
    }
    for (size_t i = 3; i < image.rgba.size(); i += 4)
        image.rgba[i] = 255;  // the window is opaque whatever its alpha channel holds
    return image;
}

}  // namespace lapedit
