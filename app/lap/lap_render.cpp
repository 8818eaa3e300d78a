#include "app/lap/lap_render.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/param/texture.h"

#ifdef LAPEDIT_HAVE_RENDER
#include "engine/render/camera.h"
#include "engine/render/context.h"
#include "engine/render/image.h"
#include "engine/render/renderer.h"
#include "engine/render/view_state.h"
#endif

namespace lapedit::lap {

bool image_rendering_available() {
#ifdef LAPEDIT_HAVE_RENDER
    return true;
#else
    return false;
#endif
}

void check_image_options(const LapOptions& o) {
    if (o.output_image.empty())
        return;
    if (!image_rendering_available()) {
        fail(
            "-output_image needs the render engine, which this build lacks "
            "(configure with -DLAPEDIT_BUILD_GUI=ON)");
    }
    std::string ext = std::filesystem::path(o.output_image).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext != ".png")
        fail("-output_image writes a PNG: '" + o.output_image + "' does not end in .png");
    if (o.image_size && (o.image_size->first < 1 || o.image_size->second < 1 ||
                         o.image_size->first > 8192 || o.image_size->second > 8192)) {
        fail("-image_size: width and height must be in [1, 8192]");
    }
}

ImageContent image_content(const BatchRun& run) {
    const LapOptions& o = run.options;
    if (o.membrane_color && run.point_flags.size() == run.mesh.num_vertices())
        return ImageContent::MembraneColors;
    if (!o.input_function.empty() && run.function.size() == run.mesh.num_vertices())
        return ImageContent::Function;
    if (!o.curvature.empty())
        return ImageContent::Curvature;
    if (!o.texture_image.empty() && run.uv.rows() == run.mesh.num_vertices())
        return ImageContent::Texture;
    if (!o.parameterize.empty() && run.uv.rows() == run.mesh.num_vertices())
        return ImageContent::Checkerboard;
    return ImageContent::Shaded;
}

std::pair<double, double> finite_range(const VectorXd& values) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const double x : values) {
        if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    }
    if (lo > hi)
        return {0.0, 1.0};
    if (lo == hi)
        return {lo - 0.5, hi + 0.5};
    return {lo, hi};
}

std::pair<double, double> quantile_range(const VectorXd& values, double fraction) {
    std::vector<double> finite;
    for (const double x : values)
        if (std::isfinite(x))
            finite.push_back(x);
    if (finite.empty())
        return finite_range(values);
    std::sort(finite.begin(), finite.end());
    const auto rank = [&](double q) {
        const double r = std::round(q * static_cast<double>(finite.size() - 1));
        return finite[static_cast<size_t>(r)];
    };
    const double lo = rank(fraction), hi = rank(1.0 - fraction);
    if (!(lo < hi))
        return finite_range(values);
    return {lo, hi};
}

#ifdef LAPEDIT_HAVE_RENDER

void render_image_step(BatchRun& run) {
    const LapOptions& o = run.options;
    check_image_options(o);
    const int width = o.image_size ? o.image_size->first : kDefaultImageWidth;
    const int height = o.image_size ? o.image_size->second : kDefaultImageHeight;
    const int n = run.mesh.num_vertices();
    const ImageContent content = image_content(run);

    // Everything that can fail on the CPU side comes before the GL context.
    ViewState view;
    VectorXd field;
    MatrixXd colors;
    Texture texture;
    switch (content) {
        case ImageContent::MembraneColors: {
            // The seed's -membraneColor: fixed vertices red, interpolated ones yellow; the fixed
            // ones also as dots, since a lone vertex colour only tints its triangle fan.
            colors.resize(n, 3);
            VertexPointSet fixed;
            fixed.color = {1.0f, 0.0f, 0.0f, 1.0f};
            fixed.size = 7.0f;
            for (int v = 0; v < n; ++v) {
                const bool is_fixed = run.point_flags[v] != 0.0;
                colors.row(v) << 1.0, is_fixed ? 0.0 : 1.0, 0.0;
                if (is_fixed)
                    fixed.vertices.push_back(v);
            }
            view.color_source = SurfaceColor::VertexColors;
            view.point_sets.push_back(std::move(fixed));
            break;
        }
        case ImageContent::Function:
        case ImageContent::Curvature: {
            field =
                content == ImageContent::Function
                    ? run.function
                    : run.time("mean curvature (image)", [&] { return mean_curvature(run.mesh); });
            // A few creases would take the whole map of the curvature: quantiles for it.
            const auto [lo, hi] = content == ImageContent::Function ? finite_range(field)
                                                                    : quantile_range(field, 0.02);
            view.color_source = SurfaceColor::ScalarField;
            view.colormap = content == ImageContent::Function && o.draw_reds
                                ? Colormap::Reds
                                : Colormap::ThreeChannel;
            view.field_min = lo;
            view.field_max = hi;
            view.show_legend = true;
            break;
        }
        case ImageContent::Texture:
            texture = load_texture(o.texture_image);
            view.color_source = SurfaceColor::Texture;
            break;
        case ImageContent::Checkerboard:
            texture = checkerboard_texture(512, 8);
            view.color_source = SurfaceColor::Texture;
            break;
        case ImageContent::Shaded:
            break;
    }

    Image image = run.time("render image", [&] {
        const auto context = create_headless_context(width, height);
        Image pixels;
        {
            // The renderer's GL objects go before the context does.
            Renderer renderer;
            renderer.set_mesh(run.mesh);
            if (field.size() > 0)
                renderer.set_scalar_field(field);
            if (colors.size() > 0)
                renderer.set_vertex_colors(colors);
            if (!texture.empty()) {
                renderer.set_uv(run.uv);
                renderer.set_texture(texture);
            }
            Camera camera;
            camera.set_viewport(width, height);
            camera.fit_to_points(run.mesh.positions());
            pixels = renderer.render_image(view, camera, width, height);
        }
        return pixels;
    });
    run.writes.emplace_back(
        o.output_image, [p = o.output_image, image = std::move(image)] { write_png(p, image); });
}

#else

void render_image_step(BatchRun& run) {
    check_image_options(run.options);
}

#endif

}  // namespace lapedit::lap
