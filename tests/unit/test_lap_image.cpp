// lap -output_image: headless renders of lap's result with the seed's display flags. Pixels are
// classified by colour; where a side matters, the expected pixel comes from projecting a known
// vertex with a Camera fitted the same way (the framing is deterministic).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include "app/lap/lap_batch.h"
#include "app/lap/lap_options.h"
#include "app/lap/lap_render.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

#ifdef LAPEDIT_HAVE_RENDER
#include "engine/render/camera.h"
#include "engine/render/image.h"
#include "engine/render/image_diff.h"
#endif

using namespace lapedit;
using namespace lapedit::lap;

namespace {

using test::lap_cli;
using test::LapRun;

// A 4 by 1 strip in the z = 0 plane, 21 by 5 vertices: vertex (i, j) = (i / 5, j / 4, 0).
constexpr int kNx = 20, kNy = 4;
Mesh lap_image_strip() {
    return grid(kNx, kNy, 4.0, 1.0);
}

std::string write_strip(const std::string& dir) {
    const std::string path = dir + "/strip.off";
    write_mesh(lap_image_strip(), path);
    return path;
}

// 0 on the left column, 1 on the right column, unknown (NaN) elsewhere.
std::string write_end_values(const std::string& dir) {
    VectorXd f = VectorXd::Constant((kNx + 1) * (kNy + 1), std::nan(""));
    for (int j = 0; j <= kNy; ++j) {
        f[j * (kNx + 1)] = 0.0;
        f[j * (kNx + 1) + kNx] = 1.0;
    }
    const std::string path = dir + "/ends.txt";
    write_vertex_function(path, f);
    return path;
}

}  // namespace

TEST(LapImage, field_ranges_come_from_the_finite_values) {
    const double nan = std::nan("");
    VectorXd f(5);
    f << nan, 3.0, -1.0, nan, 2.0;
    EXPECT_EQ(finite_range(f), std::make_pair(-1.0, 3.0));
    EXPECT_EQ(finite_range(VectorXd::Constant(3, 2.0)), std::make_pair(1.5, 2.5));
    EXPECT_EQ(finite_range(VectorXd::Constant(3, nan)), std::make_pair(0.0, 1.0));
    // 0..100 plus one outlier: the 2% quantiles are 2 and 98, whatever the outlier.
    VectorXd g(102);
    for (int i = 0; i <= 100; ++i)
        g[i] = i;
    g[101] = 1e6;
    const auto [lo, hi] = quantile_range(g, 0.02);
    EXPECT_NEAR(lo, 2.0, 1.0);
    EXPECT_NEAR(hi, 99.0, 1.0);
}

