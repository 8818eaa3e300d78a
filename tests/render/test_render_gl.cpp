// Headless EGL renders: golden images for each kind of scene, plus checks whose answers come
// from elsewhere (picked field values vs drawn colours, texture orientation, marker colours,
// in-place updates equal to a fresh upload). Regenerate goldens:
//   LAPEDIT_UPDATE_GOLDENS=1 build/tests/render/test_render_gl
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/render/colormap.h"
#include "engine/render/context.h"
#include "engine/render/gl.h"
#include "engine/render/image_diff.h"
#include "engine/render/picking.h"
#include "engine/render/render_error.h"
#include "engine/render/renderer.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using Eigen::Vector3d;

constexpr int kW = 320, kH = 240;

class RenderGl : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // Headless means no display server at all.
        unsetenv("DISPLAY");
        unsetenv("WAYLAND_DISPLAY");
        try {
            context_ = create_headless_context(kW, kH).release();
        } catch (const std::exception& e) {
            context_error_ = e.what();
        }
    }
    static void TearDownTestSuite() {
        delete context_;
        context_ = nullptr;
    }
    void SetUp() override {
        ASSERT_NE(context_, nullptr) << context_error_;
        context_->make_current();
        renderer_ = std::make_unique<Renderer>();
    }
    void TearDown() override { renderer_.reset(); }

    static Camera fitted(const Mesh& mesh, int w = kW, int h = kH) {
        Camera camera;
        camera.set_viewport(w, h);
        camera.fit_to_points(mesh.positions());
        return camera;
    }

    static RenderContext* context_;
    static std::string context_error_;
    std::unique_ptr<Renderer> renderer_;
};

RenderContext* RenderGl::context_ = nullptr;
std::string RenderGl::context_error_;

std::array<int, 3> rgb_at(const Image& image, double x, double y) {
    const std::uint8_t* p = image.pixel(static_cast<int>(x), static_cast<int>(y));
    return {p[0], p[1], p[2]};
}

std::array<int, 3> to_bytes(const Rgba& c) {
    return {static_cast<int>(std::lround(255 * c.r)), static_cast<int>(std::lround(255 * c.g)),
            static_cast<int>(std::lround(255 * c.b))};
}

void expect_near_rgb(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance,
                     const std::string& what) {
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(a[k], b[k], tolerance) << what << " channel " << k;
}

// Compares against tests/golden/render_<name>.png; a missing golden fails the test.
void expect_golden(const Image& actual, const std::string& name) {
    ASSERT_FALSE(is_uniform(actual)) << name << ": the render is blank";
    ASSERT_GT(count_colors(actual), 8) << name << ": the render has almost no content";
    const std::string golden = test::source_path("tests/golden/render_" + name + ".png");
    const char* update = std::getenv("LAPEDIT_UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
        write_png(golden, actual);
        std::cout << "updated golden " << golden << "\n";
        return;
    }
    const std::string dir = test::temp_dir();
    const std::string actual_path = dir + "/" + name + "_actual.png";
    if (!std::filesystem::exists(golden)) {
        write_png(actual_path, actual);
        FAIL()
            << "golden image " << golden << " is missing; this render is at " << actual_path
            << ". Create goldens with LAPEDIT_UPDATE_GOLDENS=1 build/tests/render/test_render_gl";
    }
    // Renders here are byte-identical run to run; the tolerance is for other Mesa versions.
    ImageDiffOptions options;
    options.channel_threshold = 16;
    options.max_differing_fraction = 0.005;
    const ImageDiffResult r = compare_images(read_image(golden), actual, options);
    if (!r.match) {
        write_png(actual_path, actual);
        const std::string diff_path = dir + "/" + name + "_diff.png";
        if (!r.diff.empty())
            write_png(diff_path, r.diff);
        ADD_FAILURE() << name << " differs from " << golden << ": " << r.summary()
                      << "\n  actual: " << actual_path << "\n  diff:   " << diff_path;
    }
}

TEST_F(RenderGl, context_is_opengl_33_core_without_a_display) {
    EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_GE(major * 10 + minor, 33);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    std::cout << "GL: " << context_->description() << "\n";
    EXPECT_EQ(context_->framebuffer_size().width, kW);
}

// ------------------------------------------------------------------------------ goldens ---

