#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

// The writer comes from the same Debian libstb.so as the reader (its implementation is compiled
// there), but shares no code with stb_image's decoder: an independent encoder of the test data.
#include <stb/stb_image_write.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/param/parameterization.h"
#include "engine/geometry/param/texture.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// A width by height image where every byte is different and known: r = 10x + y, g = 200 − y,
// b = 3x, a = 255 − 7y.
std::vector<unsigned char> known_pixels(int width, int height, int channels) {
    std::vector<unsigned char> p;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const unsigned char all[4] = {
                static_cast<unsigned char>(10 * x + y), static_cast<unsigned char>(200 - y),
                static_cast<unsigned char>(3 * x), static_cast<unsigned char>(255 - 7 * y)};
            p.insert(p.end(), all, all + channels);
        }
    }
    return p;
}

std::string expect_io_error(const std::string& path) {
    try {
        load_texture(path);
    } catch (const IOException& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("load_texture", 0), 0u) << what;
        EXPECT_NE(what.find(path), std::string::npos) << what;
        return what;
    }
    ADD_FAILURE() << "no IOException for " << path;
    return {};
}

}  // namespace

TEST(Texture, png_written_by_stb_image_write_reads_back_pixel_exact) {
    const int w = 7, h = 5;
    const std::string path = test::temp_dir() + "/known.png";
    const std::vector<unsigned char> pixels = known_pixels(w, h, 4);
    ASSERT_NE(stbi_write_png(path.c_str(), w, h, 4, pixels.data(), 4 * w), 0);
    const Texture t = load_texture(path);
    ASSERT_EQ(t.width, w);
    ASSERT_EQ(t.height, h);
    ASSERT_EQ(t.rgba.size(), pixels.size());
    EXPECT_EQ(t.rgba, pixels);
    EXPECT_EQ(t.pixel(6, 4)[0], 64);  // row 4 of the file is row 4 here: top row first
}

TEST(Texture, rgb_and_grey_get_opaque_alpha) {
    const int w = 4, h = 3;
    const std::string dir = test::temp_dir();
    const std::vector<unsigned char> rgb = known_pixels(w, h, 3);
    ASSERT_NE(stbi_write_png((dir + "/rgb.png").c_str(), w, h, 3, rgb.data(), 3 * w), 0);
    const Texture t = load_texture(dir + "/rgb.png");
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const auto p = t.pixel(x, y);
            EXPECT_EQ(p[0], rgb[3 * (y * w + x)]);
            EXPECT_EQ(p[1], rgb[3 * (y * w + x) + 1]);
            EXPECT_EQ(p[2], rgb[3 * (y * w + x) + 2]);
            EXPECT_EQ(p[3], 255);
        }
    }
    // A hand-written binary PGM (no stb involved in writing): grey replicated, alpha 255.
    const std::string pgm = dir + "/grey.pgm";
    {
        std::ofstream out(pgm, std::ios::binary);
        out << "P5\n3 2\n255\n";
        const unsigned char bytes[6] = {0, 50, 100, 150, 200, 250};
        out.write(reinterpret_cast<const char*>(bytes), 6);
    }
    const Texture g = load_texture(pgm);
    ASSERT_EQ(g.width, 3);
    ASSERT_EQ(g.height, 2);
    EXPECT_EQ(g.pixel(2, 1), (std::array<std::uint8_t, 4>{250, 250, 250, 255}));
    EXPECT_EQ(g.pixel(1, 0), (std::array<std::uint8_t, 4>{50, 50, 50, 255}));
}

