// lapedit: the editor executable. Subcommands grow with the editor (docs/cli.md); today:
// version, usage and `generate`, which writes the meshes the project ships in assets/.
#include <iostream>
#include <string>
#include <vector>

#include "app/lapedit/replay.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"
#include "engine/geometry/shapes.h"

namespace {

constexpr const char* kUsage =
    "usage: lapedit [--version | --help]\n"
    "       lapedit generate sphere|cube|torus|bar|grid OUT.{off,obj,ply} [resolution]\n"
    "       lapedit replay session.json [more.json ...] --out DIR [--force]\n"
    "\n"
    "The interactive editor arrives with the editor milestone; until then use `lap -batch`\n"
    "(lap -help lists its options).\n";

int generate(const std::vector<std::string>& args) {
    if (args.size() < 2 || args.size() > 3) {
        std::cerr << "lapedit generate: expected a shape and an output file\n" << kUsage;
        return 2;
    }
    const std::string& shape = args[0];
    const int res = args.size() == 3 ? std::stoi(args[2]) : -1;
    lapedit::Mesh mesh;
    if (shape == "sphere") {
        mesh = lapedit::icosphere(res < 0 ? 3 : res);
    } else if (shape == "cube") {
        mesh = lapedit::cube(res < 0 ? 8 : res);
    } else if (shape == "torus") {
        mesh = lapedit::torus(res < 0 ? 48 : res, res < 0 ? 24 : res / 2);
    } else if (shape == "bar") {
        mesh = lapedit::bar(res < 0 ? 24 : res);
    } else if (shape == "grid") {
        mesh = lapedit::grid(res < 0 ? 20 : res, res < 0 ? 20 : res);
    } else {
        std::cerr << "lapedit generate: unknown shape '" << shape << "'\n" << kUsage;
        return 2;
    }
    lapedit::write_mesh(mesh, args[1]);
    std::cout << "lapedit: wrote " << args[1] << " (" << mesh.num_vertices() << " vertices, "
              << mesh.num_faces() << " faces)\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    try {
        if (args.empty() || args[0] == "--help" || args[0] == "-h") {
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