TEST_F(RenderGl, golden_shaded_wireframe) {
    const Mesh mesh = icosphere(2);
    renderer_->set_mesh(mesh);
    Camera camera = fitted(mesh);
    camera.orbit(30, -20);
    ViewState view;
    view.show_wireframe = true;
    view.wireframe_width = 1.5f;
    expect_golden(renderer_->render_image(view, camera, kW, kH), "shaded_wireframe");
}

TEST_F(RenderGl, golden_flat_shading) {
    const Mesh mesh = icosphere(1);
    renderer_->set_mesh(mesh);
    Camera camera = fitted(mesh);
    camera.orbit(-40, 25);
    ViewState view;
    view.shading = Shading::Flat;
    view.surface_color = {0.9f, 0.6f, 0.3f, 1.0f};
    expect_golden(renderer_->render_image(view, camera, kW, kH), "flat_shading");
}

TEST_F(RenderGl, golden_scalar_field_viridis_with_legend) {
    const Mesh mesh = icosphere(4);
    renderer_->set_mesh(mesh);
    renderer_->set_scalar_field(mesh.positions().col(1));
    ViewState view;
    view.color_source = SurfaceColor::ScalarField;
    view.colormap = Colormap::Viridis;
    view.field_min = -1.0;
    view.field_max = 1.0;
    Camera camera = fitted(mesh);
    camera.zoom(1.25);  // room for the legend
    expect_golden(renderer_->render_image(view, camera, kW, kH), "field_viridis");
}

TEST_F(RenderGl, golden_scalar_field_coolwarm_with_missing_values) {
    const Mesh mesh = torus(64, 32);
    renderer_->set_mesh(mesh);
    VectorXd f(mesh.num_vertices());
    for (int i = 0; i < f.size(); ++i) {
        const double angle = std::atan2(mesh.positions()(i, 1), mesh.positions()(i, 0));
        f[i] = angle > 2.2 ? std::nan("") : std::sin(angle) * 3.0;  // a sector without values
    }
    renderer_->set_scalar_field(f);
    ViewState view;
    view.color_source = SurfaceColor::ScalarField;
    view.colormap = Colormap::Coolwarm;
    view.field_min = -3.0;
    view.field_max = 3.0;
    Camera camera = fitted(mesh);
    camera.orbit(0, 50);
    camera.zoom(1.2);
    expect_golden(renderer_->render_image(view, camera, kW, kH), "field_coolwarm_missing");
}

TEST_F(RenderGl, golden_rainbow_and_reds) {
    // The seed's two maps side by side in one image: top half rainbow, bottom half reds.
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    renderer_->set_scalar_field(mesh.positions().col(0));
    ViewState view;
    view.color_source = SurfaceColor::ScalarField;
    view.field_min = -1.0;
    view.field_max = 1.0;
    Camera camera = fitted(mesh, kW, kH / 2);
    camera.zoom(1.6);
    camera.pan(0, -22);  // above the legend
    view.colormap = Colormap::ThreeChannel;
    const Image top = renderer_->render_image(view, camera, kW, kH / 2);
    view.colormap = Colormap::Reds;
    const Image bottom = renderer_->render_image(view, camera, kW, kH / 2);
    Image both(kW, kH);
    std::copy(top.rgba.begin(), top.rgba.end(), both.rgba.begin());
    std::copy(bottom.rgba.begin(), bottom.rgba.end(), both.rgba.begin() + top.rgba.size());
    expect_golden(both, "field_rainbow_reds");
}

MatrixXd warped_uv(const Mesh& grid_mesh) {
    MatrixXd uv(grid_mesh.num_vertices(), 2);
    for (int i = 0; i < uv.rows(); ++i) {
        const double x = grid_mesh.positions()(i, 0), y = grid_mesh.positions()(i, 1);
        uv(i, 0) = x + 0.15 * std::sin(std::numbers::pi * y);
        uv(i, 1) = y * (0.6 + 0.4 * x);
    }
    return uv;
}

TEST_F(RenderGl, golden_uv_view) {
    const Mesh mesh = grid(10, 10);
    renderer_->set_mesh(mesh);
    const MatrixXd uv = warped_uv(mesh);
    renderer_->set_uv(uv);
    ViewState view;
    view.uv_view = true;
    view.show_surface = false;
    view.show_wireframe = true;
    view.point_sets.push_back({{0, 10, 120}, {1.0f, 0.0f, 0.0f, 1.0f}, 8.0f});
    expect_golden(renderer_->render_image(view, make_uv_camera(uv, kW, kH), kW, kH), "uv_view");
}

