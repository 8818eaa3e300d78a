// lapedit: the editor executable (docs/cli.md). Without a subcommand it opens the editor window
// on a mesh or a session; `replay` runs sessions headlessly; `generate` writes the meshes the
// project ships in assets/.
#include <algorithm>
#include <charconv>
#include <iostream>
#include <string>
#include <vector>

#include "app/lapedit/bench.h"
#include "app/lapedit/replay.h"
#ifdef LAPEDIT_HAVE_GUI
#include "app/lapedit/gui_main.h"
#endif
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"

namespace {

constexpr const char* kUsage =
    "usage: lapedit [mesh.{off,obj,ply,stl} | session.json [--force]] [--window-shot=PNG]\n"
    "               [--window-size=WxH] [--save-as=SESSION.json] [--dump-on-exit=DIR]\n"
    "               [--no-autosave]\n"
    "       (opens the editor; --window-shot writes the window once idle and quits;\n"
    "       --save-as is where Ctrl+S saves; --dump-on-exit writes final.off, scene.png and\n"
    "       window.png when the window closes)\n"
    "       lapedit --version | --help\n"
    "       lapedit generate sphere|cube|torus|bar|grid|bumpy OUT.{off,obj,ply} [resolution]\n"
    "       lapedit generate quad_sphere|quad_cube|quad_torus|quad_bar|quad_grid OUT [resolution]\n"
    "         (the quad variants keep their quads in OFF, OBJ and PLY)\n"
    "       lapedit replay session.json [more.json ...] --out DIR [--force]\n"
    "       lapedit bench [--quick] [--sizes 1|2|3|4] [--json[=FILE]] [--plot FILE.png]\n"
    "       (deformation timings against CGAL, Eigen and the bandwidth limit;\n"
    "       docs/performance.md)\n"
    "\n"
    "Without a file the editor opens on the bar of assets/meshes. The controls are in the\n"
    "editor's help window (H) and docs/editor.md.\n";

// The shapes `generate` writes: the resolution when none is given, the largest one taken (the
// sphere grows as 4^res), the mesh at a resolution.
struct Shape {
    const char* name;
    int default_resolution;
    int most;
    lapedit::Mesh (*make)(int resolution);
};
const Shape kShapes[] = {
    {"sphere", 3, 8, [](int r) { return lapedit::icosphere(r); }},
    {"cube", 8, 2048, [](int r) { return lapedit::cube(r); }},
    {"torus", 48, 2048, [](int r) { return lapedit::torus(r, r / 2); }},
    {"bar", 24, 2048, [](int r) { return lapedit::bar(r); }},
    {"grid", 20, 2048, [](int r) { return lapedit::grid(r, r); }},
    {"quad_sphere", 8, 2048, [](int r) { return lapedit::quad_sphere(r); }},
    {"quad_cube", 8, 2048, [](int r) { return lapedit::quad_cube(r); }},
    {"quad_torus", 48, 2048, [](int r) { return lapedit::quad_torus(r, r / 2); }},
    {"quad_bar", 24, 2048, [](int r) { return lapedit::quad_bar(r); }},
    {"quad_grid", 20, 2048, [](int r) { return lapedit::quad_grid(r, r); }},
    {"bumpy", 80, 2048, [](int r) { return lapedit::bumpy_strip(r, std::max(1, r / 4)); }},
};

int generate(const std::vector<std::string>& args) {
    if (args.size() < 2 || args.size() > 3) {
        std::cerr << "lapedit generate: expected a shape and an output file\n" << kUsage;
        return 2;
    }
    const std::string& name = args[0];
    const Shape* shape = nullptr;
    for (const Shape& s : kShapes) {
        if (name == s.name)
            shape = &s;
    }
    int res = -1;
    if (args.size() == 3) {
        // Bounded so a typo cannot ask for billions of triangles.
        const int most = shape ? shape->most : 2048;
        const char* first = args[2].data();
        const char* last = first + args[2].size();
        const auto [end, ec] = std::from_chars(first, last, res);
        if (ec != std::errc() || end != last || res < 1 || res > most) {
            std::cerr << "lapedit generate: the resolution must be an integer in [1, " << most
                      << "], got '" << args[2] << "'\n";
            return 2;
        }
    }
    if (!shape) {
        std::cerr << "lapedit generate: unknown shape '" << name << "'\n" << kUsage;
        return 2;
    }
    const lapedit::Mesh mesh = shape->make(res < 0 ? shape->default_resolution : res);
    lapedit::write_mesh(mesh, args[1]);
    std::cout << "lapedit: wrote " << args[1] << " (" << mesh.num_vertices() << " vertices, "
              << mesh.num_polygons() << " faces"
              << (mesh.has_polygons() ? ", " + std::to_string(mesh.num_faces()) + " triangles" : "")
              << ")\n";
    return 0;
}

int open_editor(const std::vector<std::string>& args) {
#ifdef LAPEDIT_HAVE_GUI
    lapedit::AppOptions options;
    for (const std::string& a : args) {
        if (a == "--force") {
            options.force = true;
        } else if (a.rfind("--window-shot=", 0) == 0) {
            options.window_shot = a.substr(14);
        } else if (a.rfind("--save-as=", 0) == 0) {
            options.save_as = a.substr(10);
        } else if (a.rfind("--dump-on-exit=", 0) == 0) {
            options.dump_on_exit = a.substr(15);
        } else if (a == "--no-autosave") {
            options.autosave = false;
        } else if (a.rfind("--window-size=", 0) == 0) {
            const std::string v = a.substr(14);
            const size_t x = v.find('x');
            try {
                options.window_width = std::stoi(v.substr(0, x));
                options.window_height = std::stoi(v.substr(x + 1));
            } catch (const std::exception&) {
                std::cerr << "lapedit: --window-size wants WxH, got '" << v << "'\n";
                return 2;
            }
            if (x == std::string::npos || options.window_width < 200 ||
                options.window_height < 150) {
                std::cerr << "lapedit: --window-size wants WxH (at least 200x150), got '" << v
                          << "'\n";
                return 2;
            }
        } else if (a.rfind("--", 0) == 0) {
            std::cerr << "lapedit: unknown option " << a << "\n" << kUsage;
            return 2;
        } else if (a.size() > 5 && a.substr(a.size() - 5) == ".json") {
            options.session_path = a;
        } else if (options.mesh_path.empty()) {
            options.mesh_path = a;
        } else {
            std::cerr << "lapedit: one mesh or session at a time\n" << kUsage;
            return 2;
        }
    }
    return lapedit::run_editor_window(std::move(options));
#else
    (void)args;
    std::cerr << "lapedit: this build has no editor window (configure with "
                 "-DLAPEDIT_BUILD_GUI=ON)\n";
    return 1;
#endif
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    try {
        if (args.empty() ||
            (args[0] != "generate" && args[0] != "replay" && args[0] != "bench" &&
             args[0].rfind("--", 0) != 0) ||
            args[0] == "--force" || args[0] == "--no-autosave" ||
            (args[0].rfind("--", 0) == 0 && args[0].find('=') != std::string::npos)) {
            return open_editor(args);
        }
        if (args[0] == "--help" || args[0] == "-h") {
            std::cout << "lapedit " << LAPEDIT_VERSION << ": interactive Laplacian mesh editor\n"
                      << kUsage;
            return 0;
        }
        if (args[0] == "--version") {
            std::cout << "lapedit " << LAPEDIT_VERSION << "\n";
            return 0;
        }
        if (args[0] == "generate")
            return generate({args.begin() + 1, args.end()});
        if (args[0] == "replay") {
            return lapedit::replay_main({args.begin() + 1, args.end()});
        }
        if (args[0] == "bench")
            return lapedit::run_bench({args.begin() + 1, args.end()});
        std::cerr << "lapedit: unknown command '" << args[0] << "'\n" << kUsage;
        return 2;
    } catch (const lapedit::Exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "lapedit: " << e.what() << "\n";
        return 1;
    }
}
