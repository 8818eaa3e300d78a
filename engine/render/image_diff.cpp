#include "engine/render/image_diff.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <unordered_set>

namespace lapedit {

std::string ImageDiffResult::summary() const {
    if (!same_size)
        return "image sizes differ";
    return std::to_string(differing_pixels) + " pixels differ (" +
           std::to_string(100.0 * differing_fraction) + "%), max channel difference " +
           std::to_string(max_channel_difference);
}

ImageDiffResult compare_images(const Image& expected, const Image& actual,
                               const ImageDiffOptions& options) {
    ImageDiffResult result;
    result.same_size =
        expected.width == actual.width && expected.height == actual.height && !expected.empty();
    if (!result.same_size)
        return result;
    result.diff = Image(expected.width, expected.height);
    for (int y = 0; y < expected.height; ++y)
        for (int x = 0; x < expected.width; ++x) {
            const std::uint8_t* e = expected.pixel(x, y);
            const std::uint8_t* a = actual.pixel(x, y);
            int worst = 0;
            for (int c = 0; c < 4; ++c)
                worst = std::max(worst, std::abs(int(e[c]) - int(a[c])));
            result.max_channel_difference = std::max(result.max_channel_difference, worst);
            std::uint8_t* d = result.diff.pixel(x, y);
            if (worst > options.channel_threshold) {
                ++result.differing_pixels;
                d[0] = 255, d[1] = 0, d[2] = 0;
            } else {
                const auto grey = static_cast<std::uint8_t>((e[0] + e[1] + e[2]) / 12 + 64);
                d[0] = d[1] = d[2] = grey;
            }
            d[3] = 255;
        }
    result.differing_fraction =
        static_cast<double>(result.differing_pixels) / (double(expected.width) * expected.height);
    result.match = result.differing_fraction <= options.max_differing_fraction;
    return result;
}

bool is_uniform(const Image& image) {
    for (size_t i = 4; i < image.rgba.size(); i += 4)
        if (std::memcmp(&image.rgba[i], &image.rgba[0], 4) != 0)
            return false;
    return true;
}

int count_colors(const Image& image, int limit) {
    std::unordered_set<std::uint32_t> seen;
    for (size_t i = 0; i < image.rgba.size() && int(seen.size()) < limit; i += 4)
        seen.insert(std::uint32_t(image.rgba[i]) << 16 | std::uint32_t(image.rgba[i + 1]) << 8 |
                    image.rgba[i + 2]);
    return static_cast<int>(seen.size());
}

}  // namespace lapedit
