#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/mesh.h"
#include "engine/geometry/mesh/shapes.h"

using namespace lapedit;

namespace {

// Every directed half-edge appears once on a consistently oriented closed surface.
bool consistently_oriented_closed(const Mesh& m) {
    std::set<std::pair<int, int>> half_edges;
    for (int f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
            if (!half_edges.insert({m.faces()(f, k), m.faces()(f, (k + 1) % 3)}).second)
                return false;
        }
    }
    for (const auto& [a, b] : half_edges) {
        if (!half_edges.count({b, a}))
            return false;
    }
    return true;
}

double signed_volume(const Mesh& m) {
    double v = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
        const Vector3d a = row3(m.positions(), m.faces()(f, 0));
        const Vector3d b = row3(m.positions(), m.faces()(f, 1));
        const Vector3d c = row3(m.positions(), m.faces()(f, 2));
        v += a.dot(b.cross(c)) / 6.0;
    }
    return v;
}

}  // namespace

TEST(Shapes, closed_shapes_are_oriented_outwards_with_the_right_euler_characteristic) {
    struct Case {
        const char* name;
        Mesh mesh;
        int euler;
        double volume;
    } cases[] = {{"icosphere", icosphere(3), 2, 4.0 / 3.0 * M_PI},
                 {"cube", cube(4), 2, 1.0},
                 {"torus", torus(40, 20), 0, 2 * M_PI * M_PI * 0.35 * 0.35},
                 {"bar", bar(8), 2, 4.0}};
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const Topology& t = c.mesh.topology();
        EXPECT_TRUE(consistently_oriented_closed(c.mesh));
        EXPECT_EQ(c.mesh.euler_characteristic(), c.euler);
        EXPECT_TRUE(t.boundary_loops.empty());
        EXPECT_TRUE(t.is_manifold());
        EXPECT_EQ(t.num_components, 1);
        EXPECT_NEAR(signed_volume(c.mesh), c.volume, 0.05 * c.volume);
    }
}

TEST(Shapes, icosphere_vertex_count) {
    for (int s = 0; s < 4; ++s)
        EXPECT_EQ(icosphere(s).num_vertices(), 10 * (1 << (2 * s)) + 2);
}

TEST(Topology, a_moebius_strip_and_a_flipped_face_keep_one_boundary_loop) {
    // A band of quads with a half twist: its faces cannot be oriented consistently, and its
    // boundary is one loop through all 2n vertices.
    const int n = 12;
    MatrixXd V(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const double theta = 2 * M_PI * i / n, phi = theta / 2;
        for (int side = 0; side < 2; ++side) {
            const double r = side == 0 ? 0.3 : -0.3;
            V.row(2 * i + side) << (1 + r * std::cos(phi)) * std::cos(theta),
                (1 + r * std::cos(phi)) * std::sin(theta), r * std::sin(phi);
        }
    }
    MatrixXi F(2 * n, 3);
    for (int i = 0; i < n; ++i) {
        const int a = 2 * i, b = 2 * i + 1;
        int c = 2 * ((i + 1) % n) + 1, d = 2 * ((i + 1) % n);
        if (i == n - 1)
            std::swap(c, d);
        F.row(2 * i) << a, b, c;
        F.row(2 * i + 1) << a, c, d;
    }
    const Mesh strip(V, F);
    const Topology& mobius = strip.topology();
    ASSERT_EQ(mobius.boundary_loops.size(), 1u);
    EXPECT_EQ(mobius.boundary_loops[0].size(), size_t(2 * n));

    // A grid with one face flipped: still one loop around the rim.
    Mesh g = grid(4, 4);
    MatrixXi G = g.faces();
    const int f = 0;  // a corner face, on the boundary
    std::swap(G(f, 1), G(f, 2));
    const Mesh flipped_grid(g.positions(), G);
    const Topology& flipped = flipped_grid.topology();
    ASSERT_EQ(flipped.boundary_loops.size(), 1u);
    EXPECT_EQ(flipped.boundary_loops[0].size(), grid(4, 4).topology().boundary_loops[0].size());
}

