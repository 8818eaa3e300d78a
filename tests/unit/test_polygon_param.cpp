// Parameterizations of polygon meshes and their distortion per polygon: a planar quad grid's
// harmonic and LSCM maps are similarities of its positions (distortion 1 in every quad); a
// polygon's distortion is that of the affine map of its corners, one value per polygon, not per
// fan triangle; the distortion field and a chart with part of a polygon.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/operations.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/param/distortion.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit {
namespace {

// A quad grid on [0, 1]² with its interior vertices moved in the plane (quads of many shapes).
Mesh skewed_quad_grid(int n) {
    Mesh mesh = quad_grid(n, n);
    MatrixXd V = mesh.positions();
    for (int v = 0; v < V.rows(); ++v) {
        if (V(v, 0) > 1e-9 && V(v, 0) < 1 - 1e-9 && V(v, 1) > 1e-9 && V(v, 1) < 1 - 1e-9) {
            V(v, 0) += 0.3 / n * std::sin(17.0 * v);
            V(v, 1) += 0.3 / n * std::cos(11.0 * v);
        }
    }
    mesh.set_positions(V);
    return mesh;
}

// max over vertices of |uv − (s R p + t)| for the best similarity (a complex linear fit
// uv ≈ a z + b, z = x + i y), relative to the chart's size.
double similarity_residual(const MatrixXd& P, const MatrixXd& uv) {
    const int n = static_cast<int>(P.rows());
    Eigen::MatrixXd A(2 * n, 4);
    Eigen::VectorXd b(2 * n);
    for (int i = 0; i < n; ++i) {
        const double x = P(i, 0), y = P(i, 1);
        A.row(2 * i) << x, -y, 1, 0;
        A.row(2 * i + 1) << y, x, 0, 1;
        b[2 * i] = uv(i, 0);
        b[2 * i + 1] = uv(i, 1);
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
    const double size = (uv.colwise().maxCoeff() - uv.colwise().minCoeff()).norm();
    return (A * c - b).cwiseAbs().maxCoeff() / size;
}

TEST(PolygonParameterization, a_planar_quad_grid_maps_to_a_similarity_of_itself) {
    const Mesh grid = quad_grid(8, 8);
    const ParameterizationResult harmonic = harmonic_parameterization(grid);
    EXPECT_LT(similarity_residual(grid.positions(), harmonic.uv), 1e-9);
    // LSCM is conformal: a planar mesh maps by a similarity whatever its quads' shapes.
    const Mesh skewed = skewed_quad_grid(8);
    const ParameterizationResult lscm = lscm_parameterization(skewed);
    EXPECT_LT(similarity_residual(skewed.positions(), lscm.uv), 1e-9);

    for (const auto& [mesh, result] : {std::pair{&grid, &harmonic}, std::pair{&skewed, &lscm}}) {
        const DistortionReport d = parameterization_distortion(*mesh, *result);
        EXPECT_TRUE(d.per_polygon);
        EXPECT_EQ(d.num_faces, mesh->num_polygons()) << "one value per quad";
        EXPECT_EQ(d.flipped, 0);
        EXPECT_NEAR(d.angle.max, 1.0, 1e-8);
        EXPECT_NEAR(d.area_symmetric.max, 1.0, 1e-8);
    }
}

TEST(PolygonParameterization, distortion_is_per_polygon_from_the_affine_map_of_its_corners) {
    // A stretch by 2 along x: every quad's angle distortion is 2 exactly; the uv of one interior
    // vertex moved, which bends the map of its four quads only.
    const Mesh grid = skewed_quad_grid(6);
    MatrixXd uv = grid.positions().leftCols(2);
    uv.col(0) *= 2.0;
    DistortionReport d = parameterization_distortion(grid, uv);
    ASSERT_TRUE(d.per_polygon);
    ASSERT_EQ(d.num_faces, 36);
    for (int i = 0; i < d.num_faces; ++i) {
        EXPECT_NEAR(d.angle_distortion[i], 2.0, 1e-10) << "polygon " << d.face_ids[i];
        EXPECT_NEAR(d.area_distortion[i], 1.0, 1e-10);
    }
    const int moved = 3 * 7 + 3;  // an interior vertex
    uv(moved, 0) += 0.05;
    d = parameterization_distortion(grid, uv);
    int changed = 0;
    for (int i = 0; i < d.num_faces; ++i) {
        const auto corners = grid.polygons().polygon(d.face_ids[i]);
        const bool around = std::find(corners.begin(), corners.end(), moved) != corners.end();
        if (around) {
            ++changed;
            EXPECT_GT(std::abs(d.angle_distortion[i] - 2.0), 1e-3);
        } else {
            EXPECT_NEAR(d.angle_distortion[i], 2.0, 1e-10);
        }
    }
    EXPECT_EQ(changed, 4);
    // The fan triangulation counts its triangles: two per quad, each its own value.
    const Mesh fan(grid.positions(), grid.faces());
    const DistortionReport t = parameterization_distortion(fan, uv);
    EXPECT_FALSE(t.per_polygon);
    EXPECT_EQ(t.num_faces, 72);

    // The distortion field averages the polygons around each vertex.
    const VectorXd field = vertex_angle_distortion(grid, d);
    EXPECT_NEAR(field[0], d.angle_distortion[0], 1e-12) << "a grid corner is on one quad";
    FieldRequest request{.kind = FieldKind::Distortion};
    request.uv = &uv;
    request.uv_faces = &grid.faces();
    EXPECT_EQ(compute_field(grid, request).values, field);
}

TEST(PolygonParameterization, a_chart_with_part_of_a_polygon_leaves_that_polygon_out) {
    const Mesh grid = quad_grid(3, 3);
    const MatrixXd uv = grid.positions().leftCols(2);
    std::vector<int> faces;
    for (int f = 1; f < grid.num_faces(); ++f)  // polygon 0 loses one of its two triangles
        faces.push_back(f);
    const DistortionReport d = parameterization_distortion(grid, uv, faces);
    ASSERT_EQ(d.num_faces, 8);
    EXPECT_EQ(d.face_ids.front(), 1);
    EXPECT_NEAR(d.uv_area, 8.0 / 9.0, 1e-12);
    EXPECT_NEAR(d.surface_area, 8.0 / 9.0, 1e-12);
}

}  // namespace
}  // namespace lapedit
