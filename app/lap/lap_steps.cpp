#include "app/lap/lap_steps.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>

#include "engine/geometry/curvature.h"
#include "engine/geometry/distortion.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/field_io.h"
#include "engine/geometry/io.h"
#include "engine/geometry/laplacian_editing.h"
#include "engine/geometry/parameterization.h"
#include "engine/geometry/texture.h"

namespace lapedit::lap {
namespace {

[[noreturn]] void fail(const std::string& message) {
    throw InvalidInputException("lap: " + message);
}

bool ends_with_obj(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    return ext == ".obj";
}

Weights weights_of(const LapOptions& o) {
    return o.umbrella ? Weights::Uniform : Weights::Cotangent;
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
    const int v1 = o.param_edge ? o.param_edge->first : o.anchors.empty() ? 0 : o.anchors[0].vertex;
    ParameterizationResult result;
    if (o.param_method == "seed") {
        std::optional<int> v2;
        if (o.param_edge)
            v2 = o.param_edge->second;
        result = run.time("parameterize (seed square cut)",
                          [&] { return seed_parameterization(run.mesh, v1, v2); });
    } else if (o.param_method == "harmonic") {
        HarmonicOptions h;
        h.weights = weights_of(o);
        h.shape = boundary_shape_from_string(o.param_boundary);
        h.cut_center = v1;
        result = run.time("parameterize (harmonic)",
                          [&] { return harmonic_parameterization(run.mesh, h); });
    } else {
        LscmOptions l;
        l.cut_center = v1;
        result =
            run.time("parameterize (lscm)", [&] { return lscm_parameterization(run.mesh, l); });
    }
    const DistortionReport report = parameterization_distortion(run.mesh, result);
    run.out << "lap: parameterization (" << to_string(result.method) << "): " << report.flipped
            << " flipped of " << report.num_faces << " triangles, angle distortion median "
            << report.angle.median << " max " << report.angle.max << "\n";
    run.uv = result.uv;
    const std::string path = o.parameterize;
    run.writes.emplace_back(path, [path, uv = result.uv] { write_uv(path, uv); });
}

void deform(BatchRun& run) {
    const LapOptions& o = run.options;
    EditingOptions options;
    options.weights.weights = weights_of(o);
    options.anchor_weight = o.anchor_weight;
    const std::vector<int> ids = anchor_ids(o);
    const MatrixXd T = anchor_targets(o);
    MatrixXd X;
    if (o.hard) {
        HardEditingData data;
        run.time("build and factorization",
                 [&] { hard_editing_precompute(run.mesh, ids, options, data); });
        X = run.time("solve", [&] { return hard_editing_solve(data, T); });
    } else {
        LeastSquaresEditingData data;
        run.time("build and factorization",
                 [&] { least_squares_editing_precompute(run.mesh, ids, options, data); });
        X = run.time("solve", [&] { return least_squares_editing_solve(data, T); });
        if (!o.dump_matrices.empty()) {
            // The seed's Matlab dump: L, AᵀA, δ and the solution, in Matrix Market format.
            const std::string dir = o.dump_matrices;
            SparseMatrix AtA = data.L.transpose() * data.L;
            for (const int a : ids)
                AtA.coeffRef(a, a) += o.anchor_weight * o.anchor_weight;
            const MatrixXd delta = data.L * run.mesh.positions();
            run.writes.emplace_back(dir, [dir, L = data.L, AtA, delta, X] {
                std::filesystem::create_directories(dir);
                write_matrix_market(dir + "/L.mtx", L);
                write_matrix_market(dir + "/AtA.mtx", AtA);
                write_matrix_market(dir + "/delta.mtx", delta);
                write_matrix_market(dir + "/solution.mtx", X);
            });
        }
    }
    run.mesh.set_positions(X);
}

void curvature(BatchRun& run) {
    const LapOptions& o = run.options;
    if (!o.curvature.empty()) {
        const VectorXd H = run.time("mean curvature", [&] { return mean_curvature(run.mesh); });
        run.writes.emplace_back(o.curvature, [p = o.curvature, H] { write_vertex_function(p, H); });
    }
    if (!o.curvature_naive.empty()) {
        const VectorXd H =
            run.time("naive curvature", [&] { return naive_mean_curvature(run.mesh); });
        run.writes.emplace_back(o.curvature_naive,
                                [p = o.curvature_naive, H] { write_vertex_function(p, H); });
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

void check_option_combinations(const LapOptions& o) {
    const std::pair<bool, const char*> pending[] = {
        {!o.input_function.empty(), "-input_function"},
        {!o.output_function.empty(), "-output_function"},
        {!o.output_image.empty(), "-output_image"},
        {o.empty_value.has_value(), "-empty_value"},
        {o.membrane, "-membrane"},
        {o.no_interp, "-noInterp"},
        {o.draw_reds, "-drawReds"},
        {!o.spectral.empty(), "-spectral"},
        {o.roi.has_value(), "-roi"},
        {o.eigs.has_value(), "-eigs"},
        {o.mass, "-mass"},
        {o.spectral_filter_k.has_value(), "-spectral_filter"},
        {o.method != "laplacian", "-method"},
    };
    for (const auto& [given, flag] : pending) {
        if (given)
            fail(std::string(flag) + " is recognised but not implemented yet");
    }
    if (!o.dump_matrices.empty() && (o.anchors.empty() || o.hard)) {
        fail(
            "-dump_matrices writes the least-squares deformation's matrices: give -anchor "
            "(without -hard)");
    }
    if (o.param_edge && o.parameterize.empty())
        fail("-param_edge needs -parameterize file");
    if (o.param_edge && o.param_method != "seed")
        fail("-param_edge is for -param_method seed");
    const bool writes_something = !o.output_mesh.empty() || !o.parameterize.empty() ||
                                  !o.curvature.empty() || !o.curvature_naive.empty() ||
                                  !o.dump_matrices.empty() || !o.output_image.empty();
    if (o.batch && !writes_something) {
        fail("-batch has nothing to write: give -output_mesh, -parameterize, -curvature, ...");
    }
}

void run_steps(BatchRun& run) {
    const LapOptions& o = run.options;
    if (!o.parameterize.empty()) {
        parameterize(run);
    } else if (!o.anchors.empty()) {
        deform(run);
    }
    if (!o.texture_image.empty())
        texture_mapping(run);
    curvature(run);
    if (!o.output_mesh.empty()) {
        const bool with_uv = run.uv.size() > 0 && ends_with_obj(o.output_mesh);
        run.writes.emplace_back(o.output_mesh, [&run, with_uv] {
            write_mesh(run.mesh, run.options.output_mesh, with_uv ? &run.uv : nullptr);
        });
    }
}

}  // namespace lapedit::lap