MatrixXd spherical_uv(const Mesh& mesh) {
    MatrixXd uv(mesh.num_vertices(), 2);
    for (int i = 0; i < uv.rows(); ++i) {
        const Vector3d p = row3(mesh.positions(), i).normalized();
        uv(i, 0) = 0.5 + std::atan2(p.x(), p.z()) / (2.0 * std::numbers::pi);
        uv(i, 1) = std::acos(std::clamp(-p.y(), -1.0, 1.0)) / std::numbers::pi;
    }
    return uv;
}

TEST_F(RenderGl, golden_checker_texture) {
    const Mesh mesh = icosphere(4);
    renderer_->set_mesh(mesh);
    renderer_->set_uv(spherical_uv(mesh));
    renderer_->set_texture(checkerboard_texture(256, 16));
    ViewState view;
    view.color_source = SurfaceColor::Texture;
    Camera camera = fitted(mesh);
    camera.orbit(0, -15);
    expect_golden(renderer_->render_image(view, camera, kW, kH), "checker_texture");
}

ViewState markers_view(const Mesh& mesh) {
    ViewState view;
    view.show_roi = true;
    view.anchors.push_back({Vector3d(0.0, 0.0, 1.0), AnchorRole::Fixed, false});
    view.anchors.push_back({Vector3d(0.0, 0.0, -1.0), AnchorRole::Fixed, false});  // hidden
    view.anchors.push_back({Vector3d(0.6, 0.6, 0.529), AnchorRole::Handle, true});
    VertexPointSet fixed{{}, {1.0f, 0.0f, 0.0f, 1.0f}, 7.0f};
    VertexPointSet free{{}, {1.0f, 1.0f, 0.0f, 1.0f}, 5.0f};
    for (int v = 0; v < mesh.num_vertices(); v += 7)
        (mesh.positions()(v, 1) < -0.3 ? fixed : free).vertices.push_back(v);
    view.point_sets = {fixed, free};
    return view;
}

VectorXd roi_mask(const Mesh& mesh) {
    VectorXd mask(mesh.num_vertices());
    for (int i = 0; i < mask.size(); ++i)
        mask[i] = mesh.positions()(i, 0) > 0.2 ? 1.0 : 0.0;
    return mask;
}

TEST_F(RenderGl, golden_markers_and_roi) {
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    renderer_->set_roi_mask(roi_mask(mesh));
    Camera camera = fitted(mesh);
    camera.set_preset(ViewPreset::Front);
    expect_golden(renderer_->render_image(markers_view(mesh), camera, kW, kH), "markers_roi");
}

TEST_F(RenderGl, a_mesh_far_away_or_of_an_extreme_size_renders_as_at_the_origin) {
    const Mesh base = icosphere(3);
    const auto render = [&](const Mesh& mesh, const ViewState& view) {
        renderer_->set_mesh(mesh);
        renderer_->set_roi_mask(roi_mask(base));
        Camera camera = fitted(mesh);
        camera.set_preset(ViewPreset::Front);
        return renderer_->render_image(view, camera, kW, kH);
    };
    const Image expected = render(base, markers_view(base));
    ASSERT_FALSE(is_uniform(expected));
    struct Transform {
        const char* name;
        double scale;
        Vector3d offset;
    };
    for (const Transform& t : {Transform{"x2^300", std::ldexp(1.0, 300), Vector3d::Zero()},
                               Transform{"x2^-300", std::ldexp(1.0, -300), Vector3d::Zero()},
                               Transform{"x1e100", 1e100, Vector3d::Zero()},
                               Transform{"+1e12", 1.0, Vector3d(1e12, -1e12, 1e12)}}) {
        Mesh mesh = base;
        MatrixXd P = base.positions() * t.scale;
        P.rowwise() += t.offset.transpose();
        mesh.set_positions(P);
        ViewState view = markers_view(base);
        for (AnchorMarker& a : view.anchors)
            a.position = a.position * t.scale + t.offset;
        const Image actual = render(mesh, view);
        ImageDiffOptions options;
        options.channel_threshold = 16;
        options.max_differing_fraction = 0.005;
        const ImageDiffResult r = compare_images(expected, actual, options);
        EXPECT_TRUE(r.match) << t.name << ": " << r.summary();
    }
}

