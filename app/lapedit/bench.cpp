#include "app/lapedit/bench.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>

#include <nlohmann/json.hpp>

#include "app/lapedit/bench_cgal.h"
#include "app/lapedit/bench_editor_path.h"
#include "app/lapedit/bench_least_squares.h"
#include "app/lapedit/bench_machine.h"
#include "app/lapedit/bench_methods.h"
#include "app/lapedit/bench_report.h"
#include "app/lapedit/bench_session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/subdivision.h"

namespace lapedit {

namespace {

constexpr const char* kBenchUsage =
    "usage: lapedit bench [--quick] [--sizes 1|2|3|4] [--frames N] [--mesh FILE.off]\n"
    "                     [--editor-path] [--json[=FILE]] [--plot FILE.png]\n"
    "       lapedit bench --plot-from RUN.json --plot FILE.png\n"
    "  --quick      26K only, 20 frames (the ctest smoke test)\n"
    "  --sizes k    the first k of 26K, 104K, 416K, 1.66M (default 3; 4 wants about 8 GB)\n"
    "  --editor-path  only the editor-path rows (and the bandwidth), each size\n"
    "  --json       JSON on stdout instead of the table; --json=FILE writes it to FILE\n"
    "  --plot FILE  drag frame time against vertex count, log-log, as PNG: the kernels' frames,\n"
    "               the editor path's previews and ARAP's move, the limits and references dashed\n"
    "  --plot-from RUN.json  draws the plot of a run from the JSON it wrote (--json=FILE),\n"
    "               measuring nothing; a series the JSON has no figures for (an older run\n"
    "               without the editor path) is left out\n";

// The sizes: the mesh and its midpoint subdivisions.
constexpr int kMaxSizes = 4;
constexpr const char* kSizeLabels[kMaxSizes] = {"26K", "104K", "416K", "1.66M"};

// The command line.
struct BenchOptions {
    BenchContext ctx;
    int sizes = 3;
    bool editor_path_only = false;
    bool json_out = false;
    std::string json_path, plot_path;
    std::string plot_from;  // a run's JSON to draw the plot of, instead of measuring
    bool measures = false;  // an option of a measuring run was given
#ifdef LAPEDIT_BENCH_MESH
    std::string mesh_path = LAPEDIT_BENCH_MESH;
#else
    std::string mesh_path;
#endif
};

// `text` as a whole number of an option's range, or an InvalidInputException naming both.
int whole_number(const std::string& option, const std::string& text, int lo, int hi) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc() || ptr != end || value < lo || value > hi)
        throw InvalidInputException("lapedit bench: " + option + " takes a whole number from " +
                                    std::to_string(lo) + " to " + std::to_string(hi) + ", not '" +
                                    text + "'");
    return value;
}

// Reads `args` into `o`; returns -1 to run, else the exit status (after --help or an error).
int parse_options(const std::vector<std::string>& args, BenchOptions& o) {
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= args.size())
                throw InvalidInputException("lapedit bench: " + a + " needs a value");
            return args[++i];
        };
        // Every option but these two belongs to a run that measures.
        if (a != "--plot" && a != "--plot-from")
            o.measures = true;
        if (a == "--quick") {
            o.sizes = 1;
            o.ctx.frames = 20;
        } else if (a == "--sizes") {
            o.sizes = whole_number(a, value(), 1, kMaxSizes);
        } else if (a == "--frames") {
            o.ctx.frames = whole_number(a, value(), 1, 1000000);
        } else if (a == "--editor-path") {
            o.editor_path_only = true;
        } else if (a == "--mesh") {
            o.mesh_path = value();
        } else if (a == "--json") {
            o.json_out = true;
        } else if (a.rfind("--json=", 0) == 0) {
            o.json_path = a.substr(7);
        } else if (a == "--plot") {
            o.plot_path = value();
        } else if (a == "--plot-from") {
            o.plot_from = value();
        } else if (a == "--help" || a == "-h") {
            std::cout << kBenchUsage;
            return 0;
        } else {
            std::cerr << "lapedit bench: unknown option '" << a << "'\n" << kBenchUsage;
            return 2;
        }
    }
    return -1;
}

// Runs one part of a size's measurements; a part that fails (out of memory, a solver error)
// leaves its figures unmeasured and says why instead of ending the run.
template <class F>
void guarded(SizeFigures& s, const std::string& part, F&& f) {
    const size_t before = s.skipped.size();
    try {
        f();
    } catch (const std::bad_alloc&) {
        s.skipped.push_back(part + ": out of memory");
    } catch (const std::exception& e) {
        s.skipped.push_back(part + ": " + e.what());
    }
    if (s.skipped.size() > before)
        std::cerr << "lapedit bench: " << s.label << ": skipped " << s.skipped.back() << "\n";
}

// Every method of the table the controls select, in table order; a method that fails keeps
// its (unmeasured) entry.
void measure_methods(const Mesh& mesh, const Controls& c, VertexNormalsData& nd,
                     const BenchContext& ctx, SizeFigures& s) {
    for (const EditingMethodDef* def : benchmarked_methods()) {
        const std::string name = method_label(def->method);
        std::cerr << "lapedit bench: " << s.label << ": " << name << "\n";
        if (is_iterative(*def)) {
            auto& f = s.iterative.emplace_back(def->method, IterativeFigures{}).second;
            guarded(s, name, [&] { f = measure_iterative_method(*def, mesh, c, nd, ctx); });
        } else {
            auto& f = s.linear.emplace_back(def->method, LinearFigures{}).second;
            guarded(s, name, [&] { f = measure_linear_method(*def, mesh, c, nd, ctx); });
        }
    }
}

