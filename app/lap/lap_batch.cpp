#include "app/lap/lap_batch.h"

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "app/lap/lap_steps.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit::lap {

namespace {

// One file lap reads or writes, with the flag that names it.
struct FileArg {
    std::string flag;  // "-curvature", "-spectral", ...
    std::string what;  // for inputs: "the input mesh", ...
    std::string path;
};

// The same file for both paths: the same device and inode when it exists (so symbolic and
// hard links count), else the same normalized absolute path (an output not written yet).
std::string file_identity(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0)
        return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    const std::filesystem::path normal = std::filesystem::weakly_canonical(absolute, ec);
    return "path " + (ec ? absolute.lexically_normal() : normal).string();
}

std::vector<FileArg> input_files(const LapOptions& o) {
    std::vector<FileArg> in = {{"-input_mesh", "the input mesh", o.input_mesh},
                               {"-input_function", "the input function", o.input_function},
                               {"-textureMapping", "the texture image", o.texture_image},
                               {"-textureMapping", "the texture coordinates", o.texture_coords}};
    std::erase_if(in, [](const FileArg& f) { return f.path.empty(); });
    return in;
}

// Every file a run may write (the folder of -dump_matrices is made, its four files written).
std::vector<FileArg> output_files(const LapOptions& o) {
    std::vector<FileArg> out = {{"-output_mesh", "", o.output_mesh},
                                {"-output_function", "", o.output_function},
                                {"-output_image", "", o.output_image},
                                {"-curvature", "", o.curvature},
                                {"-curvature_naive", "", o.curvature_naive},
                                {"-parameterize", "", o.parameterize},
                                {"-distortion", "", o.distortion},
                                {"-spectral_filter", "", o.spectral_filter_out}};
    if (!o.spectral.empty()) {
        out.push_back({"-spectral", "", o.spectral + "values.txt"});
        out.push_back({"-spectral", "", o.spectral + "vectors.txt"});
    }
    if (!o.dump_matrices.empty()) {
        for (const char* name : {"L.mtx", "AtA.mtx", "delta.mtx", "solution.mtx"})
            out.push_back({"-dump_matrices", "", o.dump_matrices + "/" + name});
    }
    std::erase_if(out, [](const FileArg& f) { return f.path.empty(); });
    return out;
}

// Before anything is computed: an output that is one of the inputs would replace it, and two
// outputs to one file would lose one of them. Refused, naming both flags and the path.
void check_output_files(const LapOptions& o) {
    const std::vector<FileArg> inputs = input_files(o);
    const std::vector<FileArg> outputs = output_files(o);
    std::vector<std::string> input_ids, output_ids;
    for (const FileArg& f : inputs)
        input_ids.push_back(file_identity(f.path));
    for (const FileArg& f : outputs)
        output_ids.push_back(file_identity(f.path));
    for (size_t i = 0; i < outputs.size(); ++i) {
        for (size_t j = 0; j < inputs.size(); ++j) {
            if (output_ids[i] == input_ids[j]) {
                throw InvalidInputException("lap: " + outputs[i].flag + " \"" + outputs[i].path +
                                            "\" is " + inputs[j].what + " (" + inputs[j].flag +
                                            " \"" + inputs[j].path +
                                            "\"): it would be replaced; write to another file");
            }
        }
        for (size_t j = 0; j < i; ++j) {
            if (output_ids[i] == output_ids[j]) {
                throw InvalidInputException(
                    "lap: " + outputs[j].flag + " \"" + outputs[j].path + "\" and " +
                    outputs[i].flag + " \"" + outputs[i].path +
                    "\" are one file: one would replace the other; give each its own file");
            }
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
        check_output_files(o);
        check_option_combinations(o);
        if (!o.batch && o.output_image.empty()) {
            if (editor)
                return editor(o);
            throw InvalidInputException(
                "lap: this build has no editor window (configure with -DLAPEDIT_BUILD_GUI=ON); "
                "add -batch");
        }
        Timer time(o.verbose, out);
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
        for (const std::string& note : mesh_notes(run.mesh))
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