TEST_F(RenderGl, golden_cgal_homer) {
    // A real mesh from Debian's libcgal-demo, as the seed's examples use.
    const Mesh mesh = read_mesh(test::cgal_mesh_path("homer.off"));
    renderer_->set_mesh(mesh);
    Camera camera = fitted(mesh);
    camera.orbit(-25, 0);
    ViewState view;
    view.anchors.push_back({row3(mesh.positions(), 2441), AnchorRole::Handle, true});
    view.anchors.push_back({row3(mesh.positions(), 746), AnchorRole::Fixed, false});
    view.anchors.push_back({row3(mesh.positions(), 629), AnchorRole::Fixed, false});
    expect_golden(renderer_->render_image(view, camera, kW, kH), "cgal_homer");
}

// ----------------------------------------------------------- checks with other answers ---

TEST_F(RenderGl, drawn_field_colours_equal_the_picked_field_values) {
    const Mesh mesh = icosphere(4);
    VectorXd f(mesh.num_vertices());
    for (int i = 0; i < f.size(); ++i)
        f[i] = mesh.positions()(i, 0) + 0.5 * mesh.positions()(i, 1);
    renderer_->set_mesh(mesh);
    renderer_->set_scalar_field(f);
    ViewState view;
    view.color_source = SurfaceColor::ScalarField;
    view.lighting = false;
    view.show_legend = false;
    view.field_min = -1.2;
    view.field_max = 1.2;
    Camera camera = fitted(mesh);
    camera.orbit(25, 15);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    const Picker picker(mesh);
    const auto background = to_bytes(view.background);

    int compared = 0, coverage_mismatch = 0;
    for (int y = 2; y < kH - 2; y += 3)
        for (int x = 2; x < kW - 2; x += 3) {
            // Skip the silhouette: all 3x3 neighbours must agree on hit or miss.
            int hits = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    hits += picker.pick(camera.ray_through_pixel(x + dx + 0.5, y + dy + 0.5))
                                .has_value();
            if (hits != 0 && hits != 9)
                continue;
            const auto hit = picker.pick(camera.ray_through_pixel(x + 0.5, y + 0.5));
            const auto drawn = rgb_at(image, x, y);
            if (!hit) {
                coverage_mismatch += drawn != background;
                continue;
            }
            double value = 0.0;
            for (int c = 0; c < 3; ++c)
                value += hit->barycentric[c] * f[mesh.faces()(hit->face, c)];
            const auto expected = colormap_color(view.colormap, (value + 1.2) / 2.4);
            const std::array<int, 3> want = {int(std::lround(255 * expected[0])),
                                             int(std::lround(255 * expected[1])),
                                             int(std::lround(255 * expected[2]))};
            expect_near_rgb(drawn, want, 4, "pixel " + std::to_string(x) + "," + std::to_string(y));
            ++compared;
        }
    EXPECT_GT(compared, 1500);
    EXPECT_EQ(coverage_mismatch, 0);
}

TEST_F(RenderGl, wireframe_width_is_in_pixels) {
    const Mesh mesh = icosphere(2);
    renderer_->set_mesh(mesh);
    const Camera camera = fitted(mesh);
    ViewState view;
    view.lighting = false;
    view.wireframe_color = {0.0f, 0.0f, 0.0f, 1.0f};
    auto dark_pixels = [&](const Image& image) {
        int n = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                n += image.pixel(x, y)[1] < 100;
        return n;
    };
    const int none = dark_pixels(renderer_->render_image(view, camera, kW, kH));
    view.show_wireframe = true;
    view.wireframe_width = 1.0f;
    const int thin = dark_pixels(renderer_->render_image(view, camera, kW, kH));
    view.wireframe_width = 3.0f;
    const int thick = dark_pixels(renderer_->render_image(view, camera, kW, kH));
    EXPECT_EQ(none, 0);
    EXPECT_GT(thin, 1000);
    // Three times the width: between 2x and 4x the ink (lines overlap at the vertices).
    EXPECT_GT(thick, 2 * thin);
    EXPECT_LT(thick, 4 * thin);
    // pixel_scale (HiDPI) multiplies the width.
    view.wireframe_width = 1.0f;
    view.pixel_scale = 3.0f;
    EXPECT_EQ(dark_pixels(renderer_->render_image(view, camera, kW, kH)), thick);
}

