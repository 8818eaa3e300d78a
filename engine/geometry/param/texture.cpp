#include "engine/geometry/param/texture.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

// Debian's libstb.so already holds the stb_image implementation (`nm -D libstb.so` lists
// stbi_load), linked through lapedit::stb; defining STB_IMAGE_IMPLEMENTATION here as well would
// duplicate every symbol. So this is the declarations only.
#include <stb_image.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

Texture load_texture(const std::string& path) {
    constexpr const char* who = "load_texture";
    // Read it ourselves first: a regular file of bounded size only, and "cannot open" with the
    // reason reads better than stb's generic one.
    const std::string data = read_input_file(path, who, kDefaultMaxMeshBytes);
    if (data.size() > static_cast<std::size_t>(INT_MAX))
        throw IOException(std::string(who) + ": '" + path + "' is too large for an image");
    int width = 0, height = 0, channels = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(data.data()),
                              static_cast<int>(data.size()), &width, &height, &channels, 4),
        &stbi_image_free);
    if (!pixels) {
        const char* reason = stbi_failure_reason();
        throw IOException(std::string(who) + ": cannot read image '" + path +
                          "': " + (reason ? reason : "unknown reason"));
    }
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.rgba.assign(pixels.get(), pixels.get() + 4 * static_cast<size_t>(width) * height);
    return texture;
}

Texture checkerboard_texture(int size, int squares) {
    if (size <= 0 || squares <= 0 || squares > size) {
        throw InvalidInputException("checkerboard_texture: need 0 < squares <= size, got size " +
                                    std::to_string(size) + " and squares " +
                                    std::to_string(squares));
    }
    constexpr std::uint8_t light = 230, dark = 60;
    Texture texture;
    texture.width = texture.height = size;
    texture.rgba.resize(4 * static_cast<size_t>(size) * size);
    for (int y = 0; y < size; ++y) {
        const int row = static_cast<int>(static_cast<long long>(y) * squares / size);
        for (int x = 0; x < size; ++x) {
            const int column = static_cast<int>(static_cast<long long>(x) * squares / size);
            const std::uint8_t value = (row + column) % 2 == 0 ? light : dark;
            std::uint8_t* p = texture.rgba.data() + 4 * (static_cast<size_t>(y) * size + x);
            p[0] = p[1] = p[2] = value;
            p[3] = 255;
        }
    }
    return texture;
}

Texture flipped_vertically(const Texture& texture) {
    Texture out = texture;
    const size_t stride = 4 * static_cast<size_t>(texture.width);
    for (int y = 0; y < texture.height; ++y) {
        std::memcpy(out.rgba.data() + stride * y,
                    texture.rgba.data() + stride * (texture.height - 1 - y), stride);
    }
    return out;
}

std::array<std::uint8_t, 4> sample_nearest(const Texture& texture, double u, double v) {
    if (texture.empty())
        throw InvalidInputException("sample_nearest: the texture is empty");
    if (!std::isfinite(u) || !std::isfinite(v)) {
        throw InvalidInputException("sample_nearest: texture coordinate (" + std::to_string(u) +
                                    ", " + std::to_string(v) + ") is not finite");
    }
    // Repeat: keep the fractional part, then texel k covers [k/w, (k+1)/w).
    const double fu = u - std::floor(u), fv = v - std::floor(v);
    const int x = std::min(static_cast<int>(fu * texture.width), texture.width - 1);
    const int from_bottom = std::min(static_cast<int>(fv * texture.height), texture.height - 1);
    return texture.pixel(x, texture.height - 1 - from_bottom);
}

void validate_texture_coordinates(const MatrixXd& uv, int num_vertices, const std::string& source) {
    constexpr const char* who = "validate_texture_coordinates";
    if (uv.rows() != num_vertices || uv.cols() != 2) {
        throw InvalidInputException(std::string(who) + ": " + source + ": expected " +
                                    std::to_string(num_vertices) +
                                    " by 2 texture coordinates (one u v per vertex), got " +
                                    std::to_string(uv.rows()) + " by " + std::to_string(uv.cols()));
    }
    for (int v = 0; v < uv.rows(); ++v) {
        if (!std::isfinite(uv(v, 0)) || !std::isfinite(uv(v, 1))) {
            throw InvalidInputException(std::string(who) + ": " + source + ": vertex " +
                                        std::to_string(v) + " has a non-finite texture coordinate");
        }
    }
}

}  // namespace lapedit
