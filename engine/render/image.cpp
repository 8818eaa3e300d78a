#include "engine/render/image.h"

// The Debian libstb already contains the implementations: no STB_*_IMPLEMENTATION here.
#include <algorithm>
#include <string>
#include <utility>

#include <stb_image.h>
#include <stb_image_write.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/param/texture.h"

namespace lapedit {

namespace {

void put(std::uint8_t* p, std::uint32_t rgba) {
    p[0] = static_cast<std::uint8_t>(rgba >> 24);
    p[1] = static_cast<std::uint8_t>(rgba >> 16);
    p[2] = static_cast<std::uint8_t>(rgba >> 8);
    p[3] = static_cast<std::uint8_t>(rgba);
}

}  // namespace

Image::Image(int w, int h, std::uint32_t fill_rgba)
    : width(std::max(0, w)), height(std::max(0, h)), rgba(4 * size_t(width) * size_t(height)) {
    for (size_t i = 0; i < rgba.size(); i += 4)
        put(&rgba[i], fill_rgba);
}

Image side_by_side(const Image& left, const Image& right) {
    if (left.empty() || right.empty() || left.height != right.height) {
        throw InvalidInputException("side_by_side: the images must have the same height (" +
                                    std::to_string(left.width) + "x" + std::to_string(left.height) +
                                    " and " + std::to_string(right.width) + "x" +
                                    std::to_string(right.height) + ")");
    }
    Image both(left.width + right.width, left.height);
    const size_t lrow = 4 * size_t(left.width), rrow = 4 * size_t(right.width);
    for (int y = 0; y < left.height; ++y) {
        std::copy_n(left.pixel(0, y), lrow, both.pixel(0, y));
        std::copy_n(right.pixel(0, y), rrow, both.pixel(left.width, y));
    }
    return both;
}

void write_png(const std::string& path, const Image& image) {
    if (image.empty() || image.rgba.size() != 4 * size_t(image.width) * size_t(image.height))
        throw IOException("write_png: " + path + ": image is empty or its size is inconsistent");
    // Encoded in memory, then written like every other output: atomically, regular files only.
    std::string png;
    const auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &png, image.width, image.height, 4, image.rgba.data(),
                                4 * image.width))
        throw IOException("write_png: cannot encode " + path);
    write_file_atomically(path, png);
}

Image read_image(const std::string& path) {
    Texture texture = load_texture(path);
    Image image;
    image.width = texture.width;
    image.height = texture.height;
    image.rgba = std::move(texture.rgba);
    return image;
}

}  // namespace lapedit
