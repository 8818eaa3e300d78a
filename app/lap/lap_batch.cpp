#include "app/lap/lap_batch.h"

#include <chrono>
#include <functional>
#include <iostream>
#include <sstream>

#include "app/lap/lap_steps.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"

namespace lapedit::lap {

int run_lap(const LapOptions& o, std::ostream& out, std::ostream& err,
            const EditorLauncher& editor) {
    try {
        if (o.help) {
            out << lap_usage();
            return 0;
        }
        if (o.input_mesh.empty()) {
            err << "lap: no input mesh (give it first, or with -input_mesh)\n" << lap_usage();
            return 2;
        }
        check_option_combinations(o);
        if (!o.batch && o.output_image.empty()) {
            if (editor)
                return editor(o);
            throw InvalidInputException(
                "lap: this build has no editor window (configure with -DLAPEDIT_BUILD_GUI=ON); "
                "add -batch");
        }
        Timer time(o.verbose, out);
        BatchRun run{o, time, out, time("read mesh", [&] { return read_mesh(o.input_mesh); }), {}};
        if (o.verbose) {
            out << "lap: " << o.input_mesh << ": " << run.mesh.num_vertices() << " vertices, "
                << run.mesh.num_faces() << " faces, " << run.mesh.topology().num_components
                << " component(s)\n";
        }
        std::vector<int> ids;
        for (const auto& a : o.anchors)
            ids.push_back(a.vertex);
        check_vertex_ids(run.mesh, ids, "lap: -anchor");

        // Everything is computed first; files are written only once all steps succeeded.
        run_steps(run);
        for (const auto& [path, write] : run.writes) {
            time("write", write);
            if (o.verbose)
                out << "lap: wrote " << path << "\n";
        }
        return 0;
    } catch (const Exception& e) {
        err << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        err << "lap: out of memory\n";
        return 1;
    }
}

int lap_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
             const EditorLauncher& editor) {
    LapOptions options;
    try {
        options = parse_lap_options(args);
    } catch (const Exception& e) {
        err << e.what() << "\n";
        return 2;
    }
    return run_lap(options, out, err, editor);
}

}  // namespace lapedit::lap
