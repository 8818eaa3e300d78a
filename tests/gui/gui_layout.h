#pragma once

// Where the editor window puts its 3D view, and small image helpers for window screenshots.
// Under Xvfb one window unit is one pixel.

#include <algorithm>

#include "engine/render/image.h"
#include "ui/editor_ui.h"

namespace lapedit::test {

//! The layout of EditorApp::frame: the side panel on the left, the main menu bar's height at
//! the top (ImGui's frame height with the default 13 px font: 13 + 2 * 3 px padding) and the
//! status bar at the bottom; the viewport is the rest.
struct WindowLayout {
    static constexpr int kLeft = static_cast<int>(ui::kSidePanelWidth);
    static constexpr int kTop = 19;
    static constexpr int kBottom = 24;

    int window_width = 0, window_height = 0;

    int viewport_x() const { return kLeft; }
    int viewport_y() const { return kTop; }
    int viewport_width() const { return window_width - kLeft; }
    int viewport_height() const { return window_height - kTop - kBottom; }
};

inline Image crop(const Image& image, int x, int y, int width, int height) {
    Image out(width, height);
    for (int j = 0; j < height; ++j) {
        std::copy(image.pixel(x, y + j), image.pixel(x, y + j) + 4 * width, out.pixel(0, j));
    }
    return out;
}

//! The viewport's part of a window screenshot.
inline Image viewport_of(const Image& window, const WindowLayout& layout) {
    return crop(window, layout.viewport_x(), layout.viewport_y(), layout.viewport_width(),
                layout.viewport_height());
}

//! The renderer clears the 3D view to white.
inline bool is_background(const std::uint8_t* p) {
    return p[0] >= 250 && p[1] >= 250 && p[2] >= 250;
}

//! The box around the pixels that are not background, and how many there are.
struct Coverage {
    int count = 0;
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  //!< inclusive
};

inline Coverage coverage(const Image& image) {
    Coverage c;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            if (is_background(image.pixel(x, y)))
                continue;
            ++c.count;
            c.x0 = std::min(c.x0, x);
            c.y0 = std::min(c.y0, y);
            c.x1 = std::max(c.x1, x);
            c.y1 = std::max(c.y1, y);
        }
    }
    return c;
}

}  // namespace lapedit::test
