#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/mesh/subdivision.h"
#include "engine/geometry/operators/laplacian.h"

using namespace lapedit;

TEST(MidpointSubdivision, counts_midpoints_and_area_of_a_sphere) {
    const Mesh sphere = icosphere(2);
    const Mesh fine = midpoint_subdivision(sphere);
    const Topology& t = sphere.topology();
    EXPECT_EQ(fine.num_vertices(), sphere.num_vertices() + t.num_edges());
    EXPECT_EQ(fine.num_faces(), 4 * sphere.num_faces());
    // The original vertices first, unchanged; every new one the midpoint of its edge.
    EXPECT_EQ(fine.positions().topRows(sphere.num_vertices()), sphere.positions());
    for (int e = 0; e < t.num_edges(); ++e) {
        const Eigen::RowVector3d m =
            0.5 * (sphere.positions().row(t.edges(e, 0)) + sphere.positions().row(t.edges(e, 1)));
        ASSERT_EQ(fine.positions().row(sphere.num_vertices() + e), m) << "edge " << e;
    }
    // Flat splits: the same surface, so the same area, and still one closed manifold
    // (V − E + F = 2) with consistent orientation (every edge in two faces).
    EXPECT_NEAR(face_areas(fine).sum(), face_areas(sphere).sum(), 1e-12);
    const Topology& ft = fine.topology();
    EXPECT_EQ(fine.num_vertices() - ft.num_edges() + fine.num_faces(), 2);
    EXPECT_TRUE(ft.is_manifold());
    EXPECT_EQ(ft.num_components, 1);
}

TEST(MidpointSubdivision, rejects_a_mesh_without_faces) {
    EXPECT_THROW(midpoint_subdivision(Mesh(MatrixXd::Zero(3, 3), MatrixXi(0, 3))),
                 InvalidInputException);
}
