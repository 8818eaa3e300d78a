// Every method on a quad mesh through the polygon operators, against the same edit on its fan
// triangulation (the triangle mesh with the same vertices and the quads' fan triangles: a
// different discretization, so close but not equal; the measured differences are printed).

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/deform/roi_editing.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/operators/interpolation.h"
#include "engine/geometry/operators/spectral.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit {
namespace {

// The bending benchmark: a 4-long bar of 16 segments, its bottom end held, its top end moved
// sideways by 1 and down by 0.3.
struct Bend {
    Mesh quads = quad_bar(16);
    Mesh fan = bar(16);  // the quads' fan triangulation, face for face
    std::vector<int> anchors;
    MatrixXd targets;
    std::vector<int> moved;  // the top end's rows of `anchors`

    Bend() {
        const MatrixXd& V = quads.positions();
        for (int v = 0; v < V.rows(); ++v) {
            if (V(v, 2) < 1e-9 || V(v, 2) > 4 - 1e-9)
                anchors.push_back(v);
        }
        targets.resize(static_cast<Eigen::Index>(anchors.size()), 3);
        for (std::size_t i = 0; i < anchors.size(); ++i) {
            targets.row(i) = V.row(anchors[i]);
            if (V(anchors[i], 2) > 2) {
                targets(i, 0) += 1.0;
                targets(i, 2) -= 0.3;
            }
        }
    }
};

// max |a − b| over the vertices, relative to the bar's length.
double difference(const MatrixXd& a, const MatrixXd& b) {
    return (a - b).rowwise().norm().maxCoeff() / 4.0;
}

// The result moved (the edit did something) and lies within `tolerance` of the fan's.
void expect_close(const char* method, const Mesh& rest, const MatrixXd& quad, const MatrixXd& fan,
                  double tolerance) {
    const double d = difference(quad, fan);
    const double moved = difference(quad, rest.positions());
    std::printf(
        "%-16s quads vs fan triangulation: max difference %.3e of the length (the edit "
        "moved vertices by up to %.3f)\n",
        method, d, moved);
    EXPECT_GT(moved, 0.05) << method;
    EXPECT_LT(d, tolerance) << method;
    EXPECT_GT(d, 0.0) << method << ": the polygon operators should differ from the fan's";
}

TEST(PolygonMethods, least_squares_and_hard) {
    const Bend b;
    ASSERT_TRUE(b.quads.has_polygons());
    ASSERT_EQ(b.quads.faces(), b.fan.faces());
    EditingOptions o;
    expect_close("least squares", b.quads, least_squares_editing(b.quads, b.anchors, b.targets, o),
                 least_squares_editing(b.fan, b.anchors, b.targets, o), 1e-3);
    HardEditingData hq, hf;
    hard_editing_precompute(b.quads, b.anchors, o, hq);
    hard_editing_precompute(b.fan, b.anchors, o, hf);
    const MatrixXd q = hard_editing_solve(hq, b.targets);
    for (std::size_t i = 0; i < b.anchors.size(); ++i)
        EXPECT_EQ(q.row(b.anchors[i]), b.targets.row(i));
    expect_close("hard", b.quads, q, hard_editing_solve(hf, b.targets), 1e-3);
    // The fan option on the quad mesh is the triangle mesh's result, bit for bit.
    EditingOptions fan = o;
    fan.weights.polygons = PolygonOperator::Fan;
    EXPECT_EQ(least_squares_editing(b.quads, b.anchors, b.targets, fan),
              least_squares_editing(b.fan, b.anchors, b.targets, o));
}

TEST(PolygonMethods, roi_bilaplacian_and_arap_in_a_region) {
    const Bend b;
    // The region: the upper half of the bar, its top end the handles.
    std::vector<int> roi, handles;
    MatrixXd T;
    std::vector<double> rows;
    for (int v = 0; v < b.quads.num_vertices(); ++v) {
        if (b.quads.positions()(v, 2) > 2 - 1e-9)
            roi.push_back(v);
    }
    for (std::size_t i = 0; i < b.anchors.size(); ++i) {
        if (b.quads.positions()(b.anchors[i], 2) > 2) {
            handles.push_back(b.anchors[i]);
            rows.insert(rows.end(), {b.targets(i, 0), b.targets(i, 1), b.targets(i, 2)});
        }
    }
    T = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        rows.data(), static_cast<Eigen::Index>(handles.size()), 3);

    RoiEditingOptions ro;
    expect_close("ROI", b.quads, roi_editing(b.quads, roi, handles, T, ro),
                 roi_editing(b.fan, roi, handles, T, ro), 1e-3);
    expect_close("bi-Laplacian", b.quads, bilaplacian_deform(b.quads, handles, roi, T),
                 bilaplacian_deform(b.fan, handles, roi, T), 1e-3);
    ArapOptions ao;
    ao.iterations = 30;
    const ArapResult aq = arap_deform(b.quads, handles, roi, T, ao);
    const ArapResult af = arap_deform(b.fan, handles, roi, T, ao);
    expect_close("ARAP (region)", b.quads, aq.positions, af.positions, 0.02);
    // Outside the region nothing moves.
    for (int v = 0; v < b.quads.num_vertices(); ++v) {
        if (b.quads.positions()(v, 2) < 2 - 1e-6)
            EXPECT_EQ(aq.positions.row(v), b.quads.positions().row(v));
    }
}