TEST(LapImage, bad_combinations_are_refused_with_the_flag_named) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    LapRun r = lap_cli({mesh, "-output_image", dir + "/x.jpg"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("-output_image"), std::string::npos) << r.err;
    r = lap_cli({mesh, "-batch", "-output_mesh", dir + "/o.off", "-image_size", "10", "10"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("-image_size needs -output_image"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/o.off"));
}

#ifndef LAPEDIT_HAVE_RENDER

TEST(LapImage, a_build_without_the_render_engine_refuses_output_image) {
    const std::string dir = test::temp_dir();
    const LapRun r = lap_cli({write_strip(dir), "-output_image", dir + "/x.png"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("-DLAPEDIT_BUILD_GUI=ON"), std::string::npos) << r.err;
}

#else

namespace {

bool is_red(const std::uint8_t* p) {
    return p[0] > 150 && p[1] < 70 && p[2] < 70;
}
bool is_yellow(const std::uint8_t* p) {
    return p[0] > 150 && p[1] > 150 && p[2] < 90;
}
// Channel c well above the other two (the headlight's specular adds a little to each).
bool dominated_by(const std::uint8_t* p, int c) {
    return p[c] > 200 && p[(c + 1) % 3] < 110 && p[(c + 2) % 3] < 110;
}
bool is_dark(const std::uint8_t* p) {
    return p[0] < 70 && p[1] < 70 && p[2] < 70;
}

int count_pixels(const Image& image, const std::function<bool(const std::uint8_t*)>& test) {
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            count += test(image.pixel(x, y)) ? 1 : 0;
    return count;
}

// The pixel of world point p in a default-size render of `mesh` (the step's framing).
const std::uint8_t* pixel_of(const Image& image, const Mesh& mesh, const Eigen::Vector3d& p) {
    Camera camera;
    camera.set_viewport(image.width, image.height);
    camera.fit_to_points(mesh.positions());
    const Eigen::Vector3d q = camera.project(p);
    return image.pixel(static_cast<int>(q.x()), static_cast<int>(q.y()));
}

Image render(const std::vector<std::string>& args, const std::string& png) {
    std::vector<std::string> all = args;
    all.push_back("-output_image");
    all.push_back(png);
    const LapRun r = lap_cli(all);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0)
        return {};
    return read_image(png);
}

}  // namespace

TEST(LapImage, plain_render_has_the_default_size_and_shows_the_mesh) {
    const std::string dir = test::temp_dir();
    const Image image = render({write_strip(dir)}, dir + "/plain.png");
    ASSERT_EQ(image.width, kDefaultImageWidth);
    ASSERT_EQ(image.height, kDefaultImageHeight);
    EXPECT_FALSE(is_uniform(image));
    // The strip's centre is covered (not the white background), a corner of the image is not.
    const std::uint8_t* c = pixel_of(image, lap_image_strip(), {2.0, 0.5, 0.0});
    EXPECT_FALSE(c[0] > 250 && c[1] > 250 && c[2] > 250);
    const std::uint8_t* corner = image.pixel(2, 2);
    EXPECT_TRUE(corner[0] > 250 && corner[1] > 250 && corner[2] > 250);
}

TEST(LapImage, image_size_sets_the_png_size_with_or_without_batch) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    Image image = render({mesh, "-image_size", "320", "200"}, dir + "/a.png");
    EXPECT_EQ(image.width, 320);
    EXPECT_EQ(image.height, 200);
    image = render({"-batch", mesh, "-image_size", "64", "48"}, dir + "/b.png");
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
}

TEST(LapImage, membrane_color_on_homer_shows_red_fixed_and_yellow_interpolated_points) {
    const std::string dir = test::temp_dir();
    const std::string png = dir + "/membrane.png";
    const Image image = render({test::cgal_mesh_path("homer.off"), "-membraneColor"}, png);
    ASSERT_FALSE(image.empty());
    EXPECT_FALSE(is_uniform(image));
    const int red = count_pixels(image, is_red);
    const int yellow = count_pixels(image, is_yellow);
    // 100 fixed vertices drawn as 7-pixel dots; the rest of the surface yellow.
    EXPECT_GT(red, 100 * 10) << "red pixels";
    EXPECT_GT(yellow, 20 * red) << "yellow pixels";

    // Without -membraneColor: the same membrane, shaded, neither red nor yellow.
    const Image plain = render({test::cgal_mesh_path("homer.off"), "-membrane"}, dir + "/m.png");
    EXPECT_LT(count_pixels(plain, is_red), red / 20);
    EXPECT_LT(count_pixels(plain, is_yellow), yellow / 20);
}

TEST(LapImage, interpolated_function_with_draw_reds_is_dark_at_the_low_end_red_at_the_high) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    const Image image =
        render({mesh, "-input_function", write_end_values(dir), "-drawReds"}, dir + "/reds.png");
    ASSERT_FALSE(image.empty());
    const Mesh m = lap_image_strip();
    const std::uint8_t* low = pixel_of(image, m, {0.1, 0.5, 0.0});
    const std::uint8_t* high = pixel_of(image, m, {3.9, 0.5, 0.0});
    const std::uint8_t* mid = pixel_of(image, m, {2.0, 0.5, 0.0});
    EXPECT_TRUE(is_dark(low)) << int(low[0]) << " " << int(low[1]) << " " << int(low[2]);
    EXPECT_TRUE(is_red(high)) << int(high[0]) << " " << int(high[1]) << " " << int(high[2]);
    // Linear in x: half-way red in the middle.
    EXPECT_GT(mid[0], low[0] + 40);
    EXPECT_LT(mid[0], high[0] - 40);
    EXPECT_LT(mid[1], 60);
}

TEST(LapImage, three_channel_map_is_red_at_the_low_end_and_blue_at_the_high) {
    const std::string dir = test::temp_dir();
    const Image image =
        render({write_strip(dir), "-input_function", write_end_values(dir)}, dir + "/rainbow.png");
    ASSERT_FALSE(image.empty());
    const Mesh m = lap_image_strip();
    const std::uint8_t* low = pixel_of(image, m, {0.1, 0.5, 0.0});
    const std::uint8_t* mid = pixel_of(image, m, {2.0, 0.5, 0.0});
    const std::uint8_t* high = pixel_of(image, m, {3.9, 0.5, 0.0});
    EXPECT_TRUE(dominated_by(low, 0)) << int(low[0]) << " " << int(low[1]) << " " << int(low[2]);
    EXPECT_TRUE(dominated_by(mid, 1)) << int(mid[0]) << " " << int(mid[1]) << " " << int(mid[2]);
    EXPECT_TRUE(dominated_by(high, 2))
        << int(high[0]) << " " << int(high[1]) << " " << int(high[2]);
}

TEST(LapImage, no_interp_shows_the_unknown_vertices_in_the_missing_colour) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    const std::string f = write_end_values(dir);
    const Image raw =
        render({mesh, "-input_function", f, "-noInterp", "-drawReds"}, dir + "/r.png");
    const Image interpolated = render({mesh, "-input_function", f, "-drawReds"}, dir + "/i.png");
    ASSERT_FALSE(raw.empty());
    ASSERT_FALSE(interpolated.empty());
    const int missing_raw = count_pixels(raw, is_yellow);
    const int missing_interpolated = count_pixels(interpolated, is_yellow);
    EXPECT_GT(missing_raw, 10000);
    EXPECT_LT(missing_interpolated, 50);
    // The middle of the strip is an unknown vertex region: missing colour there.
    EXPECT_TRUE(is_yellow(pixel_of(raw, lap_image_strip(), {2.0, 0.5, 0.0})));
}

