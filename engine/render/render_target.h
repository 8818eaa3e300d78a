#pragma once

//! \file An offscreen framebuffer of any size: every frame, window or headless, is drawn here,
//! so a screenshot and the window show the same pixels.

#include "engine/render/image.h"

namespace lapedit {

//! Colour + depth framebuffer, multisampled when samples > 0, with a single-sampled resolve
//! buffer that screenshots read and windows blit from. Requires a current context for every
//! call, including destruction.
class RenderTarget {
public:
    //! `samples` is clamped to GL_MAX_SAMPLES; 0 disables multisampling.
    //! \throw RenderException if the framebuffer is incomplete or the size is not positive.
    RenderTarget(int width, int height, int samples = 4);
    ~RenderTarget();
    RenderTarget(const RenderTarget&) = delete;
    RenderTarget& operator=(const RenderTarget&) = delete;

    //! Reallocates the attachments only when the size changes.
    void resize(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }
    int samples() const { return samples_; }

    //! Binds the (multisampled) framebuffer for drawing and sets the viewport.
    void bind_for_drawing() const;
    //! Resolves the multisampled image into the readable buffer (the Renderer calls it at the
    //! end of each frame).
    void resolve() const;
    //! The resolved image, first row at the top.
    Image read_pixels() const;
    //! Copies the resolved image into the default framebuffer (a window's back buffer) of the
    //! given size, scaling if it differs.
    void blit_to_default_framebuffer(int width, int height) const;
    //! The same into the rectangle at (x, y) (pixels from the bottom-left, GL's convention).
    void blit_to_default_framebuffer(int x, int y, int width, int height) const;

private:
    void allocate();
    void release();

    int width_ = 0, height_ = 0, samples_ = 0;
    unsigned int draw_fbo_ = 0, draw_color_ = 0, draw_depth_ = 0;
    unsigned int resolve_fbo_ = 0, resolve_color_ = 0;
};

//! Binds the default framebuffer (a window's back buffer), sets the viewport to its size and
//! clears it to the colour (straight RGB in [0, 1]), for a frame that blits into part of it.
void clear_default_framebuffer(int width, int height, float r, float g, float b);

//! The default framebuffer's back buffer (what a window will show after present), first row
//! at the top: window screenshots including the UI.
Image read_default_framebuffer(int width, int height);

}  // namespace lapedit