TEST(PolygonMethods, arap_bends_the_whole_bar_keeping_its_lengths) {
    const Bend b;
    ArapOptions ao;
    ao.iterations = 50;
    const ArapResult aq = arap_deform(b.quads, b.anchors, {}, b.targets, ao);
    const ArapResult af = arap_deform(b.fan, b.anchors, {}, b.targets, ao);
    expect_close("ARAP", b.quads, aq.positions, af.positions, 0.02);
    // Its energy falls, and the polygon sides change their lengths no more than the fan's ARAP
    // changes them (the handles' move stretches the bar: some change is forced).
    ASSERT_GE(aq.energy.size(), 2u);
    EXPECT_LT(aq.energy.back(), aq.energy.front());
    const MatrixXi& E = b.quads.polygons().edges;
    const auto stretch = [&](const MatrixXd& P) {
        double worst = 0;
        for (int e = 0; e < E.rows(); ++e) {
            const double rest =
                (b.quads.positions().row(E(e, 0)) - b.quads.positions().row(E(e, 1))).norm();
            const double now = (P.row(E(e, 0)) - P.row(E(e, 1))).norm();
            worst = std::max(worst, std::abs(now / rest - 1));
        }
        return worst;
    };
    const double sq = stretch(aq.positions), sf = stretch(af.positions);
    std::printf("ARAP: polygon side lengths change by up to %.1f%% (quads), %.1f%% (fan)\n",
                100 * sq, 100 * sf);
    EXPECT_LT(sq, 1.1 * sf);
}

TEST(PolygonMethods, membrane_interpolation_curvature_spectrum_and_parameterization) {
    const Bend b;
    expect_close("membrane", b.quads, membrane(b.quads, b.anchors, b.targets),
                 membrane(b.fan, b.anchors, b.targets), 0.02);

    // Harmonic interpolation of the height known at both ends: linear along the bar either way.
    VectorXd f = VectorXd::Constant(b.quads.num_vertices(), std::nan(""));
    for (const int a : b.anchors)
        f[a] = b.quads.positions()(a, 2);
    const VectorXd fq = interpolate_function(b.quads, f), ff = interpolate_function(b.fan, f);
    const double di = (fq - ff).cwiseAbs().maxCoeff() / 4.0;
    std::printf("%-16s quads vs fan triangulation: max difference %.3e of the range\n",
                "interpolation", di);
    EXPECT_LT(di, 0.02);
    EXPECT_LT((fq - b.quads.positions().col(2)).cwiseAbs().maxCoeff(), 0.05);

    // Mean curvature of the quad sphere and its fan: 1/r both, the quads' closer.
    const Mesh sq = quad_sphere(12);
    Mesh fan_sphere(sq.positions(), sq.faces());
    const VectorXd hq = mean_curvature(sq), hf = mean_curvature(fan_sphere);
    const double eq = (hq.array() - 1).abs().maxCoeff(), ef = (hf.array() - 1).abs().maxCoeff();
    std::printf("mean curvature of the quad sphere (n=12): max error %.3e (quads), %.3e (fan)\n",
                eq, ef);
    // The fan's diagonals all run one way: its curvature is far off at some vertices.
    EXPECT_LT(eq, 0.05);
    EXPECT_LT(eq, 0.1 * ef);

    SpectralOptions so;
    so.count = 4;
    so.generalized = true;
    const VectorXd lq = laplacian_eigenpairs(sq, so).values;
    const VectorXd lf = laplacian_eigenpairs(fan_sphere, so).values;
    std::printf(
        "first eigenvalues of the quad sphere: %.4f %.4f %.4f (quads), %.4f %.4f %.4f "
        "(fan), exact 2\n",
        lq[1], lq[2], lq[3], lf[1], lf[2], lf[3]);
    for (int k = 1; k < 4; ++k) {
        EXPECT_NEAR(lq[k], 2.0, 0.05);
        EXPECT_NEAR(lf[k], 2.0, 0.1);
    }

    // The harmonic map of a planar quad grid with its boundary on the square: the grid itself
    // (linear precision), for the quads and for their fan.
    const Mesh grid = quad_grid(6, 6, 1.0, 1.0);
    const ParameterizationResult pq = harmonic_parameterization(grid);
    const ParameterizationResult pf =
        harmonic_parameterization(Mesh(grid.positions(), grid.faces()));
    const double dp = (pq.uv - pf.uv).cwiseAbs().maxCoeff();
    std::printf("%-16s quads vs fan triangulation: max uv difference %.3e\n", "parameterization",
                dp);
    EXPECT_LT(dp, 1e-9);
    EXPECT_LT((pq.uv - grid.positions().leftCols(2)).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace lapedit