void measure_editor_paths(const Mesh& mesh, const Controls& c, SizeFigures& s) {
    for (const EditingMethodDef* def : benchmarked_methods()) {
        std::cerr << "lapedit bench: " << s.label << ": " << method_label(def->method)
                  << ", editor path\n";
        auto& f = s.editor_path.emplace_back(def->method, EditorPathFigures{}).second;
        guarded(s, method_label(def->method) + " editor path",
                [&] { f = measure_editor_path(*def, mesh, c); });
    }
}

SizeFigures measure_size(const Mesh& mesh, const std::string& label, bool largest,
                         const BenchContext& ctx, bool editor_path_only) {
    SizeFigures s;
    s.vertices = mesh.num_vertices();
    s.label = label;
    if (editor_path_only) {
        measure_editor_paths(mesh, make_controls(mesh), s);
        return s;
    }
    const Controls c = make_controls(mesh);
    VertexNormalsData nd;
    s.normals = measure_normals(mesh, nd);
    std::cerr << "lapedit bench: " << label << " (" << s.vertices << " vertices): session\n";
    guarded(s, "session peak memory",
            [&] { s.session_peak_gb = session_peak_gb(mesh, c, nd, ctx); });
    measure_methods(mesh, c, nd, ctx, s);
    std::cerr << "lapedit bench: " << label << ": CHOLMOD layouts, a region drag\n";
    guarded(s, "CHOLMOD layouts", [&] { s.cholmod = measure_cholmod_layouts(mesh, c); });
    guarded(s, "region drag", [&] { s.region = measure_region(mesh, c, ctx); });
    measure_editor_paths(mesh, c, s);
    if (largest) {
        std::cerr << "lapedit bench: " << label << ": UI frames, idle and while preparing\n";
        s.ui = ui_frame_figures(mesh, c.fixed, c.handles, 20);
        s.ui_measured = s.ui.skipped.empty();
        if (!s.ui_measured)
            s.skipped.push_back("UI frame: " + s.ui.skipped);
    }
    return s;
}

// The JSON (to a file and/or stdout), else the table, and the plot.
void write_outputs(const BenchOptions& o, const std::vector<SizeFigures>& figures) {
    const nlohmann::json j = to_json(figures, o.ctx, o.mesh_path);
    if (!o.json_path.empty()) {
        std::ofstream out(o.json_path);
        out << j.dump(2) << "\n";
        if (!out)
            throw IOException("lapedit bench: cannot write '" + o.json_path + "'");
    }
    if (o.json_out) {
        std::cout << j.dump(2) << "\n";
    } else if (o.editor_path_only) {
        std::cout << "read bandwidth (2 threads, 512 MB): " << o.ctx.bandwidth_gbs
                  << " GB/s; editor path only; times in ms\n\n| figure |";
        for (const SizeFigures& s : figures)
            std::cout << " " << s.label << " (" << s.vertices << ") |";
        std::cout << "\n|---|";
        for (size_t i = 0; i < figures.size(); ++i)
            std::cout << "---|";
        std::cout << "\n";
        print_editor_path_rows(std::cout, figures, o.ctx);
    } else {
        print_table(std::cout, figures, o.ctx);
    }
    if (!o.plot_path.empty())
        write_plot(o.plot_path, figures, o.ctx);
}

// --plot-from: the plot of a saved run. Everything is read and checked before the image is
// written, so a broken JSON leaves no file; the input is never the output.
int redraw_plot(const BenchOptions& o) {
    if (o.plot_path.empty() || o.measures) {
        std::cerr << "lapedit bench: --plot-from measures nothing: it takes --plot FILE.png and no "
                     "other option\n"
                  << kBenchUsage;
        return 2;
    }
    std::vector<SizeFigures> figures;
    BenchContext ctx;
    try {
        std::error_code ec;
        if (std::filesystem::equivalent(o.plot_from, o.plot_path, ec))
            throw InvalidInputException("lapedit bench: --plot '" + o.plot_path +
                                        "' is the run's JSON (--plot-from); name another file");
        figures = read_plot_figures(o.plot_from, ctx);
    } catch (const Exception& e) {
        std::cerr << e.what() << "\n";
        return 2;
    }
    write_plot(o.plot_path, figures, ctx);
    return 0;
}

}  // namespace

int run_bench(const std::vector<std::string>& args) {
    BenchOptions o;
    try {
        if (const int status = parse_options(args, o); status >= 0)
            return status;
    } catch (const InvalidInputException& e) {
        std::cerr << e.what() << "\n" << kBenchUsage;
        return 2;
    }
    if (!o.plot_from.empty())
        return redraw_plot(o);
    o.ctx.cgal = cgal_available();
    std::cerr << "lapedit bench: measuring the read bandwidth\n";
    o.ctx.bandwidth_gbs = measure_read_bandwidth(std::size_t(512) << 20, 2, 5);

    Mesh mesh = read_mesh(o.mesh_path);
    std::vector<SizeFigures> figures;
    for (int k = 0; k < o.sizes; ++k) {
        if (k > 0)
            mesh = midpoint_subdivision(mesh);
        figures.push_back(
            measure_size(mesh, kSizeLabels[k], k == o.sizes - 1, o.ctx, o.editor_path_only));
    }
    write_outputs(o, figures);
    return 0;
}

}  // namespace lapedit
