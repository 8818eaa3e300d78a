#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

WeightOptions membrane_with(Weights w) {
    WeightOptions options;
    options.weights = w;
    return options;
}

MatrixXd membrane_rows_of(const MatrixXd& V, const std::vector<int>& ids) {
    MatrixXd R(ids.size(), V.cols());
    for (size_t i = 0; i < ids.size(); ++i)
        R.row(i) = V.row(ids[i]);
    return R;
}

// The eight corners of cube(n) (size 1), found by position; ordered by the sign pattern.
std::vector<int> cube_corners(const Mesh& cube_mesh) {
    std::vector<int> corners(8, -1);
    for (int v = 0; v < cube_mesh.num_vertices(); ++v) {
        const Eigen::RowVector3d p = cube_mesh.positions().row(v);
        if ((p.cwiseAbs().array() - 0.5).abs().maxCoeff() < 1e-12) {
            corners[(p.x() > 0) + 2 * (p.y() > 0) + 4 * (p.z() > 0)] = v;
        }
    }
    return corners;
}

std::string membrane_error_of(const Mesh& mesh, const std::vector<int>& fixed, const MatrixXd& P) {
    try {
        membrane(mesh, fixed, P);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(Membrane, over_a_planar_boundary_is_planar) {
    // A grid whose boundary lies on a tilted plane and whose interior is pushed out of it: the
    // membrane flattens it onto the plane (n·x is harmonic with constant boundary values).
    const int n = 10;
    const Mesh flat = grid(n, n);
    const Vector3d normal = Vector3d(0.3, -0.5, 1.0).normalized();
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), normal).toRotationMatrix();
    const Vector3d offset(0.2, -1.0, 0.7);
    std::mt19937 random(5);
    std::uniform_real_distribution<double> bump(-0.2, 0.2);
    MatrixXd V(flat.num_vertices(), 3);
    std::vector<int> boundary;
    for (int v = 0; v < flat.num_vertices(); ++v) {
        Vector3d p = row3(flat.positions(), v);
        const int i = v % (n + 1), j = v / (n + 1);
        if (i == 0 || j == 0 || i == n || j == n)
            boundary.push_back(v);
        else
            p.z() = bump(random);
        V.row(v) = (R * p + offset).transpose();
    }
    const Mesh mesh(V, flat.faces());
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const MatrixXd X =
            membrane(mesh, boundary, membrane_rows_of(V, boundary), membrane_with(w));
        double out_of_plane = 0, moved = 0;
        for (int v = 0; v < X.rows(); ++v) {
            out_of_plane = std::max(out_of_plane, std::abs(normal.dot(row3(X, v) - offset)));
            moved = std::max(moved, (X.row(v) - V.row(v)).norm());
        }
        EXPECT_LT(out_of_plane, 1e-10) << to_string(w);
        EXPECT_GT(moved, 0.05) << to_string(w);  // the bumps really were flattened
    }
}

TEST(Membrane, through_cube_corners_stays_in_their_convex_hull) {
    // The seed's example: a soap film through the 8 corners of a subdivided cube, here placed
    // on a rotated, shrunk box so that the hull test is not satisfied by the input already.
    const Mesh mesh = cube(8);
    const std::vector<int> corners = cube_corners(mesh);
    ASSERT_EQ(std::count(corners.begin(), corners.end(), -1), 0);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.6, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Vector3d center(1, 0, -2);
    const double half = 0.3;
    MatrixXd P(8, 3);
    for (int c = 0; c < 8; ++c) {
        const Vector3d s((c & 1) ? half : -half, (c & 2) ? half : -half, (c & 4) ? half : -half);
        P.row(c) = (R * s + center).transpose();
    }
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const MatrixXd X = membrane(mesh, corners, P, membrane_with(w));
        // In the box's frame every coordinate lies within the corners' range.
        const MatrixXd local = (X.rowwise() - center.transpose()) * R;
        EXPECT_LE(local.cwiseAbs().maxCoeff(), half + 1e-12) << to_string(w);
        // A film, not a box: the face centres are pulled strictly inside.
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const Vector3d p = row3(mesh.positions(), v);
            if (p.cwiseAbs().maxCoeff() > 0.5 - 1e-12 &&
                (p.cwiseAbs().array() < 1e-12).count() == 2)
                EXPECT_LT(local.row(v).cwiseAbs().maxCoeff(), 0.8 * half) << "face centre " << v;
        }
    }
}

TEST(Membrane, through_seven_cube_corners_stays_below_the_cut_plane) {
    // The seed's second cube example, corner (+,+,+) left out: the hull of the other seven is
    // the cube cut by x + y + z <= 1/2.
    const Mesh mesh = cube(6);
    std::vector<int> corners = cube_corners(mesh);
    corners.erase(corners.begin() + 7);
    const MatrixXd X = membrane(mesh, corners, membrane_rows_of(mesh.positions(), corners));
    EXPECT_LE(X.rowwise().sum().maxCoeff(), 0.5 + 1e-12);
    EXPECT_LE(X.cwiseAbs().maxCoeff(), 0.5 + 1e-12);
}

