#include "app/lapedit/bench_session.h"

#include "app/lapedit/bench_machine.h"
#include "app/lapedit/bench_timing.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/laplacian_editing.h"

namespace lapedit {

NormalsFigures measure_normals(const Mesh& mesh, VertexNormalsData& nd) {
    NormalsFigures r;
    r.precompute = time_once([&] { vertex_normals_precompute(mesh, nd); });
    MatrixXd X = mesh.positions(), N;
    X.col(0) += 1e-3 * X.col(1);
    auto med = [&](auto&& f) {
        std::vector<double> t;
        for (int k = 0; k < 11; ++k)
            t.push_back(time_once(f));
        return median(t);
    };
    r.serial = med([&] { N = vertex_normals(mesh, X); });
    r.gather1 = med([&] { N = vertex_normals(nd, X, 1); });
    r.gather2 = med([&] { N = vertex_normals(nd, X, 2); });
    return r;
}

double session_peak_gb(const Mesh& mesh, const Controls& c, VertexNormalsData& nd,
                       const BenchContext& ctx) {
    reset_peak_memory();
    const std::vector<int> anchors = c.anchors();
    LeastSquaresEditingData ls;
    least_squares_editing_precompute(mesh, anchors, {}, ls);
    HandleBasis basis;
    basis_with_offset_of(ls, least_squares_editing_solve, handle_blocks(c),
                         rows_of(mesh.positions(), anchors), basis);
    MatrixXd N;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd X = basis_frame(basis, frame_targets(mesh, c, anchors, f, ctx.frames));
        normals_time(nd, X, N);
    }
    ArapOptions o;
    o.iterations = 1;
    ArapData arap;
    arap_precompute(mesh, anchors, {}, o, arap);
    for (int f = 0; f < ctx.frames; ++f) {
        const ArapResult a = arap_solve(arap, frame_targets(mesh, c, anchors, f, ctx.frames), 1);
        normals_time(nd, a.positions, N);
    }
    return static_cast<double>(peak_memory_bytes()) / 1e9;
}

}  // namespace lapedit