TEST_F(RenderGl, flat_shading_has_one_colour_per_face) {
    const Mesh mesh = icosphere(0);  // 20 faces
    renderer_->set_mesh(mesh);
    Camera camera = fitted(mesh);
    camera.orbit(20, 10);
    RenderTarget target(kW, kH, 0);  // no multisampling: no blended edge colours
    ViewState view;
    view.shading = Shading::Flat;
    renderer_->draw(view, camera, target);
    const int flat = count_colors(target.read_pixels());
    view.shading = Shading::Smooth;
    renderer_->draw(view, camera, target);
    const int smooth = count_colors(target.read_pixels());
    EXPECT_LE(flat, 1 + 20);
    EXPECT_GE(flat, 1 + 5);  // at least five faces face the camera
    EXPECT_GT(smooth, 100);
}

TEST_F(RenderGl, texture_is_upright_through_the_uvs) {
    // Four quadrants of distinct colours, top row first as in an image file.
    Texture texture;
    texture.width = texture.height = 64;
    texture.rgba.resize(4 * 64 * 64);
    const std::uint8_t quadrant[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 255}};
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const auto* c = quadrant[(y >= 32) * 2 + (x >= 32)];
            std::copy_n(c, 3, &texture.rgba[4 * (y * 64 + x)]);
            texture.rgba[4 * (y * 64 + x) + 3] = 255;
        }
    // A unit grid seen from the front with uv = (x, y).
    const Mesh mesh = grid(8, 8);
    renderer_->set_mesh(mesh);
    renderer_->set_uv(mesh.positions().leftCols(2));
    renderer_->set_texture(texture);
    ViewState view;
    view.color_source = SurfaceColor::Texture;
    view.lighting = false;
    const Camera camera = fitted(mesh);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    for (double u : {0.25, 0.75})
        for (double v : {0.25, 0.75}) {
            const Vector3d q = camera.project(Vector3d(u, v, 0.0));
            // The CPU reference of engine/geometry/param/texture.h: v = 0 is the bottom row.
            const auto want = sample_nearest(texture, u, v);
            expect_near_rgb(rgb_at(image, q.x(), q.y()), {want[0], want[1], want[2]}, 2,
                            "uv " + std::to_string(u) + "," + std::to_string(v));
        }
    // And spelled out: the image's top-left quadrant (red) is at u < 0.5, v > 0.5.
    const Vector3d top_left = camera.project(Vector3d(0.25, 0.75, 0.0));
    expect_near_rgb(rgb_at(image, top_left.x(), top_left.y()), {255, 0, 0}, 2, "top-left");
}

TEST_F(RenderGl, uv_view_draws_the_mesh_at_its_uvs) {
    const Mesh mesh = grid(6, 6);
    MatrixXd shifted = mesh.positions();
    shifted.col(0).array() += 10.0;  // 3D positions far from the uvs: must not matter
    renderer_->set_mesh(Mesh(shifted, mesh.faces()));
    MatrixXd uv = mesh.positions().leftCols(2);
    uv.col(0) *= 2.0;  // a 2 by 1 rectangle
    renderer_->set_uv(uv);
    ViewState view;
    view.uv_view = true;
    view.surface_color = {0.2f, 0.6f, 0.2f, 1.0f};
    const Camera camera = make_uv_camera(uv, kW, kH);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    const Vector3d inside = camera.project(Vector3d(1.0, 0.5, 0.0));
    const Vector3d outside = camera.project(Vector3d(1.0, 1.2, 0.0));
    expect_near_rgb(rgb_at(image, inside.x(), inside.y()), to_bytes(view.surface_color), 1,
                    "inside the uv rectangle");
    expect_near_rgb(rgb_at(image, outside.x(), outside.y()), to_bytes(view.background), 0,
                    "outside");
}

