#include "app/lapedit/bench_arap.h"

#include "app/lapedit/bench_cgal.h"
#include "app/lapedit/bench_timing.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"

namespace lapedit {

namespace {

ArapOptions arap_options(int iterations) {
    ArapOptions o;
    o.iterations = iterations;
    return o;
}

void prepare_figures(const Mesh& mesh, const std::vector<int>& anchors, int iterations,
                     const BenchContext& ctx, ArapData& data, IterativeFigures& r) {
    const double total =
        time_once([&] { arap_precompute(mesh, anchors, {}, arap_options(iterations), data); });
    factor_figures(total, data.system.solver, ctx, r);
}

// The drag frames (each includes its first local step, warm from the previous frame's
// rotations), then the global step's sweep on its own.
void frame_figures(const Mesh& mesh, const Controls& c, int iterations, ArapData& data,
                   VertexNormalsData& nd, const BenchContext& ctx, IterativeFigures& r) {
    const std::vector<int> anchors = c.anchors();
    std::vector<double> local, global, normals, frame;
    MatrixXd N;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd T = frame_targets(mesh, c, anchors, f, ctx.frames);
        ArapResult a;
        frame.push_back(time_once([&] { a = arap_solve(data, T, iterations); }));
        local.push_back(a.local_seconds[0]);
        global.push_back(a.global_seconds[0]);
        normals.push_back(normals_time(nd, a.positions, N));
    }
    r.local = median(local);
    r.global = median(global);
    r.normals = median(normals);
    r.frame = median(frame);
    const MatrixXd rhs = MatrixXd::Random(static_cast<Eigen::Index>(data.system.unknown.size()), 3);
    r.sweep = time_best(5, [&] { data.system.solver.solve(rhs); });
}

// The handle added and removed again by a correction of the global step's factor
// (arap_change_handles), against full prepares (the removal's is the 26-anchor prepare
// measured before).
void anchor_change_figures(const Mesh& mesh, const Controls& c, int iterations, ArapData& data,
                           IterativeFigures& r) {
    const std::vector<int> anchors = c.anchors();
    std::vector<int> added = anchors;
    added.push_back(c.extra);
    auto change = [&](const std::vector<int>& handles) {
        if (!arap_change_handles(mesh, data, handles))
            throw SolverException("lapedit bench: the ARAP handle change needs a precompute");
    };
    r.add = time_once([&] { change(added); });
    r.remove = time_once([&] { change(anchors); });
    r.add_full =
        time_once([&] { arap_precompute(mesh, added, {}, arap_options(iterations), data); });
    r.remove_full = r.prepare();
}

}  // namespace

IterativeFigures measure_arap(const Mesh& mesh, const Controls& c, int iterations,
                              VertexNormalsData& nd, const BenchContext& ctx) {
    IterativeFigures r;
    ArapData data;
    prepare_figures(mesh, c.anchors(), iterations, ctx, data, r);
    frame_figures(mesh, c, iterations, data, nd, ctx, r);
    anchor_change_figures(mesh, c, iterations, data, r);
    if (ctx.cgal) {
        const MatrixXd T = frame_targets(mesh, c, c.anchors(), ctx.frames - 1, ctx.frames);
        const CgalArapTimes cgal =
            cgal_arap_times(mesh, c.fixed, c.handles, T.bottomRows(c.handles.size()));
        r.cgal_preprocess = cgal.preprocess_s;
        r.cgal_deform = cgal.deform_s;
        r.cgal_assembly = cgal.assembly_s();
    }
    return r;
}

}  // namespace lapedit