TEST(Topology, grid_has_one_boundary_loop_through_its_rim) {
    const Mesh g = grid(4, 3);
    const Topology& t = g.topology();
    ASSERT_EQ(t.boundary_loops.size(), 1u);
    EXPECT_EQ(t.boundary_loops[0].size(), 2u * (4 + 3));
    EXPECT_EQ(g.euler_characteristic(), 1);
    EXPECT_EQ(t.num_edges(), 4 * 4 + 5 * 3 + 4 * 3);
    // Interior vertex (1,1) of a grid split along (a, d) diagonals has valence 6.
    EXPECT_EQ(t.valence(1 * 5 + 1), 6);
    for (int v = 0; v < g.num_vertices(); ++v) {
        const auto n = t.neighbors(v);
        EXPECT_TRUE(std::is_sorted(n.begin(), n.end()));
    }
}

TEST(Topology, finds_components_isolated_and_bow_tie_vertices) {
    // Two triangles sharing only vertex 2 (a bow tie), one separate triangle, one unused vertex.
    MatrixXd V = MatrixXd::Random(10, 3);
    MatrixXi F(3, 3);
    F << 0, 1, 2, 2, 3, 4, 5, 6, 7;
    const Mesh m(V, F);
    const Topology& t = m.topology();
    EXPECT_EQ(t.num_components, 4);  // {0..4}, {5,6,7}, {8}, {9}
    EXPECT_EQ(t.isolated_vertices, (std::vector<int>{8, 9}));
    EXPECT_EQ(t.non_manifold_vertices, (std::vector<int>{2}));
    // The bow tie's rim is one closed walk through vertex 2 (visited twice), plus the triangle.
    ASSERT_EQ(t.boundary_loops.size(), 2u);
    EXPECT_EQ(t.boundary_loops[0].size() + t.boundary_loops[1].size(), 9u);
}

TEST(Topology, finds_non_manifold_edges) {
    MatrixXd V = MatrixXd::Random(5, 3);
    MatrixXi F(3, 3);
    F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    const Mesh m(V, F);
    ASSERT_EQ(m.topology().non_manifold_edges.size(), 1u);
    const int e = m.topology().non_manifold_edges[0];
    EXPECT_EQ(m.topology().edges(e, 0), 0);
    EXPECT_EQ(m.topology().edges(e, 1), 1);
    EXPECT_FALSE(m.topology().is_manifold());
}

TEST(Mesh, rejects_bad_input_naming_the_fault) {
    MatrixXd V = MatrixXd::Zero(3, 3);
    MatrixXi F(1, 3);
    F << 0, 1, 3;
    try {
        Mesh(V, F);
        FAIL() << "out-of-range face index accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("face 0 refers to vertex 3"), std::string::npos)
            << e.what();
    }
    F << 0, 1, 1;
    EXPECT_THROW(Mesh(V, F), InvalidInputException);
    F << 0, 1, 2;
    V(1, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(Mesh(V, F), InvalidInputException);
}

TEST(Mesh, set_positions_keeps_topology_and_validates) {
    Mesh m = icosphere(1);
    const Topology* before = &m.topology();
    m.set_positions(m.positions() * 2.0);
    EXPECT_EQ(&m.topology(), before);
    EXPECT_NEAR(m.bounding_box_diagonal(), 2.0 * icosphere(1).bounding_box_diagonal(), 1e-12);
    EXPECT_THROW(m.set_positions(MatrixXd::Zero(3, 3)), InvalidInputException);
    const MatrixXd keep = m.positions();
    MatrixXd bad = keep;
    bad(0, 0) = std::numeric_limits<double>::infinity();
    EXPECT_THROW(m.set_positions(bad), InvalidInputException);
    EXPECT_EQ(m.positions(), keep);  // nothing half-changed
}

TEST(Mesh, check_vertex_ids_names_the_id_and_range) {
    const Mesh m = icosphere(0);
    const std::vector<int> ok{0, 11}, bad{3, 12};
    EXPECT_NO_THROW(check_vertex_ids(m, ok, "test"));
    try {
        check_vertex_ids(m, bad, "lap");
        FAIL();
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("vertex id 12 is out of range"), std::string::npos);
    }
}