TEST_F(RenderGl, uv_view_draws_only_the_faces_the_parameterization_kept) {
    const Mesh mesh = grid(6, 6);
    renderer_->set_mesh(mesh);
    const MatrixXd uv = mesh.positions().leftCols(2);
    renderer_->set_uv(uv);
    // Keep the faces whose centroid lies left of x = 0.5: the right half must be background.
    std::vector<int> kept;
    for (int f = 0; f < mesh.num_faces(); ++f) {
        double x = 0;
        for (int k = 0; k < 3; ++k)
            x += uv(mesh.faces()(f, k), 0) / 3.0;
        if (x < 0.5)
            kept.push_back(f);
    }
    MatrixXi F(kept.size(), 3);
    for (size_t i = 0; i < kept.size(); ++i)
        F.row(i) = mesh.faces().row(kept[i]);
    renderer_->set_uv_faces(F);
    ViewState view;
    view.uv_view = true;
    view.surface_color = {0.2f, 0.6f, 0.2f, 1.0f};
    const Camera camera = make_uv_camera(uv, kW, kH);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    const Vector3d left = camera.project(Vector3d(0.25, 0.5, 0.0));
    const Vector3d right = camera.project(Vector3d(0.75, 0.5, 0.0));
    expect_near_rgb(rgb_at(image, left.x(), left.y()), to_bytes(view.surface_color), 1, "kept");
    expect_near_rgb(rgb_at(image, right.x(), right.y()), to_bytes(view.background), 0, "cut");
    // Clearing draws every face again; the 3D view never used the subset.
    renderer_->set_uv_faces(MatrixXi());
    const Image all = renderer_->render_image(view, camera, kW, kH);
    expect_near_rgb(rgb_at(all, right.x(), right.y()), to_bytes(view.surface_color), 1, "all");
    EXPECT_THROW(renderer_->set_uv_faces(MatrixXi::Constant(1, 3, 999)), InvalidInputException);
}

TEST_F(RenderGl, anchors_have_their_colours_and_hidden_ones_do_not_show) {
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    Camera camera = fitted(mesh);
    camera.set_preset(ViewPreset::Front);
    ViewState view;
    view.anchors.push_back({Vector3d(0.0, 0.0, 1.0), AnchorRole::Fixed, false});
    view.anchors.push_back({Vector3d(0.0, 0.5, -0.866), AnchorRole::Fixed, false});  // behind
    view.anchors.push_back({Vector3d(0.6, 0.0, 0.8), AnchorRole::Handle, true});
    view.anchor_size = 20.0f;
    Camera cam = camera;
    cam.set_viewport(kW, kH);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    const Vector3d front = cam.project(view.anchors[0].position);
    const Vector3d back = cam.project(view.anchors[1].position);
    const Vector3d handle = cam.project(view.anchors[2].position);
    expect_near_rgb(rgb_at(image, front.x(), front.y()), to_bytes(view.fixed_anchor_color), 2,
                    "fixed anchor");
    expect_near_rgb(rgb_at(image, handle.x(), handle.y()), to_bytes(view.handle_color), 2,
                    "handle");
    // The selected handle's ring: 1.4 x 20 px wide, ring between 62% and ~85% of the radius.
    expect_near_rgb(rgb_at(image, handle.x() + 0.75 * 14.0, handle.y()),
                    to_bytes(view.selected_color), 2, "selection ring");
    // The back anchor is hidden by the sphere: the pixel is lit surface, no blue.
    const auto hidden = rgb_at(image, back.x(), back.y());
    const auto surface = to_bytes(view.surface_color);
    EXPECT_LT(std::abs(hidden[2] - hidden[0]), std::abs(surface[2] - surface[0]) + 30);
    EXPECT_GT(hidden[0], 100);
}

TEST_F(RenderGl, roi_tints_only_the_region) {
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    renderer_->set_roi_mask(roi_mask(mesh));
    Camera camera = fitted(mesh);
    camera.set_preset(ViewPreset::Front);
    ViewState view;
    view.show_roi = true;
    const Image image = renderer_->render_image(view, camera, kW, kH);
    Camera cam = camera;
    cam.set_viewport(kW, kH);
    const Vector3d in = cam.project(Vector3d(0.6, 0.0, 0.8));    // x > 0.2: inside
    const Vector3d out = cam.project(Vector3d(-0.6, 0.0, 0.8));  // mirror image: outside
    const auto a = rgb_at(image, in.x(), in.y()), b = rgb_at(image, out.x(), out.y());
    EXPECT_GT(a[0] - a[2], b[0] - b[2] + 60);  // orange tint: red up, blue down
    view.show_roi = false;
    const Image plain = renderer_->render_image(view, camera, kW, kH);
    expect_near_rgb(rgb_at(plain, in.x(), in.y()), rgb_at(plain, out.x(), out.y()), 2,
                    "mirror pixels without the tint");
}

