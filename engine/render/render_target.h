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
    //! The same into another framebuffer (by GL name; 0 is the window's).
    void blit_to_framebuffer(unsigned int framebuffer, int x, int y, int width, int height) const;
    //! GL name of the resolved (single-sampled) framebuffer: headless, it stands in for a
    //! window's default framebuffer (the editor's whole frame, UI included, is drawn into it).
    unsigned int framebuffer_id() const { return resolve_fbo_; }

private:
    void allocate();
    void release();

    int width_ = 0, height_ = 0, samples_ = 0;
    unsigned int draw_fbo_ = 0, draw_color_ = 0, draw_depth_ = 0;
    unsigned int resolve_fbo_ = 0, resolve_color_ = 0;
};

//! Binds the default framebuffer (a window's back buffer), sets the viewport to its size and
//! clears it to the colour (straight RGB in [0, 1]), for a frame that blits into part of it.
//! `framebuffer` 0 is the window's; headless, a RenderTarget's framebuffer_id().
void clear_default_framebuffer(int width, int height, float r, float g, float b,
                               unsigned int framebuffer = 0);

//! Binds a window framebuffer (0 = the window's) for drawing over its whole size.
void bind_window_framebuffer(unsigned int framebuffer, int width, int height);

//! The default framebuffer's back buffer (what a window will show after present), first row
//! at the top: window screenshots including the UI.
Image read_default_framebuffer(int width, int height, unsigned int framebuffer = 0);

}  // namespace lapedit