TEST(Membrane, is_exact_at_the_fixed_vertices) {
    const Mesh mesh = icosphere(3);
    const std::vector<int> fixed{600, 3, 77, 250, 11};
    MatrixXd P = membrane_rows_of(mesh.positions(), fixed);
    P.col(2).array() += 0.123456789;
    const MatrixXd X = membrane(mesh, fixed, P);
    for (size_t i = 0; i < fixed.size(); ++i)
        EXPECT_EQ(X.row(fixed[i]), P.row(i)) << "vertex " << fixed[i];
}

TEST(Membrane, sampling_is_deterministic_uniform_and_of_the_right_size) {
    const Mesh mesh = icosphere(3);
    const int n = mesh.num_vertices();
    const std::vector<int> a = sample_vertices(mesh, 100, 1), b = sample_vertices(mesh, 100, 1);
    const std::vector<int> c = sample_vertices(mesh, 100, 2);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    EXPECT_EQ(a.size(), 100u);
    EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
    EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), a.size());
    EXPECT_GE(a.front(), 0);
    EXPECT_LT(a.back(), n);
    EXPECT_EQ(sample_vertices(mesh, n + 5, 3).size(), static_cast<size_t>(n));
    EXPECT_EQ(sample_vertices(mesh, n, 3).back(), n - 1);
    EXPECT_TRUE(sample_vertices(mesh, 0, 3).empty());
    EXPECT_THROW(sample_vertices(mesh, -1, 3), InvalidInputException);
    // Pinned so that recorded sessions replay the same samples on every platform. The first
    // draw checked by hand: mt19937(42)'s first output 1608637542 is below the rejection limit
    // 2^32 - 2^32 mod 38, and 1608637542 mod 38 = 34, Floyd's first pick for 5 of 42.
    EXPECT_EQ(sample_vertices(icosphere(1), 5, 42), (std::vector<int>{8, 18, 34, 36, 40}));

    // Each vertex is drawn with probability count / #V.
    const Mesh small = icosphere(1);  // 42 vertices
    std::vector<int> hits(small.num_vertices(), 0);
    const int trials = 20000, count = 10;
    for (int s = 0; s < trials; ++s) {
        for (const int v : sample_vertices(small, count, 1000 + s))
            ++hits[v];
    }
    const double p = double(count) / small.num_vertices(), expected = trials * p;
    const double sd = std::sqrt(trials * p * (1 - p));
    for (int v = 0; v < small.num_vertices(); ++v)
        EXPECT_NEAR(hits[v], expected, 5 * sd) << "vertex " << v;
}

TEST(Membrane, sampled_membrane_fixes_the_samples_where_they_are) {
    const Mesh mesh = icosphere(3);
    const MembraneResult r = membrane_sampled(mesh, kDefaultMembraneSamples, 9);
    EXPECT_EQ(r.fixed, sample_vertices(mesh, kDefaultMembraneSamples, 9));
    EXPECT_EQ(r.fixed.size() + r.interpolated.size(), static_cast<size_t>(mesh.num_vertices()));
    for (const int v : r.fixed)
        EXPECT_EQ(r.positions.row(v), mesh.positions().row(v));
    // Harmonic in between: the sphere shrinks (the seed's "malnourished" look).
    double mean_radius = 0;
    for (const int v : r.interpolated)
        mean_radius += r.positions.row(v).norm() / r.interpolated.size();
    EXPECT_LT(mean_radius, 0.99);
}

TEST(Membrane, in_a_region_is_harmonic_inside_and_leaves_the_rest_untouched) {
    const Mesh mesh = read_mesh(test::cgal_mesh_path("fandisk.off"));  // the document's fan
    const double radius = 0.08 * mesh.bounding_box_diagonal();
    const int center = 1234;
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const MembraneResult r = membrane_in_region(mesh, center, radius, membrane_with(w));
        const std::vector<int> inside = vertices_within(mesh, center, radius);
        ASSERT_GT(inside.size(), 20u);
        EXPECT_EQ(r.interpolated, inside);
        EXPECT_EQ(r.fixed.size() + inside.size(), static_cast<size_t>(mesh.num_vertices()));
        std::vector<char> in(mesh.num_vertices(), 0);
        for (const int v : inside)
            in[v] = 1;
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (!in[v])
                ASSERT_EQ(r.positions.row(v), mesh.positions().row(v)) << "vertex " << v;
        }
        // Harmonic inside: the seed's rows of I − D⁻¹W (of the input mesh) vanish there.
        const MatrixXd residual = normalized_laplacian(mesh, membrane_with(w)) * r.positions;
        double worst = 0, moved = 0;
        for (const int v : inside) {
            worst = std::max(worst, residual.row(v).norm());
            moved = std::max(moved, (r.positions.row(v) - mesh.positions().row(v)).norm());
        }
        EXPECT_LT(worst, 1e-10 * mesh.bounding_box_diagonal()) << to_string(w);
        EXPECT_GT(moved, 1e-3 * mesh.bounding_box_diagonal()) << to_string(w);
    }
}

