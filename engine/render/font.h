#pragma once

//! \file A tiny built-in 5x7 bitmap font for the numbers of the colour legend, so a headless
//! screenshot shows the range without ImGui. GL-free: it lays text out as pixel squares.

#include <string>
#include <string_view>
#include <vector>

namespace lapedit {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
//! Horizontal distance between glyph origins, in font pixels (one column of spacing).
inline constexpr int kGlyphAdvance = 6;

//! An axis-aligned square or rectangle in framebuffer pixels, top-left origin.
struct PixelRect {
    float x = 0.0f, y = 0.0f, w = 0.0f, h = 0.0f;
};

//! True for the characters the font has: digits, '.', '-', '+', 'e' / 'E' and space.
bool font_has_glyph(char c);

//! One rectangle per lit font pixel of `text`, its top-left corner at (x, y), each font pixel
//! `scale` framebuffer pixels wide. Characters the font lacks take a blank cell.
std::vector<PixelRect> layout_text(std::string_view text, float x, float y, float scale);

//! Width of `text` in framebuffer pixels (without the trailing spacing column).
float text_width(std::string_view text, float scale);

//! A legend value with three significant digits ("%.3g"): "0.5", "-12.3", "1.23e-05".
//! Non-finite values print as "-".
std::string format_legend_value(double value);

}  // namespace lapedit