TEST(LapImage, curvature_is_shown_as_the_field_when_rendering) {
    const std::string dir = test::temp_dir();
    const std::string mesh = dir + "/torus.off";
    write_mesh(torus(48, 24), mesh);
    const Image plain = render({mesh}, dir + "/plain.png");
    const Image curv = render({mesh, "-curvature", dir + "/h.txt"}, dir + "/curv.png");
    ASSERT_FALSE(curv.empty());
    EXPECT_TRUE(std::filesystem::exists(dir + "/h.txt"));
    // The torus's mean curvature varies around the tube: several hues of the map appear.
    const int reddish = count_pixels(
        curv, [](const std::uint8_t* p) { return p[0] > 120 && p[0] > 2 * p[2] && p[1] < p[0]; });
    const int bluish = count_pixels(
        curv, [](const std::uint8_t* p) { return p[2] > 120 && p[2] > 2 * p[0] && p[1] < p[2]; });
    EXPECT_GT(reddish, 500);
    EXPECT_GT(bluish, 500);
    EXPECT_FALSE(compare_images(plain, curv).match);
}

TEST(LapImage, texture_mapping_draws_the_image_through_the_uvs) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    // Left half of the texture blue, right half green; u = x / 4 along the strip.
    Image tex(64, 64, 0x0000ffffu);
    for (int y = 0; y < 64; ++y)
        for (int x = 32; x < 64; ++x) {
            std::uint8_t* p = tex.pixel(x, y);
            p[0] = 0, p[1] = 255, p[2] = 0;
        }
    write_png(dir + "/tex.png", tex);
    const Mesh m = lap_image_strip();
    MatrixXd uv(m.num_vertices(), 2);
    for (int v = 0; v < m.num_vertices(); ++v)
        uv.row(v) << m.positions()(v, 0) / 4.0, m.positions()(v, 1);
    write_uv(dir + "/uv.txt", uv);

    const Image plain = render({mesh}, dir + "/plain.png");
    const Image textured =
        render({mesh, "-textureMapping", dir + "/tex.png", dir + "/uv.txt"}, dir + "/tex_out.png");
    ASSERT_FALSE(textured.empty());
    EXPECT_FALSE(compare_images(plain, textured).match);
    const std::uint8_t* left = pixel_of(textured, m, {0.5, 0.5, 0.0});
    const std::uint8_t* right = pixel_of(textured, m, {3.5, 0.5, 0.0});
    EXPECT_TRUE(left[2] > 150 && left[0] < 60 && left[1] < 60)
        << int(left[0]) << " " << int(left[1]) << " " << int(left[2]);
    EXPECT_TRUE(right[1] > 150 && right[0] < 60 && right[2] < 60)
        << int(right[0]) << " " << int(right[1]) << " " << int(right[2]);
}