TEST(Membrane, in_a_region_that_covers_everything_is_rejected) {
    const Mesh mesh = icosphere(2);
    try {
        membrane_in_region(mesh, 0, 10.0);
        FAIL() << "a region without a boundary ring was accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("membrane_in_region"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("whole connected component"), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(membrane_in_region(mesh, 9999, 0.5), InvalidInputException);
    EXPECT_THROW(membrane_in_region(mesh, 0, -1.0), InvalidInputException);
}

TEST(Membrane, rejects_bad_input_with_clear_messages) {
    const Mesh mesh = icosphere(1);
    const MatrixXd P2 = membrane_rows_of(mesh.positions(), {0, 1});
    EXPECT_NE(membrane_error_of(mesh, {}, MatrixXd(0, 3)).find("no fixed vertex"),
              std::string::npos);
    EXPECT_NE(membrane_error_of(mesh, {0, 0}, P2).find("vertex 0 is fixed twice"),
              std::string::npos);
    EXPECT_NE(membrane_error_of(mesh, {0, 50}, P2).find("50"), std::string::npos);
    EXPECT_NE(membrane_error_of(mesh, {0, 1}, MatrixXd::Zero(3, 3)).find("expected 2 by 3"),
              std::string::npos);
    MatrixXd bad = P2;
    bad(1, 1) = std::nan("");
    EXPECT_NE(membrane_error_of(mesh, {0, 1}, bad).find("not finite"), std::string::npos);

    // A component without a fixed vertex.
    const Mesh b = cube(2);
    MatrixXd V(mesh.num_vertices() + b.num_vertices(), 3);
    V << mesh.positions(), b.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(mesh.num_faces() + b.num_faces(), 3);
    F << mesh.faces(), b.faces().array() + mesh.num_vertices();
    const Mesh two(V, F);
    const std::string message = membrane_error_of(two, {0, 1}, P2);
    EXPECT_NE(message.find("membrane: connected component 1"), std::string::npos) << message;
}

TEST(Membrane, isolated_vertices_keep_their_positions) {
    const Mesh sphere = icosphere(2);
    MatrixXd V(sphere.num_vertices() + 1, 3);
    V << sphere.positions(), Eigen::RowVector3d(5, 5, 5);
    const Mesh mesh(V, sphere.faces());
    const MembraneResult r = membrane_sampled(mesh, 10, 4);
    EXPECT_EQ(r.positions.row(sphere.num_vertices()), Eigen::RowVector3d(5, 5, 5));
    EXPECT_TRUE(std::binary_search(r.fixed.begin(), r.fixed.end(), sphere.num_vertices()));
}

TEST(Membrane, refuses_a_component_with_a_single_fixed_vertex) {
    // One fixed vertex: every free vertex is the average of its neighbours, so the whole
    // component would sit at that vertex. Refused, naming the vertex and its component.
    const Mesh sphere = icosphere(2);
    const MatrixXd P1 = membrane_rows_of(sphere.positions(), {7});
    const std::string one = membrane_error_of(sphere, {7}, P1);
    EXPECT_NE(one.find("membrane: only one fixed vertex (vertex 7) in connected component 0"),
              std::string::npos)
        << one;
    EXPECT_EQ(membrane_fixed_refusal(sphere, std::vector<int>{7, 8}), "");
    EXPECT_NE(membrane_fixed_refusal(sphere, std::vector<int>{}), "");

    // Two components: two fixed vertices on the first, one on the second.
    const Mesh b = cube(2);
    MatrixXd V(sphere.num_vertices() + b.num_vertices(), 3);
    V << sphere.positions(), b.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(sphere.num_faces() + b.num_faces(), 3);
    F << sphere.faces(), b.faces().array() + sphere.num_vertices();
    const Mesh two(V, F);
    const int on_cube = sphere.num_vertices() + 2;
    const std::vector<int> fixed{0, 1, on_cube};
    const std::string message =
        membrane_error_of(two, fixed, membrane_rows_of(two.positions(), fixed));
    EXPECT_NE(message.find("only one fixed vertex (vertex " + std::to_string(on_cube) +
                           ") in connected component 1"),
              std::string::npos)
        << message;
    // The sampled membrane follows the same rule: one sample is one fixed vertex.
    EXPECT_THROW(membrane_sampled(sphere, 1, 5), InvalidInputException);
    EXPECT_NO_THROW(membrane_sampled(sphere, 2, 5));

    // An isolated vertex is pinned, not collapsed onto: a lone fixed one is fine.
    MatrixXd W(sphere.num_vertices() + 1, 3);
    W << sphere.positions(), Eigen::RowVector3d(5, 5, 5);
    const Mesh with_isolated(W, sphere.faces());
    const std::vector<int> ok{0, 1, sphere.num_vertices()};
    EXPECT_EQ(membrane_fixed_refusal(with_isolated, ok), "");
}
