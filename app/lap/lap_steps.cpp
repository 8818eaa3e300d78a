#include "app/lap/lap_steps.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iomanip>

#include "app/lap/lap_editor.h"
#include "app/lap/lap_render.h"
#include "engine/edit/editing_methods.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/deform/roi_editing.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/operators/interpolation.h"
#include "engine/geometry/operators/spectral.h"
#include "engine/geometry/param/distortion.h"
#include "engine/geometry/param/parameterization.h"
#include "engine/geometry/param/texture.h"

namespace lapedit::lap {
namespace {

bool ends_with_obj(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".obj";
}

Weights weights_of(const LapOptions& o) {
    return o.deform.weights;
}

std::vector<int> anchor_ids(const LapOptions& o) {
    std::vector<int> ids;
    for (const auto& a : o.anchors)
        ids.push_back(a.vertex);
    return ids;
}

MatrixXd anchor_targets(const LapOptions& o) {
    MatrixXd T(o.anchors.size(), 3);
    for (size_t i = 0; i < o.anchors.size(); ++i) {
        T.row(i) << o.anchors[i].x, o.anchors[i].y, o.anchors[i].z;
    }
    return T;
}

// ---- steps ---------------------------------------------------------------------------------

void parameterize(BatchRun& run) {
    const LapOptions& o = run.options;
    const ParameterizeRequest request = parameterize_request(o);
    const std::string what = std::string("parameterize (") + to_string(request.method) + ")";
    const ParameterizationResult result =
        run.time(what.c_str(), [&] { return run_parameterization(run.mesh, request); });
    const DistortionReport report = parameterization_distortion(run.mesh, result);
    run.out << "lap: parameterization (" << to_string(result.method) << "): " << report.flipped
            << " flipped of " << report.num_faces
            << (report.per_polygon ? " polygons" : " triangles") << ", angle distortion median "
            << report.angle.median << " max " << report.angle.max << "\n";
    run.uv = result.uv;
    if (!o.distortion.empty()) {
        FieldRequest field{.kind = FieldKind::Distortion};
        field.uv = &result.uv;
        field.uv_faces = &result.faces;
        const VectorXd d = compute_field(run.mesh, field).values;
        run.writes.emplace_back(o.distortion,
                                [p = o.distortion, d] { write_vertex_function(p, d, false); });
    }
    const std::string path = o.parameterize;
    run.writes.emplace_back(path, [path, uv = result.uv] { write_uv(path, uv); });
}

// Every editing method through its one definition (engine/edit/editing_methods.h), as the
// editor's SolveService runs it: the same settings, anchors and ROI give the same bits.
void deform(BatchRun& run) {
    const LapOptions& o = run.options;
    std::vector<int> roi;
    if (o.roi) {
        roi = run.time("region of interest",
                       [&] { return vertices_within(run.mesh, o.roi->first, o.roi->second); });
        if (o.verbose)
            run.out << "lap: region of interest: " << roi.size() << " vertices\n";
    }
    const DeformSettings settings = editor_settings(o);
    const StructureKey key = make_structure_key(settings, anchor_ids(o), roi);
    const MatrixXd T = anchor_targets(o);
    if (o.verbose)
        run.out << "lap: method " << to_string(key.method) << "\n";
    // A factorization cannot report from inside CHOLMOD: its start is said before it, and its
    // elapsed time while it runs.
    report_progress(run.progress, "build and factorization", -1);
    std::unique_ptr<PreparedSolver> solver = run.time("build and factorization", [&] {
        const LapHeartbeat beat(run.progress, "build and factorization");
        return prepare_editing(run.mesh, key);
    });
    const MatrixXd& rest = run.mesh.positions();
    SolveValues values = make_solve_values(settings);
    values.progress = run.progress;
    const MatrixXd X = run.time("solve", [&] { return solver->solve(T, &rest, values); });
    if (o.verbose && !solver->last_energies().empty()) {
        // One energy per iteration run (fewer than -iterations once -tolerance is met).
        const std::vector<double> energies = solver->last_energies();
        run.out << "lap: ARAP energy";
        for (size_t i = 0; i < energies.size(); ++i)
            run.out << (i ? " -> " : " ") << energies[i];
        run.out << "\n";
    }
    if (!o.dump_matrices.empty()) {
        // The first write-up's Matlab dump: L, AᵀA, δ and the solution, in Matrix Market format
        // (least squares only, check_option_combinations).
        const std::string dir = o.dump_matrices;
        const SparseMatrix L =
            normalized_laplacian(run.mesh, {key.weights, false, 0.0, key.polygons});
        SparseMatrix AtA = L.transpose() * L;
        for (const int a : key.anchors)
            AtA.coeffRef(a, a) += key.anchor_weight * key.anchor_weight;
        const MatrixXd delta = L * run.mesh.positions();
        run.writes.emplace_back(dir, [dir, L, AtA, delta, X] {
            make_output_folder(dir, "-dump_matrices");
            write_matrix_market(dir + "/L.mtx", L);
            write_matrix_market(dir + "/AtA.mtx", AtA);
            write_matrix_market(dir + "/delta.mtx", delta);
            write_matrix_market(dir + "/solution.mtx", X);
        });
    }
    run.mesh.set_positions(X);
}

void membrane_step(BatchRun& run) {
    const LapOptions& o = run.options;
    const MembraneRequest request = membrane_request(o);
    const MembraneResult result =
        run.time("membrane", [&] { return run_membrane(run.mesh, request); });
    run.mesh.set_positions(result.positions);
    run.point_flags = VectorXd::Zero(run.mesh.num_vertices());
    for (const int v : result.fixed)
        run.point_flags[v] = 1.0;
    if (o.verbose)
        run.out << "lap: membrane over " << result.fixed.size() << " fixed vertices\n";
    if (!o.output_function.empty()) {
        // The membrane's function: 1 at the fixed vertices, 0 where interpolated.
        run.writes.emplace_back(o.output_function, [p = o.output_function, f = run.point_flags] {
            write_vertex_function(p, f);
        });
    }
}

void interpolation_step(BatchRun& run) {
    const LapOptions& o = run.options;
    const VectorXd raw =
        read_vertex_function(o.input_function, run.mesh.num_vertices(), o.empty_value);
    WeightOptions weights;
    weights.weights = weights_of(o);
    run.function = o.no_interp ? raw : run.time("interpolate function", [&] {
        return interpolate_function(run.mesh, raw, weights);
    });
    if (!o.output_function.empty()) {
        // Without interpolation the unknown values stay unknown (written as nan).
        run.writes.emplace_back(o.output_function,
                                [p = o.output_function, f = run.function, raw = o.no_interp] {
                                    write_vertex_function(p, f, raw);
                                });
    }
}

// -eigs when it is not given: the seed's 100, or every pair of a mesh with fewer vertices.
constexpr int kDefaultEigs = 100;

SpectralOptions spectral_options(const LapOptions& o, int num_vertices) {
    SpectralOptions s;
    s.count = o.eigs.value_or(std::min(kDefaultEigs, num_vertices));
    s.weights.weights = weights_of(o);
    s.generalized = o.mass;
    if (o.max_spectral_mb)
        s.budget.max_bytes = std::int64_t{*o.max_spectral_mb} << 20;
    if (o.max_spectral_minutes)
        s.budget.max_seconds = 60.0 * *o.max_spectral_minutes;
    return s;
}

void spectral(BatchRun& run) {
    const LapOptions& o = run.options;
    SpectralOptions options = spectral_options(o, run.mesh.num_vertices());
    options.progress = run.progress;
    if (options.count > run.mesh.num_vertices()) {
        fail("-eigs " + std::to_string(options.count) + " is more than the mesh's " +
             std::to_string(run.mesh.num_vertices()) + " vertices (use -eigs all)");
    }
    if (!o.spectral.empty()) {
        auto result = std::make_shared<SpectralResult>(
            run.time("eigenpairs", [&] { return laplacian_eigenpairs(run.mesh, options); }));
        if (o.verbose) {
            run.out << "lap: " << result->values.size() << " eigenpairs ("
                    << to_string(result->method) << "), lambda in [" << result->values.minCoeff()
                    << ", " << result->values.maxCoeff() << "]\n";
        }
        run.writes.emplace_back(o.spectral + "values.txt / vectors.txt",
                                [name = o.spectral, result] { write_spectrum(name, *result); });
    }
    if (o.spectral_filter_k) {
        const int K = *o.spectral_filter_k;
        if (K > run.mesh.num_vertices())
            fail("-spectral_filter: K is more than #V");
        // (It computes K pairs: -eigs is -spectral's alone.)
        const MatrixXd X = run.time("spectral filter",
                                    [&] { return spectral_reconstruction(run.mesh, K, options); });
        Mesh filtered = run.mesh;
        filtered.set_positions(X);
        run.writes.emplace_back(o.spectral_filter_out,
                                [p = o.spectral_filter_out, filtered] { write_mesh(filtered, p); });
    }
}

void curvature(BatchRun& run) {
    const LapOptions& o = run.options;
    if (!o.curvature.empty()) {
        const VectorXd H = run.time("mean curvature", [&] {
            return compute_field(run.mesh, {.kind = FieldKind::MeanCurvature}).values;
        });
        run.writes.emplace_back(o.curvature,
                                [p = o.curvature, H] { write_vertex_function(p, H, false); });
    }
    if (!o.curvature_naive.empty()) {
        const VectorXd H = run.time("naive curvature", [&] {
            return compute_field(run.mesh, {.kind = FieldKind::NaiveCurvature}).values;
        });
        run.writes.emplace_back(o.curvature_naive,
                                [p = o.curvature_naive, H] { write_vertex_function(p, H, false); });
    }
}

void texture_mapping(BatchRun& run) {
    const LapOptions& o = run.options;
    const Texture texture = load_texture(o.texture_image);
    const MatrixXd uv = read_uv(o.texture_coords, run.mesh.num_vertices());
    validate_texture_coordinates(uv, run.mesh.num_vertices(), o.texture_coords);
    if (o.verbose) {
        run.out << "lap: texture " << o.texture_image << " " << texture.width << "x"
                << texture.height << ", " << uv.rows() << " texture coordinates\n";
    }
    if (run.uv.size() == 0)
        run.uv = uv;
}

}  // namespace

LapHeartbeat::LapHeartbeat(Progress* progress, std::string stage)
    : progress_(progress), stage_(std::move(stage)) {
    if (!progress_)
        return;
    thread_ = std::thread([this] {
        std::unique_lock lock(mutex_);
        // Four times a second; LapProgress prints one line a second of them.
        while (!wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return done_; }))
            progress_->report(stage_, -1, {});
    });
}