TEST_F(RenderGl, legend_shows_the_colormap_ends_and_the_range) {
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    renderer_->set_scalar_field(mesh.positions().col(1));
    ViewState view;
    view.color_source = SurfaceColor::ScalarField;
    view.colormap = Colormap::ThreeChannel;
    view.field_min = -2.0;
    view.field_max = 5.0;
    Camera camera = fitted(mesh);
    camera.zoom(1.6);
    const Image with = renderer_->render_image(view, camera, kW, kH);
    // Find the bar: the bottom-most row with pure red at the left and pure blue at the right.
    int bar_row = -1, left = -1, right = -1;
    for (int y = kH - 1; y >= kH / 2 && bar_row < 0; --y) {
        int l = -1, r = -1;
        for (int x = 0; x < kW; ++x) {
            const auto c = rgb_at(with, x, y);
            if (l < 0 && c[0] > 240 && c[1] < 20 && c[2] < 20)
                l = x;
            if (c[2] > 240 && c[0] < 20 && c[1] < 20)
                r = x;
        }
        if (l >= 0 && r > l + 60)
            bar_row = y, left = l, right = r;
    }
    ASSERT_GE(bar_row, 0) << "no colour bar found";
    EXPECT_NEAR(0.5 * (left + right), kW / 2.0, 3.0);  // centred
    // Text under the bar: dark ink pixels.
    int ink = 0;
    for (int y = bar_row + 3; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            ink += rgb_at(with, x, y)[0] < 60 && rgb_at(with, x, y)[1] < 60;
    EXPECT_GT(ink, 40);
    // Another range prints other digits; no legend leaves no bar.
    view.field_max = 7.0;
    EXPECT_FALSE(compare_images(with, renderer_->render_image(view, camera, kW, kH)).match);
    view.show_legend = false;
    const Image without = renderer_->render_image(view, camera, kW, kH);
    expect_near_rgb(rgb_at(without, left + 2, bar_row), to_bytes(view.background), 0, "no bar");
}

TEST_F(RenderGl, update_positions_is_in_place_and_equals_a_fresh_upload) {
    const Mesh mesh = icosphere(3);
    renderer_->set_mesh(mesh);
    renderer_->set_scalar_field(mesh.positions().col(2));
    const MeshBufferIds ids = renderer_->buffer_ids();
    ASSERT_NE(ids.position, 0u);
    ViewState view;
    view.show_wireframe = true;
    view.color_source = SurfaceColor::ScalarField;
    view.field_min = -1.0;
    view.field_max = 1.0;
    const Camera camera = fitted(mesh);
    const Image before = renderer_->render_image(view, camera, kW, kH);

    MatrixXd moved = mesh.positions();
    for (int step = 1; step <= 3; ++step) {
        for (int i = 0; i < moved.rows(); ++i)
            moved(i, 0) = mesh.positions()(i, 0) * (1.0 - 0.15 * step);  // squash along x
        renderer_->update_positions(moved);
        const MeshBufferIds now = renderer_->buffer_ids();
        EXPECT_EQ(now.position, ids.position);
        EXPECT_EQ(now.normal, ids.normal);
        EXPECT_EQ(now.index, ids.index);
        EXPECT_EQ(now.surface_vao, ids.surface_vao);
        EXPECT_TRUE(glIsBuffer(now.position));
    }
    const Image after = renderer_->render_image(view, camera, kW, kH);
    EXPECT_GT(compare_images(before, after).differing_fraction, 0.05);

    // A second renderer given the moved mesh from scratch draws the same pixels.
    Renderer fresh;
    fresh.set_mesh(Mesh(moved, mesh.faces()));
    fresh.set_scalar_field(mesh.positions().col(2));
    const ImageDiffResult same = compare_images(fresh.render_image(view, camera, kW, kH), after);
    EXPECT_EQ(same.differing_pixels, 0) << same.summary();
}

TEST_F(RenderGl, renders_are_deterministic_and_any_size_works) {
    const Mesh mesh = torus(40, 20);
    renderer_->set_mesh(mesh);
    ViewState view;
    view.show_wireframe = true;
    const Camera camera = fitted(mesh);
    const Image a = renderer_->render_image(view, camera, kW, kH);
    const Image b = renderer_->render_image(view, camera, kW, kH);
    EXPECT_EQ(a.rgba, b.rgba);
    for (auto [w, h] : {std::pair{1000, 37}, std::pair{17, 400}, std::pair{1, 1}}) {
        const Image image = renderer_->render_image(view, camera, w, h);
        EXPECT_EQ(image.width, w);
        EXPECT_EQ(image.height, h);
        if (w > 1) {
            EXPECT_FALSE(is_uniform(image)) << w << "x" << h;
        }
    }
}

TEST_F(RenderGl, bad_input_is_rejected_with_typed_errors) {
    const Mesh mesh = icosphere(1);
    renderer_->set_mesh(mesh);
    const MeshBufferIds ids = renderer_->buffer_ids();
    EXPECT_THROW(renderer_->set_scalar_field(VectorXd::Zero(3)), InvalidInputException);
    EXPECT_THROW(renderer_->set_vertex_colors(MatrixXd::Zero(mesh.num_vertices(), 2)),
                 InvalidInputException);
    EXPECT_THROW(renderer_->set_uv(MatrixXd::Zero(2, 2)), InvalidInputException);
    EXPECT_THROW(renderer_->update_positions(MatrixXd::Zero(4, 3)), InvalidInputException);
    MatrixXd nan = mesh.positions();
    nan(1, 1) = std::nan("");
    EXPECT_THROW(renderer_->update_positions(nan), InvalidInputException);
    EXPECT_EQ(renderer_->buffer_ids().position, ids.position);
    ViewState view;
    view.point_sets.push_back({{mesh.num_vertices()}, {}, 5.0f});
    EXPECT_THROW(renderer_->render_image(view, fitted(mesh), 64, 64), InvalidInputException);
    EXPECT_THROW(RenderTarget(0, 10), RenderException);
}

TEST_F(RenderGl, vertex_colours_are_drawn_as_given) {
    const Mesh mesh = grid(2, 2);
    renderer_->set_mesh(mesh);
    MatrixXd colors(mesh.num_vertices(), 3);
    colors.rowwise() = Eigen::RowVector3d(0.2, 0.4, 0.8);
    renderer_->set_vertex_colors(colors);
    ViewState view;
    view.color_source = SurfaceColor::VertexColors;
    view.lighting = false;
    const Camera camera = fitted(mesh);
    const Image image = renderer_->render_image(view, camera, kW, kH);
    expect_near_rgb(rgb_at(image, kW / 2, kH / 2), {51, 102, 204}, 1, "centre");
}

}  // namespace
}  // namespace lapedit

