// The drag path on a polygon mesh: the handle basis of a quad grid and of its fan triangulation
// (the same vertices, so "per vertex" compares like with like). A drag frame is the dense
// product X_0 + G·C over the vertices whatever the faces are, so its time per vertex is the
// triangles'; the precompute factors the polygon Laplacian, whose pattern couples each quad's
// corners across both diagonals. The times are printed (docs/performance.md quotes them), never
// asserted (speed is the bench's job); the assertions are on what makes a frame the same work:
// the same basis size, and a frame that is the factor's own solve.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/deform/handle_basis.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/mesh/shapes.h"

namespace lapedit {
namespace {

using DragClock = std::chrono::steady_clock;

double seconds_since(DragClock::time_point t) {
    return std::chrono::duration<double>(DragClock::now() - t).count();
}

struct DragTimes {
    double precompute = 0;   // factor + basis columns, s
    double frame = 0;        // one drag frame through the basis, s (best of the runs)
    double sweep = 0;        // one frame by the factor's sweep instead, s (best of the runs)
    MatrixXd result;         // the last frame
    int columns = 0;         // the basis' columns
    double frame_error = 0;  // the last basis frame against the factor's solve of its targets
};

// The boundary held, the grid's middle vertex and a 5-vertex affine region near it dragged.
DragTimes drag(const Mesh& mesh, int n) {
    const MatrixXd& V = mesh.positions();
    std::vector<int> anchors;
    for (int v = 0; v < V.rows(); ++v) {
        const double x = V(v, 0), y = V(v, 1);
        if (x < 1e-9 || y < 1e-9 || x > 1 - 1e-9 || y > 1 - 1e-9)
            anchors.push_back(v);
    }
    const int middle = (n / 2) * (n + 1) + n / 2;
    const int handle = static_cast<int>(anchors.size());
    anchors.push_back(middle);
    std::vector<int> region;
    for (const int d : {-2, -1, 1, 2, 3}) {
        region.push_back(static_cast<int>(anchors.size()));
        anchors.push_back(middle + n / 4 * (n + 1) + d);
    }
    MatrixXd T(static_cast<Eigen::Index>(anchors.size()), 3);
    for (std::size_t i = 0; i < anchors.size(); ++i)
        T.row(i) = V.row(anchors[i]);
    MatrixXd region_rest(static_cast<Eigen::Index>(region.size()), 3);
    for (std::size_t i = 0; i < region.size(); ++i)
        region_rest.row(i) = V.row(anchors[region[i]]);

    DragTimes times;
    const auto start = DragClock::now();
    LeastSquaresEditingData data;
    least_squares_editing_precompute(mesh, anchors, EditingOptions{}, data);
    HandleBasis basis;
    const bool built = handle_basis_precompute(
        data, {single_handle_block(handle), affine_region_block(region, region_rest)}, basis);
    EXPECT_TRUE(built);
    handle_basis_set_offset(
        basis, least_squares_editing_solve(data, handle_basis_masked_targets(basis, T)), T);
    times.precompute = seconds_since(start);
    times.columns = basis.columns();

    times.frame = times.sweep = 1e9;
    Matrix34d lift = Matrix34d::Zero();
    lift.leftCols<3>().setIdentity();
    for (int run = 0; run < 5; ++run) {
        constexpr int kFrames = 40;
        auto t0 = DragClock::now();
        for (int f = 0; f < kFrames; ++f) {
            T(handle, 2) = 0.01 * f;
            lift(2, 3) = 0.005 * f;
            const std::vector<Matrix34d> maps = {Matrix34d::Zero(), lift};
            times.result = handle_basis_solve(basis, handle_basis_coefficients(basis, T, maps));
        }
        times.frame = std::min(times.frame, seconds_since(t0) / kFrames);
        t0 = DragClock::now();
        for (int f = 0; f < kFrames / 4; ++f) {
            T(handle, 2) = 0.01 * f;
            const MatrixXd X = least_squares_editing_solve(data, T);
            EXPECT_EQ(X.rows(), V.rows());
        }
        times.sweep = std::min(times.sweep, seconds_since(t0) / (kFrames / 4));
    }
    // The last basis frame's targets (the handle's and the region's, as the maps put them).
    const std::vector<Matrix34d> maps = {Matrix34d::Zero(), lift};
    T(handle, 2) = 0.01 * 39;
    times.result = handle_basis_solve(basis, handle_basis_coefficients(basis, T, maps));
    for (std::size_t i = 0; i < region.size(); ++i)
        T.row(region[i]) =
            (lift.leftCols<3>() * region_rest.row(i).transpose() + lift.col(3)).transpose();
    times.frame_error = (times.result - least_squares_editing_solve(data, T)).cwiseAbs().maxCoeff();
    return times;
}

TEST(PolygonDrag, a_drag_frame_costs_the_same_per_vertex_on_quads_as_on_triangles) {
    const int n = 100;  // 10 201 vertices
    const Mesh quads = quad_grid(n, n), triangles = grid(n, n);
    ASSERT_TRUE(quads.has_polygons());
    ASSERT_EQ(quads.positions(), triangles.positions());
    const DragTimes q = drag(quads, n), t = drag(triangles, n);
    const double per_vertex = 1e9 / quads.num_vertices();
    std::printf(
        "drag on a %d-vertex grid, quads / triangles: frame %.1f / %.1f ns per vertex (ratio "
        "%.2f), sweep %.1f / %.1f ns per vertex (ratio %.2f), precompute %.1f / %.1f ms "
        "(ratio %.2f)\n",
        quads.num_vertices(), q.frame * per_vertex, t.frame * per_vertex, q.frame / t.frame,
        q.sweep * per_vertex, t.sweep * per_vertex, q.sweep / t.sweep, 1e3 * q.precompute,
        1e3 * t.precompute, q.precompute / t.precompute);
    // The same product of the same size, and each frame is its factor's solve.
    EXPECT_EQ(q.columns, t.columns);
    EXPECT_LT(q.frame_error, 1e-9);
    EXPECT_LT(t.frame_error, 1e-9);
    // The two discretizations drag the grid alike (a different operator: close, not equal).
    EXPECT_LT((q.result - t.result).cwiseAbs().maxCoeff(), 0.05);
    EXPECT_GT((q.result - quads.positions()).cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace lapedit
