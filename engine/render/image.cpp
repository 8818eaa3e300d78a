#include "engine/render/image.h"

// The Debian libstb already contains the implementations: no STB_*_IMPLEMENTATION here.
#include <algorithm>

#include <stb_image.h>
#include <stb_image_write.h>

#include "engine/geometry/exceptions.h"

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

void write_png(const std::string& path, const Image& image) {
    if (image.empty() || image.rgba.size() != 4 * size_t(image.width) * size_t(image.height))
        throw IOException("write_png: " + path + ": image is empty or its size is inconsistent");
    if (!stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(),
                        4 * image.width))
        throw IOException("write_png: cannot write " + path);
}

Image read_image(const std::string& path) {
    int w = 0, h = 0, channels = 0;
    std::uint8_t* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
    if (!data)
        throw IOException("read_image: cannot read " + path + ": " + stbi_failure_reason());
    Image image;
    image.width = w;
    image.height = h;
    image.rgba.assign(data, data + 4 * size_t(w) * size_t(h));
    stbi_image_free(data);
    return image;
}

Image make_checkerboard(int size, int cells, std::uint32_t color_a_rgba,
                        std::uint32_t color_b_rgba) {
    if (size < 1 || cells < 1)
        throw InvalidInputException("make_checkerboard: size and cells must be positive");
    Image image(size, size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const bool a = ((x * cells / size) + (y * cells / size)) % 2 == 0;
            put(image.pixel(x, y), a ? color_a_rgba : color_b_rgba);
        }
    return image;
}

}  // namespace lapedit