TEST(Texture, malformed_and_missing_files_name_the_file) {
    const std::string dir = test::temp_dir();
    { std::ofstream(dir + "/not_an_image.png") << "this is text, not a PNG\n"; }
    expect_io_error(dir + "/not_an_image.png");
    // A valid PNG cut short: stb notices the missing data.
    const std::vector<unsigned char> pixels = known_pixels(16, 16, 4);
    ASSERT_NE(stbi_write_png((dir + "/full.png").c_str(), 16, 16, 4, pixels.data(), 64), 0);
    std::ifstream in(dir + "/full.png", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(dir + "/truncated.png", std::ios::binary) << bytes.substr(0, 40);
    expect_io_error(dir + "/truncated.png");
    const std::string missing = expect_io_error(dir + "/does_not_exist.png");
    EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
}

TEST(Texture, checkerboard_cells) {
    const Texture t = checkerboard_texture(8, 2);
    ASSERT_EQ(t.width, 8);
    ASSERT_EQ(t.rgba.size(), 8u * 8u * 4u);
    const auto light = t.pixel(0, 0), dark = t.pixel(4, 0);
    EXPECT_NE(light[0], dark[0]);
    EXPECT_EQ(t.pixel(3, 3), light);
    EXPECT_EQ(t.pixel(7, 3), dark);
    EXPECT_EQ(t.pixel(4, 4), light);
    EXPECT_EQ(t.pixel(0, 7), dark);
    EXPECT_EQ(light[3], 255);
    // 3 cells over 10 pixels: boundaries at 10/3 and 20/3 → columns 0-3, 4-6, 7-9.
    const Texture u = checkerboard_texture(10, 3);
    EXPECT_EQ(u.pixel(3, 0), u.pixel(0, 0));
    EXPECT_NE(u.pixel(4, 0), u.pixel(0, 0));
    EXPECT_EQ(u.pixel(6, 0), u.pixel(4, 0));
    EXPECT_EQ(u.pixel(7, 0), u.pixel(0, 0));
    EXPECT_THROW(checkerboard_texture(0, 1), InvalidInputException);
    EXPECT_THROW(checkerboard_texture(4, 5), InvalidInputException);
}

TEST(Texture, sampling_wraps_and_puts_v_zero_at_the_bottom_row) {
    Texture t;
    t.width = 2;
    t.height = 2;
    // Top row: red, green; bottom row: blue, white.
    t.rgba = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    using P = std::array<std::uint8_t, 4>;
    EXPECT_EQ(sample_nearest(t, 0.25, 0.25), (P{0, 0, 255, 255}));  // bottom left
    EXPECT_EQ(sample_nearest(t, 0.75, 0.75), (P{0, 255, 0, 255}));  // top right
    EXPECT_EQ(sample_nearest(t, 1.25, -0.75), sample_nearest(t, 0.25, 0.25));
    EXPECT_EQ(sample_nearest(t, -3.25, 2.75), sample_nearest(t, 0.75, 0.75));
    EXPECT_EQ(sample_nearest(t, 1.0, 1.0), sample_nearest(t, 0.0, 0.0));
    const Texture f = flipped_vertically(t);
    EXPECT_EQ(f.pixel(0, 0), (P{0, 0, 255, 255}));
    EXPECT_EQ(f.pixel(1, 1), (P{0, 255, 0, 255}));
    EXPECT_THROW(sample_nearest(t, std::nan(""), 0), InvalidInputException);
    EXPECT_THROW(sample_nearest(Texture{}, 0, 0), InvalidInputException);
}

TEST(Texture, coordinates_are_validated_against_the_mesh) {
    const Mesh mesh = icosphere(1);
    const ParameterizationResult r = square_cut_parameterization(mesh, 0);
    EXPECT_NO_THROW(validate_texture_coordinates(r.uv, mesh.num_vertices(), "seed"));
    MatrixXd outside = r.uv.array() * 3.0 - 1.0;  // outside [0,1]: allowed, it wraps
    EXPECT_NO_THROW(validate_texture_coordinates(outside, mesh.num_vertices(), "scaled"));
    // The seed's coordinate file, written and read back, then checked against another mesh.
    const std::string path = test::temp_dir() + "/coords.txt";
    write_uv(path, r.uv);
    const MatrixXd back = read_uv(path, mesh.num_vertices());
    EXPECT_EQ(back, r.uv);
    try {
        validate_texture_coordinates(back, mesh.num_vertices() + 1, path);
        ADD_FAILURE() << "no exception";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    MatrixXd bad = r.uv;
    bad(5, 1) = std::numeric_limits<double>::infinity();
    try {
        validate_texture_coordinates(bad, mesh.num_vertices(), "coords.txt");
        ADD_FAILURE() << "no exception";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("vertex 5"), std::string::npos) << e.what();
    }
    EXPECT_THROW(validate_texture_coordinates(MatrixXd::Zero(mesh.num_vertices(), 3),
                                              mesh.num_vertices(), "three columns"),
                 InvalidInputException);
}
