#pragma once

//! \file RGBA8 images: screenshots and golden images, with PNG files (stb). GL-free. Textures
//! for texture mapping are engine/geometry's Texture (same layout).

#include <cstdint>
#include <string>
#include <vector>

namespace lapedit {

//! Row-major RGBA, 8 bits a channel, first row at the top (as in a PNG file).
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width·height·4 bytes

    Image() = default;
    //! A width by height image filled with one colour.
    Image(int width, int height, std::uint32_t fill_rgba = 0x000000ffu);

    bool empty() const { return width == 0 || height == 0; }
    std::uint8_t* pixel(int x, int y) { return &rgba[4 * (static_cast<size_t>(y) * width + x)]; }
    const std::uint8_t* pixel(int x, int y) const {
        return &rgba[4 * (static_cast<size_t>(y) * width + x)];
    }
};

//! `left` and `right` in one image, `left` first: before/after and method comparisons in one
//! screenshot. \throw InvalidInputException if their heights differ or either is empty.
Image side_by_side(const Image& left, const Image& right);

//! Writes a PNG; the parent directory must exist.
//! \throw IOException naming the path if the image is empty or the file cannot be written.
void write_png(const std::string& path, const Image& image);

//! Reads an image file as RGBA (through load_texture of engine/geometry/param/texture.h).
//! \throw IOException naming the path and stb's reason if it cannot.
Image read_image(const std::string& path);

}  // namespace lapedit