TEST(LapImage, parameterize_without_an_image_shows_a_checkerboard) {
    const std::string dir = test::temp_dir();
    const std::string mesh = dir + "/sphere.off";
    write_mesh(icosphere(3), mesh);
    const Image plain = render({mesh}, dir + "/plain.png");
    const Image checker = render({mesh, "-parameterize", dir + "/uv.txt"}, dir + "/checker.png");
    ASSERT_FALSE(checker.empty());
    EXPECT_TRUE(std::filesystem::exists(dir + "/uv.txt"));
    EXPECT_FALSE(compare_images(plain, checker).match);
    // Light and dark cells: many more distinct grey levels than the plain shading's extremes.
    const int dark = count_pixels(checker, is_dark);
    const int dark_plain = count_pixels(plain, is_dark);
    EXPECT_GT(dark, dark_plain + 1000);
}

TEST(LapImage, a_failing_step_writes_no_png) {
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    const std::string short_function = test::write_temp_file("short.txt", "0\n1\n");
    const std::string png = dir + "/never.png";
    LapRun r = lap_cli({mesh, "-input_function", short_function, "-output_image", png});
    EXPECT_EQ(r.code, 1);
    EXPECT_FALSE(std::filesystem::exists(png));

    // A missing texture image is named in the error, and nothing is written either.
    const Mesh m = lap_image_strip();
    write_uv(dir + "/uv.txt", MatrixXd::Zero(m.num_vertices(), 2));
    r = lap_cli({mesh, "-textureMapping", dir + "/no_such.png", dir + "/uv.txt", "-output_image",
                 png, "-output_mesh", dir + "/out.off"});
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("no_such.png"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(png));
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.off"));
}

TEST(LapImage, the_legend_shows_when_a_field_is_drawn) {
    // The field render has dark legend text / bar pixels outside the mesh that the plain one
    // lacks: compare the pixels the strip does not cover (rows above the strip).
    const std::string dir = test::temp_dir();
    const std::string mesh = write_strip(dir);
    const Image plain = render({mesh}, dir + "/plain.png");
    const Image field =
        render({mesh, "-input_function", write_end_values(dir)}, dir + "/field.png");
    ASSERT_FALSE(field.empty());
    Camera camera;
    camera.set_viewport(plain.width, plain.height);
    camera.fit_to_points(lap_image_strip().positions());
    const double top = camera.project({0.0, 1.0, 0.0}).y();
    const double bottom = camera.project({0.0, 0.0, 0.0}).y();
    int differing = 0;
    for (int y = 0; y < plain.height; ++y) {
        if (y >= top - 2 && y <= bottom + 2)
            continue;
        for (int x = 0; x < plain.width; ++x) {
            const std::uint8_t* a = plain.pixel(x, y);
            const std::uint8_t* b = field.pixel(x, y);
            differing += (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) > 60) ? 1 : 0;
        }
    }
    EXPECT_GT(differing, 200);
}

#endif