LapHeartbeat::~LapHeartbeat() {
    {
        std::lock_guard lock(mutex_);
        done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable())
        thread_.join();
}

void LapProgress::report(std::string_view stage, double fraction, std::string_view detail) {
    if (!verbose_ || fraction >= 1.0)
        return;  // the step's Timer line says when it is done
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    const bool new_stage = stage != stage_;
    if (new_stage) {
        stage_ = stage;
        stage_start_ = now;
    } else if (now - printed_ < std::chrono::seconds(1)) {
        return;
    }
    printed_ = now;
    const double seconds = std::chrono::duration<double>(now - stage_start_).count();
    out_ << "lap: " << stage;
    if (!detail.empty())
        out_ << ": " << detail;
    if (new_stage && detail.empty()) {
        out_ << "...";
    } else {
        char elapsed[32];  // (no stream manipulators: the Timer's lines keep their format)
        std::snprintf(elapsed, sizeof elapsed, ", %.1f s", seconds);
        out_ << elapsed;
    }
    out_ << std::endl;  // flushed: the person is watching a long step
}

MembraneRequest membrane_request(const LapOptions& o) {
    MembraneRequest r;
    r.weights = weights_of(o);
    if (o.roi) {
        r.region = *o.roi;
    } else if (!o.anchors.empty()) {
        r.anchors = anchor_ids(o);
        r.targets = anchor_targets(o);
    }
    r.random_seed = o.random_seed;
    return r;
}

