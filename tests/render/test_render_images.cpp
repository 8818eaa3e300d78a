// GL-free pieces of the render engine: image diff, PNG files, colormaps, the bitmap font,
// vertex normals.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/render/colormap.h"
#include "engine/render/font.h"
#include "engine/render/image_diff.h"
#include "engine/render/normals.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

Image gradient(int w, int h) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.pixel(x, y);
            p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
            p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
            p[2] = 40;
            p[3] = 255;
        }
    return image;
}

TEST(ImageDiff, identical_images_match) {
    const Image a = gradient(32, 16);
    const ImageDiffResult r = compare_images(a, a);
    EXPECT_TRUE(r.match);
    EXPECT_EQ(r.differing_pixels, 0);
    EXPECT_EQ(r.max_channel_difference, 0);
}

TEST(ImageDiff, counts_pixels_beyond_the_threshold_and_marks_them_red) {
    const Image a = gradient(20, 10);
    Image b = a;
    b.pixel(3, 4)[1] = static_cast<std::uint8_t>(b.pixel(3, 4)[1] + 40);  // beyond
    b.pixel(7, 2)[0] = static_cast<std::uint8_t>(b.pixel(7, 2)[0] ^ 4);   // within 8
    ImageDiffOptions options;
    options.channel_threshold = 8;
    options.max_differing_fraction = 0.0;
    const ImageDiffResult r = compare_images(a, b, options);
    EXPECT_EQ(r.differing_pixels, 1);
    EXPECT_FALSE(r.match);
    EXPECT_EQ(r.max_channel_difference, 40);
    EXPECT_DOUBLE_EQ(r.differing_fraction, 1.0 / 200.0);
    EXPECT_EQ(r.diff.pixel(3, 4)[0], 255);
    EXPECT_EQ(r.diff.pixel(3, 4)[1], 0);
    EXPECT_NE(r.diff.pixel(7, 2)[1], 0);  // grey, not red
    options.max_differing_fraction = 0.01;
    EXPECT_TRUE(compare_images(a, b, options).match);
}

TEST(ImageDiff, different_sizes_never_match) {
    const ImageDiffResult r = compare_images(gradient(10, 10), gradient(10, 11));
    EXPECT_FALSE(r.same_size);
    EXPECT_FALSE(r.match);
    EXPECT_NE(r.summary().find("sizes"), std::string::npos);
}

TEST(ImageDiff, uniform_and_colour_count) {
    EXPECT_TRUE(is_uniform(Image(8, 8, 0x102030ffu)));
    EXPECT_FALSE(is_uniform(gradient(8, 8)));
    EXPECT_EQ(count_colors(Image(8, 8, 0x102030ffu)), 1);
    EXPECT_EQ(count_colors(gradient(4, 4)), 16);
}

TEST(ImageFiles, side_by_side_puts_left_first_and_keeps_every_pixel) {
    Image left(3, 2, 0xff0000ffu), right(2, 2, 0x00ff00ffu);
    left.pixel(2, 1)[2] = 7;
    right.pixel(0, 0)[0] = 9;
    const Image both = side_by_side(left, right);
    ASSERT_EQ(both.width, 5);
    ASSERT_EQ(both.height, 2);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 5; ++x) {
            const std::uint8_t* want = x < 3 ? left.pixel(x, y) : right.pixel(x - 3, y);
            EXPECT_TRUE(std::equal(want, want + 4, both.pixel(x, y))) << x << "," << y;
        }
    }
    EXPECT_THROW(side_by_side(left, Image(2, 3)), InvalidInputException);
    EXPECT_THROW(side_by_side(Image(), right), InvalidInputException);
}

