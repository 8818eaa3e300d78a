#include "app/lap/lap_batch.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "app/lap/lap_steps.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"
#include "engine/geometry/laplacian.h"

namespace lapedit::lap {

namespace {

// An output that is the input mesh would replace it: refused, so a typo cannot destroy the
// input (write elsewhere, then move the file).
void check_outputs_spare_the_input(const LapOptions& o) {
    std::error_code ec;
    for (const auto& [flag, path] :
         {std::pair<const char*, const std::string&>{"-output_mesh", o.output_mesh},
          {"-spectral_filter", o.spectral_filter_out},
          {"-curvature", o.curvature},
          {"-curvature_naive", o.curvature_naive},
          {"-output_function", o.output_function},
          {"-parameterize", o.parameterize}}) {
        if (path.empty())
            continue;
        const bool same =
            path == o.input_mesh || std::filesystem::equivalent(path, o.input_mesh, ec);
        if (same) {
            throw InvalidInputException(std::string("lap: ") + flag + " \"" + path +
                                        "\" is the input mesh: it would be replaced; write "
                                        "to another file");
        }
    }
}

}  // namespace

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
        check_outputs_spare_the_input(o);
        BatchRun run{o,
                     time,
                     out,
                     time("read mesh", [&] { return read_mesh(o.input_mesh, o.max_input_bytes); }),
                     {}};
        LapProgress progress(o.verbose, out);
        run.progress = &progress;
        if (o.verbose) {
            out << "lap: " << o.input_mesh << ": " << run.mesh.num_vertices() << " vertices, "
                << run.mesh.num_faces() << " faces, " << run.mesh.topology().num_components
                << " component(s)\n";
        }
        if (const std::string note = mollification_note(run.mesh); !note.empty())
            out << "lap: note: " << o.input_mesh << ": " << note << "\n";
        std::vector<int> ids;
        for (const auto& a : o.anchors)
            ids.push_back(a.vertex);
        check_vertex_ids(run.mesh, ids, "lap: -anchor");

        // Everything is computed first; files are written only once all steps succeeded, and
        // then all together: each is staged beside its target and they are renamed at the end,
        // so a write that fails leaves every output as it was.
        run_steps(run);
        StagedWrites staged;
        for (const auto& [path, write] : run.writes)
            time("write", write);
        staged.commit();
        if (o.verbose) {
            for (const auto& [path, write] : run.writes)
                out << "lap: wrote " << path << "\n";
        }
        return 0;
    } catch (const Exception& e) {
        err << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        err << "lap: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        // (std::filesystem errors and the like: never an abort)
        err << "lap: " << e.what() << "\n";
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
