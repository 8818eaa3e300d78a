#include "engine/render/font.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace lapedit {

namespace {

// Each glyph: 7 rows, top first; bit 4 of a row is the leftmost column.
using Glyph = std::array<std::uint8_t, kGlyphHeight>;

constexpr Glyph kDigits[10] = {
    {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E},  // 0
    {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},  // 1
    {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F},  // 2
    {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},  // 3
    {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02},  // 4
    {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},  // 5
    {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E},  // 6
    {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},  // 7
    {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E},  // 8
    {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C},  // 9
};
constexpr Glyph kDot = {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C};
constexpr Glyph kMinus = {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00};
constexpr Glyph kPlus = {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00};
constexpr Glyph kE = {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E};
constexpr Glyph kBlank = {};

const Glyph* glyph(char c) {
    if (c >= '0' && c <= '9')
        return &kDigits[c - '0'];
    switch (c) {
        case '.':
            return &kDot;
        case '-':
            return &kMinus;
        case '+':
            return &kPlus;
        case 'e':
        case 'E':
            return &kE;
        case ' ':
            return &kBlank;
        default:
            return nullptr;
    }
}

}  // namespace

bool font_has_glyph(char c) {
    return glyph(c) != nullptr;
}

std::vector<PixelRect> layout_text(std::string_view text, float x, float y, float scale) {
    std::vector<PixelRect> rects;
    for (size_t i = 0; i < text.size(); ++i) {
        const Glyph* g = glyph(text[i]);
        if (!g)
            continue;
        const float gx = x + scale * kGlyphAdvance * static_cast<float>(i);
        for (int row = 0; row < kGlyphHeight; ++row)
            for (int col = 0; col < kGlyphWidth; ++col)
                if ((*g)[row] & (0x10 >> col))
                    rects.push_back({gx + scale * col, y + scale * row, scale, scale});
    }
    return rects;
}

float text_width(std::string_view text, float scale) {
    if (text.empty())
        return 0.0f;
    return scale * (kGlyphAdvance * static_cast<float>(text.size()) - 1);
}

std::string format_legend_value(double value) {
    if (!std::isfinite(value))
        return "-";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
    return buffer;
}

}  // namespace lapedit