TEST(ImageFiles, png_round_trip_is_exact) {
    const std::string path = test::temp_dir() + "/g.png";
    const Image a = gradient(33, 17);
    write_png(path, a);
    const Image b = read_image(path);
    EXPECT_EQ(b.width, 33);
    EXPECT_EQ(b.height, 17);
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST(ImageFiles, errors_name_the_file) {
    try {
        read_image("/nonexistent/nothing.png");
        FAIL();
    } catch (const IOException& e) {
        EXPECT_NE(std::string(e.what()).find("nothing.png"), std::string::npos);
    }
    EXPECT_THROW(write_png("/nonexistent/dir/x.png", gradient(4, 4)), IOException);
    EXPECT_THROW(write_png(test::temp_dir() + "/e.png", Image()), IOException);
}

TEST(Colormap, end_colours) {
    auto rgb = [](Colormap m, int i) {
        const auto& e = colormap_table(m)[i];
        return std::array<int, 3>{e[0], e[1], e[2]};
    };
    const int last = kColormapSize - 1;
    EXPECT_EQ(rgb(Colormap::Viridis, 0), (std::array<int, 3>{0x44, 0x01, 0x54}));
    EXPECT_EQ(rgb(Colormap::Viridis, last), (std::array<int, 3>{0xfd, 0xe7, 0x25}));
    // Moreland's coolwarm: its published end points, and a neutral middle.
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(rgb(Colormap::Coolwarm, 0)[k], (std::array<int, 3>{59, 76, 192})[k], 1);
        EXPECT_NEAR(rgb(Colormap::Coolwarm, last)[k], (std::array<int, 3>{180, 4, 38})[k], 1);
    }
    const auto mid = colormap_color(Colormap::Coolwarm, 0.5);
    EXPECT_NEAR(mid[0], mid[1], 0.03);
    EXPECT_NEAR(mid[1], mid[2], 0.03);
    EXPECT_NEAR(mid[0], 221.0 / 255.0, 0.03);
    // The seed's maps: black -> red; red (low) -> green -> blue (high).
    EXPECT_EQ(rgb(Colormap::Reds, 0), (std::array<int, 3>{0, 0, 0}));
    EXPECT_EQ(rgb(Colormap::Reds, last), (std::array<int, 3>{255, 0, 0}));
    EXPECT_EQ(rgb(Colormap::ThreeChannel, 0), (std::array<int, 3>{255, 0, 0}));
    EXPECT_EQ(rgb(Colormap::ThreeChannel, last), (std::array<int, 3>{0, 0, 255}));
    const auto green = colormap_color(Colormap::ThreeChannel, 0.5);
    EXPECT_EQ(green, (std::array<float, 3>{0.0f, 1.0f, 0.0f}));
}

TEST(Colormap, sequential_maps_brighten_monotonically) {
    for (Colormap m : {Colormap::Viridis, Colormap::Reds}) {
        double previous = -1.0;
        for (int i = 0; i < 64; ++i) {
            const auto c = colormap_color(m, i / 63.0);
            const double luminance = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
            EXPECT_GT(luminance, previous) << colormap_name(m) << " at " << i;
            previous = luminance;
        }
    }
}

TEST(Colormap, names_round_trip) {
    for (Colormap m :
         {Colormap::Viridis, Colormap::Coolwarm, Colormap::Reds, Colormap::ThreeChannel})
        EXPECT_EQ(colormap_from_name(colormap_name(m)), m);
    EXPECT_FALSE(colormap_from_name("jet"));
}

TEST(Font, eight_has_its_lit_pixels_in_place) {
    const auto rects = layout_text("8", 10.0f, 20.0f, 2.0f);
    // 3 + 2 + 2 + 3 + 2 + 2 + 3 lit pixels in the glyph drawn above.
    EXPECT_EQ(rects.size(), 17u);
    for (const PixelRect& r : rects) {
        EXPECT_GE(r.x, 10.0f);
        EXPECT_LT(r.x, 10.0f + 2.0f * kGlyphWidth);
        EXPECT_GE(r.y, 20.0f);
        EXPECT_LT(r.y, 20.0f + 2.0f * kGlyphHeight);
        EXPECT_EQ(r.w, 2.0f);
    }
    // The second character starts one advance later.
    const auto two = layout_text("-1", 0.0f, 0.0f, 1.0f);
    float min_x = 1e9f;
    for (const PixelRect& r : two)
        if (r.y < 1.0f)  // the top row belongs to '1' only
            min_x = std::min(min_x, r.x);
    EXPECT_GE(min_x, static_cast<float>(kGlyphAdvance));
    EXPECT_EQ(text_width("-1.5", 3.0f), 3.0f * (4 * kGlyphAdvance - 1));
    EXPECT_TRUE(layout_text("?", 0, 0, 1).empty());
}

TEST(Font, legend_values) {
    EXPECT_EQ(format_legend_value(0.5), "0.5");
    EXPECT_EQ(format_legend_value(-12.345), "-12.3");
    EXPECT_EQ(format_legend_value(1.234e-5), "1.23e-05");
    EXPECT_EQ(format_legend_value(std::nan("")), "-");
    for (char c : format_legend_value(-6.02e23))
        EXPECT_TRUE(font_has_glyph(c)) << c;
}

TEST(RenderNormals, sphere_normals_are_radial_and_a_plane_is_flat) {
    const Mesh sphere = icosphere(3);
    MatrixXd N;
    compute_vertex_normals(sphere.positions(), sphere.faces(), N);
    for (int i = 0; i < N.rows(); ++i) {
        EXPECT_NEAR(N.row(i).norm(), 1.0, 1e-12);
        EXPECT_GT(N.row(i).dot(sphere.positions().row(i).normalized()), 0.999);
    }
    const Mesh plane = grid(4, 3);
    compute_vertex_normals(plane.positions(), plane.faces(), N);
    for (int i = 0; i < N.rows(); ++i)
        EXPECT_LT((N.row(i) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-12);
}

}  // namespace
}  // namespace lapedit
