// lap: the command line of the seed program, flag for flag (docs/cli.md). Without -batch it
// opens the editor with the options as its starting state.
#include <iostream>
#include <string>
#include <vector>

#include "app/lap/lap_batch.h"
#ifdef LAPEDIT_HAVE_GUI
#include "app/lap/lap_editor.h"
#include "app/lapedit/gui_main.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#endif

namespace {

#ifdef LAPEDIT_HAVE_GUI
int open_editor(const lapedit::lap::LapOptions& o) {
    lapedit::AppOptions options;
    try {
        options.mesh_path = o.input_mesh;
        options.settings = lapedit::lap::editor_settings(o);
        options.initial_commands =
            lapedit::lap::editor_commands(o, lapedit::read_mesh(o.input_mesh));
    } catch (const lapedit::Exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
    return lapedit::run_editor_window(std::move(options));
}
#endif

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
#ifdef LAPEDIT_HAVE_GUI
    return lapedit::lap::lap_main(args, std::cout, std::cerr, open_editor);
#else
    return lapedit::lap::lap_main(args, std::cout, std::cerr);
#endif
}
