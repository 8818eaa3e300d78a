#include "app/lapedit/bench_least_squares.h"

#include <algorithm>

#include "app/lapedit/bench_timing.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/laplacian_editing.h"

namespace lapedit {

namespace {

void measure_layout(const LeastSquaresEditingData& d, CholmodLayout layout, LayoutFigures& f) {
    const SparseMatrix& A = d.A;  // the factored matrix (no isolated vertex pins here)
    const MatrixXd B = d.Lt_delta;
    Factorization F(SolverBackend::Cholmod, layout);
    F.compute(A);
    f.analyze = F.analyze_seconds();
    f.factor = F.factor_seconds();
    f.sweep = time_best(3, [&] { F.solve(B); });
    f.backend_solve = time_best(3, [&] { F.solve(B, SolveKernel::Backend); });
}

// The fixed anchors, then every vertex in the top 4 % along the longest axis (the region,
// listed by anchor index in `region`).
std::vector<int> region_anchors(const Mesh& mesh, const Controls& c, std::vector<int>& region) {
    const MatrixXd& V = mesh.positions();
    const double lo = V.col(c.axis).minCoeff(), hi = V.col(c.axis).maxCoeff();
    std::vector<int> anchors = c.fixed;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (V(v, c.axis) > hi - 0.04 * (hi - lo) &&
            std::find(anchors.begin(), anchors.end(), v) == anchors.end()) {
            region.push_back(static_cast<int>(anchors.size()));
            anchors.push_back(v);
        }
    }
    return anchors;
}

// The region rotated about the axis through its centroid and lifted, a little more each
// frame; returns the last frame's positions.
MatrixXd drag_region(const Mesh& mesh, const Controls& c, const std::vector<int>& anchors,
                     const std::vector<int>& region, const HandleBasis& basis,
                     const BenchContext& ctx, MatrixXd& T, RegionFigures& r) {
    const MatrixXd& V = mesh.positions();
    const Eigen::RowVector3d centroid =
        rows_of(V, std::vector<int>(anchors.begin() + c.fixed.size(), anchors.end()))
            .colwise()
            .mean();
    std::vector<double> frames;
    MatrixXd X;
    for (int f = 0; f < ctx.frames; ++f) {
        Eigen::Vector3d axis = Eigen::Vector3d::Zero();
        axis[(c.axis + 1) % 3] = 1;
        const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5 * (f + 1) / ctx.frames, axis).matrix();
        for (const int j : region) {
            const Eigen::RowVector3d p = V.row(anchors[j]) - centroid;
            T.row(j) = centroid + p * R.transpose();
        }
        frames.push_back(time_once([&] {
            if (!handle_basis_frame(basis, T, X))
                throw SolverException("lapedit bench: the region's frame was refused");
        }));
    }
    r.frame = median(frames);
    return X;
}

}  // namespace

CholmodFigures measure_cholmod_layouts(const Mesh& mesh, const Controls& c) {
    LeastSquaresEditingData d;
    EditingOptions o;
    o.backend = SolverBackend::Cholmod;
    least_squares_editing_precompute(mesh, c.anchors(), o, d);
    CholmodFigures r;
    measure_layout(d, CholmodLayout::Supernodal, r.supernodal);
    measure_layout(d, CholmodLayout::Simplicial, r.simplicial);
    r.auto_supernodal = d.solver.supernodal();
    return r;
}

RegionFigures measure_region(const Mesh& mesh, const Controls& c, const BenchContext& ctx) {
    const MatrixXd& V = mesh.positions();
    std::vector<int> region;
    const std::vector<int> anchors = region_anchors(mesh, c, region);
    RegionFigures r;
    r.vertices = static_cast<int>(region.size());
    r.per_vertex_bytes = 8.0 * mesh.num_vertices() * region.size();
    LeastSquaresEditingData d;
    least_squares_editing_precompute(mesh, anchors, {}, d);
    MatrixXd P = rows_of(V, std::vector<int>(anchors.begin() + c.fixed.size(), anchors.end()));
    P.rowwise() -= P.colwise().mean().eval();
    const MatrixXd rest = rows_of(V, anchors);
    HandleBasis basis;
    r.basis = time_once([&] {
        basis_with_offset_of(d, least_squares_editing_solve, {affine_region_block(region, P)}, rest,
                             basis);
    });
    MatrixXd T = rest;
    const MatrixXd X = drag_region(mesh, c, anchors, region, basis, ctx, T, r);
    const MatrixXd direct = least_squares_editing_solve(d, T);
    r.difference = (X - direct).norm() / direct.norm();
    return r;
}

}  // namespace lapedit
