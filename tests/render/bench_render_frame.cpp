// Headless frame times (prints figures, never gates): icosphere(7), 164K vertices, at
// 1280x800 through EGL surfaceless, llvmpipe on this machine.
// Run: env -u DISPLAY build/tests/render/bench_render_frame [subdivisions] [frames]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <sys/resource.h>

#include "engine/geometry/mesh/shapes.h"
#include "engine/render/context.h"
#include "engine/render/gl.h"
#include "engine/render/normals.h"
#include "engine/render/renderer.h"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// CPU time of all threads (llvmpipe rasterizes on worker threads): a fairer figure than wall
// time on a shared, loaded machine.
double cpu_ms() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return 1e3 * (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           1e-3 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace lapedit;
    const int subdivisions = argc > 1 ? std::atoi(argv[1]) : 7;
    const int frames = argc > 2 ? std::atoi(argv[2]) : 20;
    const int w = 1280, h = 800;
    auto context = create_headless_context(w, h);
    std::printf("GL: %s\n", context->description().c_str());
    const Mesh mesh = icosphere(subdivisions);
    Renderer renderer;
    auto start = Clock::now();
    renderer.set_mesh(mesh);
    glFinish();
    std::printf("mesh: %d vertices, %d faces; set_mesh %.1f ms\n", mesh.num_vertices(),
                mesh.num_faces(), ms_since(start));
    const int samples = argc > 3 ? std::atoi(argv[3]) : 4;
    RenderTarget target(w, h, samples);
    std::printf("target: %dx%d, %d samples\n", w, h, target.samples());
    Camera camera;
    camera.set_viewport(w, h);
    camera.fit_to_points(mesh.positions());

    auto time_frames = [&](const char* what, const ViewState& view) {
        renderer.draw(view, camera, target);  // warm up
        glFinish();
        const auto t0 = Clock::now();
        const double c0 = cpu_ms();
        for (int i = 0; i < frames; ++i) {
            camera.orbit(3.0, 0.0);
            renderer.draw(view, camera, target);
            glFinish();
        }
        std::printf("%-24s %7.1f ms/frame wall, %7.1f ms/frame CPU (all threads)\n", what,
                    ms_since(t0) / frames, (cpu_ms() - c0) / frames);
    };
    ViewState view;
    time_frames("shaded", view);
    view.show_wireframe = true;
    time_frames("shaded + wireframe", view);
    view.show_wireframe = false;
    renderer.set_scalar_field(mesh.positions().col(1));
    view.color_source = SurfaceColor::ScalarField;
    view.field_min = -1.0;
    view.field_max = 1.0;
    time_frames("scalar field + legend", view);

    // A drag frame: new positions, normals, upload in place, draw.
    MatrixXd V = mesh.positions(), N;
    double normals_ms = 0.0, upload_ms = 0.0, draw_ms = 0.0;
    for (int i = 0; i < frames; ++i) {
        V.col(0) = mesh.positions().col(0) * (1.0 + 0.01 * i);
        auto t = Clock::now();
        compute_vertex_normals(V, mesh.faces(), N);
        normals_ms += ms_since(t);
        t = Clock::now();
        renderer.update_positions(V, N);
        glFinish();
        upload_ms += ms_since(t);
        t = Clock::now();
        renderer.draw(view, camera, target);
        glFinish();
        draw_ms += ms_since(t);
    }
    std::printf("drag frame: normals %.1f ms + update_positions %.1f ms + draw %.1f ms\n",
                normals_ms / frames, upload_ms / frames, draw_ms / frames);
    start = Clock::now();
    const Image image = target.read_pixels();
    std::printf("read_pixels %dx%d: %.1f ms\n", image.width, image.height, ms_since(start));
    return 0;
}