ParameterizeRequest parameterize_request(const LapOptions& o) {
    ParameterizeRequest r;
    r.method = o.param_method;
    r.weights = weights_of(o);
    r.vertex = o.param_edge ? o.param_edge->first : o.anchors.empty() ? 0 : o.anchors[0].vertex;
    if (o.param_edge)
        r.second = o.param_edge->second;
    r.boundary = o.param_boundary;
    return r;
}

namespace {

bool given(const LapOptions& o, const char* flag) {
    return o.given.count(flag) > 0;
}

// The words that select `method` on the command line.
std::string method_flags(EditingMethod method) {
    switch (method) {
        case EditingMethod::LeastSquares:
            return "-method laplacian";
        case EditingMethod::Hard:
            return "-method laplacian -hard";
        case EditingMethod::Roi:
            return "-method laplacian -roi";
        case EditingMethod::Bilaplacian:
            return "-method bilaplacian";
        case EditingMethod::Arap:
            return "-method arap";
    }
    return to_string(method);
}

// A deformation option the resolved method does not read (editing_methods' table) does nothing.
void check_method_reads(const LapOptions& o, const char* flag, DeformOptionId option) {
    if (!given(o, flag))
        return;
    const EditingMethod method = resolve_editing_method(editor_settings(o), o.roi.has_value());
    if (editing_method(method).option(option))
        return;
    std::string readers;
    for (const EditingMethodDef& def : editing_methods()) {
        if (def.option(option))
            readers += (readers.empty() ? "" : " or ") + method_flags(def.method);
    }
    fail(std::string(flag) + " needs " + readers + ": " + method_flags(method) +
         " does not read it");
}

// Every flag of an option that some method reads (the others, -method and -hard, choose it).
void check_methods_read(const LapOptions& o) {
    for (const DeformOption& row : deform_options()) {
        const bool method_option =
            std::any_of(editing_methods().begin(), editing_methods().end(),
                        [&](const EditingMethodDef& def) { return def.option(row.id); });
        for (const LapFlag& lap : row.lap) {
            if (method_option)
                check_method_reads(o, lap.flag, row.id);
        }
    }
}

// What `lap` runs without a display (lap_batch): one of membrane, interpolation,
// parameterization or deformation, in this order of precedence (run_steps).
const char* batch_step(const LapOptions& o) {
    if (o.membrane)
        return "-membrane";
    if (!o.input_function.empty())
        return "-input_function";
    if (!o.parameterize.empty())
        return "-parameterize";
    if (!o.anchors.empty())
        return "deformation";
    return nullptr;
}

// Without a display, the flags of a step that does not run do nothing. (In the editor they are
// the settings of the edits that follow, so only the batch refuses them.)
void check_batch_combinations(const LapOptions& o) {
    const char* step = batch_step(o);
    const bool deforms = step && std::string(step) == "deformation";
    if (!deforms) {
        const std::string why =
            step ? std::string("it does nothing with ") + step : std::string("none is asked for");
        for (const char* flag : {"-method", "-hard", "-anchor_weight", "-iterations", "-tolerance",
                                 "-roi_handle_boundary", "-dump_matrices"}) {
            if (given(o, flag)) {
                fail(std::string(flag) +
                     " is an option of the deformation (-anchor, without -membrane, "
                     "-input_function or -parameterize): " +
                     why);
            }
        }
        if (o.roi && !o.membrane)
            fail(std::string("-roi is the region of the deformation or of -membrane: ") + why);
    }
    if (!o.anchors.empty() && !o.input_function.empty()) {
        fail(
            "-anchor does nothing with -input_function without a display: the function is "
            "interpolated on the mesh as read (anchors go with a deformation, -membrane or "
            "-parameterize)");
    }
    if (!o.input_function.empty() && o.output_function.empty() && o.output_image.empty())
        fail("-input_function needs -output_function or -output_image to show the result");
    if (o.draw_reds && (o.output_image.empty() || o.input_function.empty()))
        fail("-drawReds colours the -input_function of -output_image: give both");
    if (!o.texture_image.empty() && o.output_image.empty() &&
        (o.output_mesh.empty() || !ends_with_obj(o.output_mesh) || !o.parameterize.empty())) {
        fail(
            "-textureMapping needs -output_image (or an .obj -output_mesh, which carries its "
            "uvs when there is no -parameterize)");
    }
}

// Without -batch or -output_image `lap` opens the editor with the options as its starting state
// (lap_editor.h): flags the editor does not take do nothing there.
void check_editor_combinations(const LapOptions& o) {
    for (const auto& [flag, set] :
         {std::pair<const char*, bool>{"-output_mesh", !o.output_mesh.empty()},
          {"-output_function", !o.output_function.empty()},
          {"-distortion", !o.distortion.empty()},
          {"-spectral", !o.spectral.empty()},
          {"-spectral_filter", o.spectral_filter_k.has_value()},
          {"-dump_matrices", !o.dump_matrices.empty()}}) {
        if (set) {
            fail(std::string(flag) +
                 " writes its file with -batch (or -output_image) only: without them lap opens "
                 "the editor, which does not write it");
        }
    }
    if (!o.texture_image.empty())
        fail("-textureMapping needs -output_image (the editor does not take it from lap)");
    if (o.draw_reds && o.input_function.empty() && o.curvature.empty() &&
        o.curvature_naive.empty()) {
        fail("-drawReds colours -input_function or -curvature: give one of them");
    }
}

}  // namespace