namespace lapedit {
namespace {

// A quad mesh's wireframe draws the quads' sides, not the diagonals of their fan triangles; the
// same grid as triangles draws its diagonals.
TEST_F(RenderGl, polygon_wireframe_has_no_diagonals) {
    for (const bool quads : {true, false}) {
        SCOPED_TRACE(quads ? "quads" : "triangles");
        const Mesh mesh = quads ? quad_grid(2, 2) : grid(2, 2);
        renderer_->set_mesh(mesh);
        Camera camera = fitted(mesh);
        ViewState view;
        view.show_surface = false;
        view.show_wireframe = true;
        view.wireframe_width = 3.0f;
        view.wireframe_color = {0.0f, 0.0f, 0.0f, 1.0f};
        const Image image = renderer_->render_image(view, camera, kW, kH);
        // Cell (0, 0) is [0, 0.5]²: its fan diagonal runs from (0, 0) to (0.5, 0.5).
        const Vector3d diagonal = camera.project(Vector3d(0.25, 0.25, 0.0));
        const Vector3d side = camera.project(Vector3d(0.25, 0.5, 0.0));
        EXPECT_LT(rgb_at(image, side.x(), side.y())[0], 128) << "a side is drawn";
        if (quads)
            EXPECT_EQ(rgb_at(image, diagonal.x(), diagonal.y())[0], 255) << "no diagonal";
        else
            EXPECT_LT(rgb_at(image, diagonal.x(), diagonal.y())[0], 128) << "the diagonal";
    }
}

}  // namespace
}  // namespace lapedit