void check_option_combinations(const LapOptions& o) {
    if (!o.dump_matrices.empty() && (o.anchors.empty() || o.deform.hard || o.roi ||
                                     o.deform.method != DeformationMethod::Laplacian)) {
        fail(
            "-dump_matrices writes the least-squares deformation's matrices: give -anchor "
            "(without -hard, -roi or another -method)");
    }
    check_image_options(o);
    if (o.image_size && o.output_image.empty())
        fail("-image_size needs -output_image");
    if (!o.distortion.empty() && o.parameterize.empty())
        fail("-distortion needs -parameterize file");
    if (o.param_edge && o.parameterize.empty())
        fail("-param_edge needs -parameterize file");
    if (o.param_edge && o.param_method != ParameterizationMethod::SquareCut)
        fail("-param_edge is for -param_method square_cut");
    if ((o.eigs || o.mass) && o.spectral.empty() && !o.spectral_filter_k) {
        fail("-eigs and -mass go with -spectral or -spectral_filter");
    }
    if (o.eigs && o.spectral.empty())
        fail("-eigs needs -spectral (-spectral_filter K computes its K pairs)");
    if ((o.max_spectral_mb || o.max_spectral_minutes) && o.spectral.empty() &&
        !o.spectral_filter_k) {
        fail("-max_spectral_mb and -max_spectral_minutes go with -spectral or -spectral_filter");
    }
    if (o.membrane && !o.input_function.empty()) {
        fail("-membrane and -input_function exclude each other");
    }
    if (o.membrane && !o.parameterize.empty()) {
        fail("-membrane and -parameterize exclude each other");
    }
    if (!o.input_function.empty() && !o.parameterize.empty()) {
        fail("-input_function and -parameterize exclude each other");
    }
    if (!o.output_function.empty() && !o.membrane && o.input_function.empty()) {
        fail("-output_function writes the function of -input_function or -membrane");
    }
    if (o.empty_value && o.input_function.empty()) {
        fail("-empty_value needs -input_function");
    }
    if (o.no_interp && o.input_function.empty()) {
        fail("-noInterp needs -input_function");
    }
    if (o.roi && !o.membrane && o.anchors.empty()) {
        fail("-roi needs a handle: give -anchor (or -membrane for the region's membrane)");
    }
    if (o.deform.handle_as_boundary && !o.roi) {
        fail("-roi_handle_boundary needs -roi");
    }
    if (given(o, "-umbrella") && given(o, "-cotangent"))
        fail("-umbrella and -cotangent exclude each other");
    if (given(o, "-seed") && (!o.membrane || !o.anchors.empty() || o.roi)) {
        fail(
            "-seed picks the fixed vertices of -membrane without -anchor or -roi: it needs "
            "-membrane alone");
    }
    if (given(o, "-param_method") && o.parameterize.empty())
        fail("-param_method needs -parameterize file");
    if (given(o, "-param_boundary") && o.parameterize.empty())
        fail("-param_boundary needs -parameterize file");
    if (given(o, "-param_boundary") && o.param_method != ParameterizationMethod::Harmonic) {
        fail("-param_boundary is the harmonic map's: it needs -param_method harmonic (" +
             std::string(to_string(o.param_method)) + " does not read it)");
    }
    if (given(o, "-hard")) {
        DeformSettings soft = editor_settings(o);
        soft.hard = false;
        const EditingMethod method = resolve_editing_method(editor_settings(o), o.roi.has_value());
        if (method == resolve_editing_method(soft, o.roi.has_value())) {
            fail("-hard needs -method laplacian without -roi: " + method_flags(method) +
                 " does not read it");
        }
    }
    check_methods_read(o);
    if (o.batch || !o.output_image.empty())
        check_batch_combinations(o);
    else
        check_editor_combinations(o);
    const bool writes_something = !o.output_mesh.empty() || !o.parameterize.empty() ||
                                  !o.curvature.empty() || !o.distortion.empty() ||
                                  !o.curvature_naive.empty() || !o.dump_matrices.empty() ||
                                  !o.output_image.empty() || !o.output_function.empty() ||
                                  !o.spectral.empty() || o.spectral_filter_k.has_value();
    if (o.batch && !writes_something) {
        fail("-batch has nothing to write: give -output_mesh, -parameterize, -curvature, ...");
    }
}

void run_steps(BatchRun& run) {
    const LapOptions& o = run.options;
    if (o.membrane) {
        membrane_step(run);
    } else if (!o.input_function.empty()) {
        interpolation_step(run);
    } else if (!o.parameterize.empty()) {
        parameterize(run);
    } else if (!o.anchors.empty()) {
        deform(run);
    }
    if (!o.texture_image.empty())
        texture_mapping(run);
    curvature(run);
    if (!o.spectral.empty() || o.spectral_filter_k)
        spectral(run);
    if (!o.output_mesh.empty()) {
        const bool with_uv = run.uv.size() > 0 && ends_with_obj(o.output_mesh);
        if (const std::string note = write_mesh_note(run.mesh, o.output_mesh); !note.empty())
            run.out << "lap: note: " << note << "\n";
        run.writes.emplace_back(o.output_mesh, [&run, with_uv] {
            write_mesh(run.mesh, run.options.output_mesh, with_uv ? &run.uv : nullptr);
        });
    }
    if (!o.output_image.empty())
        render_image_step(run);
}

}  // namespace lapedit::lap
