#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>
#include <random>
#include <set>

#include <Eigen/SparseLU>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/param/distortion.h"
#include "engine/geometry/param/parameterization.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

// Everything below is computed from the faces directly, sharing nothing with the code under
// test: signed areas, neighbour sets, boundary checks.

double signed_uv_area(const MatrixXd& uv, int a, int b, int c) {
    return 0.5 * ((uv(b, 0) - uv(a, 0)) * (uv(c, 1) - uv(a, 1)) -
                  (uv(c, 0) - uv(a, 0)) * (uv(b, 1) - uv(a, 1)));
}

int count_non_positive(const MatrixXd& uv, const MatrixXi& F) {
    int count = 0;
    for (int f = 0; f < F.rows(); ++f)
        count += !(signed_uv_area(uv, F(f, 0), F(f, 1), F(f, 2)) > 0);
    return count;
}

std::vector<std::set<int>> neighbour_sets(int n, const MatrixXi& F) {
    std::vector<std::set<int>> nbrs(n);
    for (int f = 0; f < F.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            nbrs[F(f, k)].insert(F(f, (k + 1) % 3));
            nbrs[F(f, (k + 1) % 3)].insert(F(f, k));
        }
    }
    return nbrs;
}

// max over the free vertices of |uv_i − mean of its neighbours in F|.
double umbrella_residual(const MatrixXd& uv, const MatrixXi& F, const std::vector<int>& pinned) {
    const auto nbrs = neighbour_sets(static_cast<int>(uv.rows()), F);
    double worst = 0;
    for (int v = 0; v < uv.rows(); ++v) {
        if (nbrs[v].empty() || std::find(pinned.begin(), pinned.end(), v) != pinned.end())
            continue;
        Eigen::RowVector2d mean = Eigen::RowVector2d::Zero();
        for (const int u : nbrs[v])
            mean += uv.row(u);
        mean /= static_cast<double>(nbrs[v].size());
        worst = std::max(worst, (uv.row(v) - mean).norm());
    }
    return worst;
}

void expect_in_unit_square(const MatrixXd& uv, double slack) {
    EXPECT_GE(uv.col(0).minCoeff(), -slack);
    EXPECT_GE(uv.col(1).minCoeff(), -slack);
    EXPECT_LE(uv.col(0).maxCoeff(), 1 + slack);
    EXPECT_LE(uv.col(1).maxCoeff(), 1 + slack);
}

// The seed's checks on a closed genus-0 mesh, with everything it promises.
void check_seed_on_closed_genus0(const Mesh& mesh, int v1, const std::string& name) {
    const ParameterizationResult r = square_cut_parameterization(mesh, v1);
    ASSERT_TRUE(r.square_cut);
    const SquareCut& c = *r.square_cut;
    EXPECT_EQ(r.uv.rows(), mesh.num_vertices());
    EXPECT_EQ(r.faces.rows(), mesh.num_faces() - 2);
    expect_in_unit_square(r.uv, 1e-12);
    // Corners exactly where the document puts them.
    EXPECT_EQ(r.uv(c.v4, 0), 0.0);
    EXPECT_EQ(r.uv(c.v4, 1), 0.0);
    EXPECT_EQ(r.uv(c.v2, 0), 0.0);
    EXPECT_EQ(r.uv(c.v2, 1), 1.0);
    EXPECT_EQ(r.uv(c.v3, 0), 1.0);
    EXPECT_EQ(r.uv(c.v3, 1), 1.0);
    EXPECT_EQ(r.uv(c.v1, 0), 1.0);
    EXPECT_EQ(r.uv(c.v1, 1), 0.0);
    // Tutte: every remaining face counter-clockwise, none flipped or degenerate.
    EXPECT_EQ(count_non_positive(r.uv, r.faces), 0) << name;
    EXPECT_LT(umbrella_residual(r.uv, r.faces, {c.v1, c.v2, c.v3, c.v4}), 1e-10) << name;
    const DistortionReport d = parameterization_distortion(mesh, r);
    EXPECT_EQ(d.flipped, 0);
    EXPECT_EQ(d.degenerate_uv, 0);
    std::cout << "[ measured ] seed " << name << ": " << r.faces.rows()
              << " faces, angle distortion mean " << d.angle.mean << " median " << d.angle.median
              << " p99 " << d.angle.p99 << " max " << d.angle.max
              << ", area factor max(r,1/r) median " << d.area_symmetric.median << " p99 "
              << d.area_symmetric.p99 << " max " << d.area_symmetric.max << ", smallest uv area "
              << d.signed_uv_area.minCoeff() << "\n";
}

// A planar grid with its interior vertices moved randomly inside their cells (boundary kept).
Mesh jittered_grid(int n, double side, double amount, unsigned seed) {
    const Mesh g = grid(n, n, side, side);
    MatrixXd V = g.positions();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-amount * side / n, amount * side / n);
    for (int j = 1; j < n; ++j) {
        for (int i = 1; i < n; ++i) {
            V(j * (n + 1) + i, 0) += jitter(rng);
            V(j * (n + 1) + i, 1) += jitter(rng);
        }
    }
    return Mesh(V, g.faces());
}

// Two disjoint copies of a mesh, the second shifted.
Mesh two_copies(const Mesh& m) {
    MatrixXd V(2 * m.num_vertices(), 3);
    V << m.positions(), m.positions().rowwise() + Eigen::RowVector3d(5, 0, 0);
    MatrixXi F(2 * m.num_faces(), 3);
    F << m.faces(), m.faces().array() + m.num_vertices();
    return Mesh(V, F);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The seed's square cut

TEST(SquareCut, v3_turns_counter_clockwise_and_v4_clockwise_seen_from_outside) {
    // On a sphere centred at 0 "outside" is the position itself: the turn v1→v2→x is
    // counter-clockwise seen from outside when ((v2 − v1) × (x − v1)) · v1 > 0.
    const Mesh mesh = icosphere(2);
    const MatrixXd& V = mesh.positions();
    for (int v1 = 0; v1 < mesh.num_vertices(); v1 += 7) {
        for (const int v2 : mesh.topology().neighbors(v1)) {
            const SquareCut c = find_square_cut(mesh, v1, v2);
            const Vector3d a = row3(V, c.v1), e = row3(V, c.v2) - a;
            EXPECT_GT(e.cross(row3(V, c.v3) - a).dot(a), 0) << v1 << " " << v2;
            EXPECT_LT(e.cross(row3(V, c.v4) - a).dot(a), 0) << v1 << " " << v2;
            // The two faces are the ones holding both v1 and v2.
            for (int k = 0; k < 2; ++k) {
                const auto f = mesh.faces().row(c.removed_faces[k]);
                EXPECT_TRUE((f.array() == v1).any() && (f.array() == v2).any());
                EXPECT_TRUE((f.array() == (k == 0 ? c.v3 : c.v4)).any());
            }
        }
    }
}

TEST(SquareCut, default_v2_is_the_lowest_id_neighbour) {
    const Mesh mesh = icosphere(2);
    for (const int v1 : {0, 11, 100}) {
        const auto nbrs = mesh.topology().neighbors(v1);
        EXPECT_EQ(find_square_cut(mesh, v1).v2, *std::min_element(nbrs.begin(), nbrs.end()));
    }
    // On a grid corner the lowest neighbour is across a boundary edge: the next interior one.
    const Mesh g = grid(3, 3);
    const SquareCut c = find_square_cut(g, 0);  // neighbours 1, 4 (boundary), 5 (diagonal)
    EXPECT_EQ(c.v2, 5);
}

TEST(SeedParameterization, icosphere_lies_in_the_square_without_flips) {
    check_seed_on_closed_genus0(icosphere(3), 0, "icosphere(3)");
}

TEST(SeedParameterization, homer_lies_in_the_square_without_flips) {
    const Mesh homer = read_mesh(test::cgal_mesh_path("homer.off"));
    ASSERT_TRUE(homer.topology().boundary_loops.empty());
    ASSERT_EQ(homer.euler_characteristic(), 2);
    check_seed_on_closed_genus0(homer, 0, "homer v1=0");
    check_seed_on_closed_genus0(homer, 2441, "homer v1=2441 (the document's head anchor)");
}

TEST(SeedParameterization, equals_the_documents_overwritten_rows_square_system) {
    // The document: normalized umbrella Laplacian of the mesh without the two faces, the four
    // rows overwritten by identity rows, zero deltas elsewhere; solved here by sparse LU.
    const Mesh mesh = icosphere(2);
    const ParameterizationResult r =
        square_cut_parameterization(mesh, 5, mesh.topology().neighbors(5).back());
    const SquareCut& c = *r.square_cut;
    const int n = mesh.num_vertices();
    const auto nbrs = neighbour_sets(n, r.faces);
    std::vector<Triplet> t;
    MatrixXd b = MatrixXd::Zero(n, 2);
    const int corner[4] = {c.v4, c.v2, c.v3, c.v1};
    const double corner_uv[4][2] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    for (int v = 0; v < n; ++v) {
        const int* k = std::find(corner, corner + 4, v);
        t.emplace_back(v, v, 1.0);
        if (k != corner + 4) {
            b(v, 0) = corner_uv[k - corner][0];
            b(v, 1) = corner_uv[k - corner][1];
            continue;
        }
        for (const int u : nbrs[v])
            t.emplace_back(v, u, -1.0 / nbrs[v].size());
    }
    SparseMatrix A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<SparseMatrix> lu(A);
    ASSERT_EQ(lu.info(), Eigen::Success);
    const MatrixXd expected = lu.solve(b);
    EXPECT_LT((r.uv - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SeedParameterization, second_documents_explicit_edge) {
    const Mesh mesh = icosphere(2);
    const int v1 = 17, v2 = mesh.topology().neighbors(17).back();
    const ParameterizationResult r = square_cut_parameterization(mesh, v1, v2);
    EXPECT_EQ(r.square_cut->v1, v1);
    EXPECT_EQ(r.square_cut->v2, v2);
    EXPECT_EQ(r.uv(v2, 0), 0.0);
    EXPECT_EQ(r.uv(v2, 1), 1.0);
    EXPECT_EQ(count_non_positive(r.uv, r.faces), 0);
    EXPECT_EQ(r.removed_faces.size(), 2u);
    EXPECT_EQ(r.face_ids.size() + 2, static_cast<size_t>(mesh.num_faces()));
}

TEST(SeedParameterization, torus_works_with_more_distortion) {
    // Genus 1: the remainder is a punctured torus, not a disk, so Tutte promises nothing;
    // the square and the umbrella property still hold. Flips are measured, not assumed.
    const Mesh torus_mesh = torus(32, 16);
    const ParameterizationResult r = square_cut_parameterization(torus_mesh, 0);
    expect_in_unit_square(r.uv, 1e-12);
    EXPECT_LT(umbrella_residual(r.uv, r.faces, r.pinned), 1e-10);
    const DistortionReport d = parameterization_distortion(torus_mesh, r);
    const DistortionReport sphere =
        parameterization_distortion(icosphere(3), square_cut_parameterization(icosphere(3), 0));
    std::cout << "[ measured ] seed torus(32,16): " << d.num_faces << " faces, flipped "
              << d.flipped << ", degenerate " << d.degenerate_uv << ", angle distortion median "
              << d.angle.median << " p99 " << d.angle.p99 << " (icosphere(3) median "
              << sphere.angle.median << ")\n";
    // A punctured torus cannot cover the square once: with no flipped or degenerate triangle
    // the map would be a branched cover of the square of degree 1, and Riemann–Hurwitz
    // (χ = −1 = 1 − branching) demands interior vertices around which the uv star winds twice.
    int multiple_winding = 0;
    const Mesh rest(torus_mesh.positions(), r.faces);
    std::vector<double> angle_sum(torus_mesh.num_vertices(), 0.0);
    for (int f = 0; f < r.faces.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const int v = r.faces(f, k), a = r.faces(f, (k + 1) % 3), b = r.faces(f, (k + 2) % 3);
            const Eigen::Vector2d ea = (r.uv.row(a) - r.uv.row(v)).transpose();
            const Eigen::Vector2d eb = (r.uv.row(b) - r.uv.row(v)).transpose();
            angle_sum[v] += std::atan2(ea.x() * eb.y() - ea.y() * eb.x(), ea.dot(eb));
        }
    }
    std::set<int> on_boundary;
    for (const auto& loop : rest.topology().boundary_loops)
        on_boundary.insert(loop.begin(), loop.end());
    for (int v = 0; v < torus_mesh.num_vertices(); ++v) {
        if (!on_boundary.count(v) && std::lround(angle_sum[v] / (2 * std::numbers::pi)) != 1)
            ++multiple_winding;
    }
    std::cout << "[ measured ] seed torus: " << multiple_winding
              << " interior vertices whose uv star does not wind exactly once\n";
    EXPECT_GT(d.flipped + d.degenerate_uv + multiple_winding, 0);
}

TEST(SeedParameterization, rejects_bad_edges_and_meshes) {
    const Mesh sphere = icosphere(1);
    const Mesh g = grid(3, 3);
    EXPECT_THROW(square_cut_parameterization(g, 0, 1), TopologyException);  // boundary edge
    EXPECT_THROW(square_cut_parameterization(sphere, 0, 0), InvalidInputException);
    EXPECT_THROW(square_cut_parameterization(sphere, -1), InvalidInputException);
    EXPECT_THROW(square_cut_parameterization(sphere, sphere.num_vertices()), InvalidInputException);
    EXPECT_THROW(square_cut_parameterization(sphere, 0, sphere.num_vertices()),
                 InvalidInputException);
    // Non-adjacent.
    const auto nbrs = sphere.topology().neighbors(0);
    int far = 1;
    while (std::find(nbrs.begin(), nbrs.end(), far) != nbrs.end())
        ++far;
    try {
        square_cut_parameterization(sphere, 0, far);
        ADD_FAILURE() << "no exception";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("not adjacent"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).rfind("find_square_cut", 0), 0u) << e.what();
    }
    // Several components: the other copy would be unconstrained.
    try {
        square_cut_parameterization(two_copies(sphere), 0);
        ADD_FAILURE() << "no exception";
    } catch (const TopologyException& e) {
        EXPECT_NE(std::string(e.what()).find("component"), std::string::npos) << e.what();
    }
    // Non-manifold edge: three triangles on edge (0, 1).
    MatrixXd V(5, 3);
    V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    MatrixXi F(3, 3);
    F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    EXPECT_THROW(find_square_cut(Mesh(V, F), 0, 1), TopologyException);
    // Vertex on no face.
    MatrixXd V2(4, 3);
    V2 << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5;
    MatrixXi F2(1, 3);
    F2 << 0, 1, 2;
    EXPECT_THROW(find_square_cut(Mesh(V2, F2), 3), TopologyException);
}

// ---------------------------------------------------------------------------------------------
// Harmonic maps

TEST(HarmonicParameterization, square_grid_maps_to_itself_scaled) {
    const double side = 3.0;
    for (const Weights w : {Weights::Cotangent, Weights::Uniform}) {
        const Mesh g = grid(10, 10, side, side);
        HarmonicOptions options;
        options.weights = w;
        const ParameterizationResult r = harmonic_parameterization(g, options);
        const MatrixXd expected = g.positions().leftCols(2) / side;
        EXPECT_LT((r.uv - expected).cwiseAbs().maxCoeff(), 1e-10) << to_string(w);
        EXPECT_EQ(r.boundary.size(), 40u);
        EXPECT_EQ(r.face_ids.size(), static_cast<size_t>(g.num_faces()));
    }
}

TEST(HarmonicParameterization, cotangent_weights_reproduce_an_irregular_planar_mesh) {
    // Linear precision: a planar mesh whose boundary is mapped affinely is reproduced exactly by
    // the cotangent Laplacian, whatever its interior. Uniform weights do not do that.
    const double side = 2.0;
    const Mesh g = jittered_grid(12, side, 0.3, 7);
    const MatrixXd expected = g.positions().leftCols(2) / side;
    const ParameterizationResult cot = harmonic_parameterization(g, {});
    EXPECT_LT((cot.uv - expected).cwiseAbs().maxCoeff(), 1e-10);
    HarmonicOptions uniform;
    uniform.weights = Weights::Uniform;
    const ParameterizationResult tutte = harmonic_parameterization(g, uniform);
    EXPECT_GT((tutte.uv - expected).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_EQ(count_non_positive(tutte.uv, tutte.faces), 0);
    EXPECT_LT(umbrella_residual(tutte.uv, tutte.faces, tutte.pinned), 1e-10);
}

TEST(HarmonicParameterization, circle_boundary_by_arc_length_without_flips) {
    const Mesh g = grid(8, 12, 1.0, 1.5);  // right triangles: cotangent weights >= 0
    HarmonicOptions options;
    options.shape = BoundaryShape::Circle;
    const ParameterizationResult r = harmonic_parameterization(g, options);
    const MatrixXd& V = g.positions();
    const auto& loop = r.boundary;
    double perimeter = 0;
    for (size_t i = 0; i < loop.size(); ++i)
        perimeter += (V.row(loop[i]) - V.row(loop[(i + 1) % loop.size()])).norm();
    EXPECT_NEAR(perimeter, 5.0, 1e-12);
    double s = 0;
    for (size_t i = 0; i < loop.size(); ++i) {
        EXPECT_NEAR(r.uv.row(loop[i]).norm(), 1.0, 1e-14);
        const double angle = 2 * std::numbers::pi * s / perimeter;
        EXPECT_NEAR(r.uv(loop[i], 0), std::cos(angle), 1e-12);
        EXPECT_NEAR(r.uv(loop[i], 1), std::sin(angle), 1e-12);
        s += (V.row(loop[i]) - V.row(loop[(i + 1) % loop.size()])).norm();
    }
    EXPECT_EQ(loop.front(), 0);  // the lowest id starts the loop
    EXPECT_EQ(count_non_positive(r.uv, r.faces), 0);
    for (int v = 0; v < g.num_vertices(); ++v)
        EXPECT_LE(r.uv.row(v).norm(), 1 + 1e-12);
}

TEST(HarmonicParameterization, square_corners_are_vertices_at_quarter_lengths) {
    // A 2 by 1 rectangle: the quarter points of its perimeter (length 6) are at arc length
    // 1.5, 3, 4.5 — the vertices (1.5, 0), (2, 1)... snapped to the nearest loop vertex.
    const Mesh g = grid(4, 2, 2.0, 1.0);
    const std::vector<int> loop = longest_boundary_loop(g);
    const MatrixXd uv = map_boundary_to_square(g, loop);
    ASSERT_EQ(loop.size(), 12u);
    // s: 0, .5, 1, 1.5, 2, 2.5, 3, 3.5, 4, 4.5, 5, 5.5 → corners at loop indices 0, 3, 6, 9.
    EXPECT_EQ(uv.row(0), Eigen::RowVector2d(0, 0));
    EXPECT_EQ(uv.row(3), Eigen::RowVector2d(1, 0));
    EXPECT_EQ(uv.row(6), Eigen::RowVector2d(1, 1));
    EXPECT_EQ(uv.row(9), Eigen::RowVector2d(0, 1));
    EXPECT_NEAR(uv(1, 0), 1.0 / 3, 1e-15);
    EXPECT_NEAR(uv(10, 1), 2.0 / 3, 1e-15);
    EXPECT_THROW(map_boundary_to_square(g, {0, 1, 2}), InvalidInputException);
}

TEST(HarmonicParameterization, closed_mesh_is_cut_along_a_geodesic_disk) {
    const Mesh sphere = icosphere(3);
    HarmonicOptions options;
    options.weights = Weights::Uniform;
    options.shape = BoundaryShape::Circle;
    options.cut_center = 7;
    const ParameterizationResult r = harmonic_parameterization(sphere, options);
    ASSERT_TRUE(r.disk_cut);
    const DiskCut& cut = *r.disk_cut;
    EXPECT_EQ(cut.center, 7);
    EXPECT_GT(cut.removed_faces.size(), 6u);  // more than the star: the default radius
    EXPECT_EQ(r.face_ids.size() + cut.removed_faces.size(),
              static_cast<size_t>(sphere.num_faces()));
    // What remains is a disk: V − E + F = 1 with one boundary loop, counted from the faces.
    const Mesh rest(sphere.positions(), r.faces);
    EXPECT_EQ(rest.topology().boundary_loops.size(), 1u);
    EXPECT_EQ(rest.euler_characteristic(), 1);
    for (const int v : r.boundary)
        EXPECT_NEAR(r.uv.row(v).norm(), 1.0, 1e-14);
    EXPECT_EQ(count_non_positive(r.uv, r.faces), 0);  // Tutte: convex boundary, uniform weights
    // The cap is filled inside the disk and is not part of the chart.
    for (const int v : cut.cap_vertices) {
        EXPECT_EQ(rest.topology().valence(v), 0);
        EXPECT_LT(r.uv.row(v).norm(), 1.0);
    }
    EXPECT_TRUE(std::find(cut.cap_vertices.begin(), cut.cap_vertices.end(), 7) !=
                cut.cap_vertices.end());
}

TEST(HarmonicParameterization, homer_through_a_disk_cut) {
    const Mesh homer = read_mesh(test::cgal_mesh_path("homer.off"));
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        HarmonicOptions options;
        options.weights = w;
        options.shape = BoundaryShape::Circle;
        options.cut_center = 2441;
        const ParameterizationResult r = harmonic_parameterization(homer, options);
        const DistortionReport d = parameterization_distortion(homer, r);
        std::cout << "[ measured ] harmonic " << to_string(w) << " homer, disk radius "
                  << r.disk_cut->radius << " (" << r.disk_cut->removed_faces.size()
                  << " faces cut): flipped " << d.flipped << ", degenerate " << d.degenerate_uv
                  << ", angle median " << d.angle.median << " p99 " << d.angle.p99
                  << ", area factor median " << d.area_symmetric.median << " p99 "
                  << d.area_symmetric.p99 << "\n";
        if (w == Weights::Uniform) {
            EXPECT_EQ(count_non_positive(r.uv, r.faces), 0);
            EXPECT_LT(umbrella_residual(r.uv, r.faces, r.pinned), 1e-10);
        }
    }
}

TEST(HarmonicParameterization, tutte_embeds_real_disk_meshes_with_their_own_boundary) {
    // Tutte / Floater: positive weights and a strictly convex boundary (the circle) give an
    // embedding of any disk triangulation. Cotangent weights carry no such guarantee on meshes
    // with obtuse triangles: measured.
    for (const std::string name : {"lion-head.off", "nefertiti.off", "three_peaks.off"}) {
        const Mesh mesh = read_mesh(test::cgal_mesh_path(name));
        ASSERT_EQ(mesh.topology().boundary_loops.size(), 1u) << name;
        ASSERT_EQ(mesh.euler_characteristic(), 1) << name;
        HarmonicOptions options;
        options.shape = BoundaryShape::Circle;
        options.weights = Weights::Uniform;
        const ParameterizationResult tutte = harmonic_parameterization(mesh, options);
        EXPECT_FALSE(tutte.disk_cut);
        EXPECT_EQ(tutte.face_ids.size(), static_cast<size_t>(mesh.num_faces()));
        EXPECT_EQ(count_non_positive(tutte.uv, tutte.faces), 0) << name;
        EXPECT_LT(umbrella_residual(tutte.uv, tutte.faces, tutte.pinned), 1e-10) << name;
        options.weights = Weights::Cotangent;
        const DistortionReport cot =
            parameterization_distortion(mesh, harmonic_parameterization(mesh, options));
        const DistortionReport lscm =
            parameterization_distortion(mesh, lscm_parameterization(mesh, {}));
        const DistortionReport td = parameterization_distortion(mesh, tutte);
        std::cout << "[ measured ] " << name << ": Tutte angle median " << td.angle.median
                  << "; cotangent flipped " << cot.flipped << ", angle median " << cot.angle.median
                  << "; LSCM flipped " << lscm.flipped << ", angle median " << lscm.angle.median
                  << " p99 " << lscm.angle.p99 << "\n";
    }
}

TEST(HarmonicParameterization, rejects_unusable_meshes) {
    const Mesh sphere = icosphere(2);
    HarmonicOptions boundary_only;
    boundary_only.source = BoundarySource::MeshBoundary;
    try {
        harmonic_parameterization(sphere, boundary_only);
        ADD_FAILURE() << "no exception";
    } catch (const TopologyException& e) {
        EXPECT_NE(std::string(e.what()).find("closed"), std::string::npos) << e.what();
    }
    EXPECT_THROW(harmonic_parameterization(two_copies(grid(2, 2)), {}), TopologyException);
    // Genus 1: no disk cut leaves a disk.
    try {
        harmonic_parameterization(torus(16, 8), {});
        ADD_FAILURE() << "no exception";
    } catch (const TopologyException& e) {
        EXPECT_NE(std::string(e.what()).find("genus 1"), std::string::npos) << e.what();
    }
    HarmonicOptions start;
    start.boundary_start = 4;  // the centre of grid(2, 2), an interior vertex
    EXPECT_THROW(harmonic_parameterization(grid(2, 2), start), InvalidInputException);
    HarmonicOptions huge;
    huge.source = BoundarySource::GeodesicDisk;
    huge.cut_radius = 100.0;
    EXPECT_THROW(harmonic_parameterization(sphere, huge), TopologyException);
    huge.cut_radius = -1.0;
    EXPECT_THROW(harmonic_parameterization(sphere, huge), InvalidInputException);
    huge.cut_center = sphere.num_vertices();
    huge.cut_radius.reset();
    EXPECT_THROW(harmonic_parameterization(sphere, huge), InvalidInputException);
    // A disk cut on a mesh with a boundary is refused (its own boundary is the one to use).
    HarmonicOptions disk;
    disk.source = BoundarySource::GeodesicDisk;
    EXPECT_THROW(harmonic_parameterization(grid(4, 4), disk), TopologyException);
}

TEST(GeodesicDiskCut, explicit_small_radius_removes_the_star) {
    const Mesh sphere = icosphere(2);
    const DiskCut cut = geodesic_disk_cut(sphere, 3, 1e-6);
    EXPECT_EQ(cut.removed_faces.size(), static_cast<size_t>(sphere.topology().valence(3)));
    EXPECT_EQ(cut.cap_vertices, std::vector<int>{3});
    EXPECT_EQ(cut.boundary.size(), static_cast<size_t>(sphere.topology().valence(3)));
}

// ---------------------------------------------------------------------------------------------
// Least-squares conformal maps

namespace {

// max over vertices of |uv − (s R p + t)| for the similarity through the two pins.
double distance_to_similarity(const MatrixXd& uv, const MatrixXd& p2, int a, int b) {
    // Complex numbers: uv = α p + β with α = (uv_b − uv_a)/(p_b − p_a).
    using C = std::complex<double>;
    auto z = [](const auto& row) { return C(row(0), row(1)); };
    const C alpha = (z(uv.row(b)) - z(uv.row(a))) / (z(p2.row(b)) - z(p2.row(a)));
    const C beta = z(uv.row(a)) - alpha * z(p2.row(a));
    double worst = 0;
    for (int v = 0; v < uv.rows(); ++v)
        worst = std::max(worst, std::abs(z(uv.row(v)) - (alpha * z(p2.row(v)) + beta)));
    return worst;
}

}  // namespace

TEST(LscmParameterization, reproduces_a_planar_mesh_up_to_a_similarity) {
    const Mesh g = jittered_grid(10, 2.0, 0.3, 3);
    const ParameterizationResult r = lscm_parameterization(g, {});
    ASSERT_EQ(r.pinned.size(), 2u);
    EXPECT_LT(distance_to_similarity(r.uv, g.positions().leftCols(2), r.pinned[0], r.pinned[1]),
              1e-9);
    const DistortionReport d = parameterization_distortion(g, r);
    EXPECT_EQ(d.flipped, 0);
    EXPECT_LT(d.angle.max - 1, 1e-8);
    EXPECT_LT(d.area_symmetric.max - 1, 1e-8);
    // Normalized: bounding box from (0,0), longer side 1. The farthest boundary pair of a
    // square is a diagonal, so the similarity rotates by 45 degrees.
    EXPECT_NEAR(r.uv.colwise().minCoeff().norm(), 0, 1e-12);
    EXPECT_NEAR(r.uv.colwise().maxCoeff().maxCoeff(), 1, 1e-12);
}

TEST(LscmParameterization, pinned_vertices_without_normalization) {
    const Mesh g = jittered_grid(6, 1.0, 0.2, 11);
    LscmOptions options;
    options.pins = std::array<int, 2>{0, 6};  // bottom corners
    options.normalize = false;
    const ParameterizationResult r = lscm_parameterization(g, options);
    EXPECT_EQ(r.uv.row(0), Eigen::RowVector2d(0, 0));
    EXPECT_EQ(r.uv.row(6), Eigen::RowVector2d(1, 0));
    // Bottom edge along +u, so the identity map: uv = (x, y).
    EXPECT_LT((r.uv - g.positions().leftCols(2)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LscmParameterization, unrolls_a_developable_cylinder_patch_conformally) {
    // A triangulated cylinder patch is piecewise flat and isometric to a planar grid of
    // rectangles (chord widths), so its conformal energy minimum is zero.
    const int nx = 16, ny = 6;
    const Mesh g = grid(nx, ny, 1.0, 1.0);
    MatrixXd V = g.positions();
    const double R = 0.7;
    for (int v = 0; v < V.rows(); ++v) {
        const double theta = g.positions()(v, 0) * 0.75 * std::numbers::pi;
        V.row(v) = Eigen::RowVector3d(R * std::cos(theta), R * std::sin(theta), V(v, 1));
    }
    const Mesh patch(V, g.faces());
    const ParameterizationResult r = lscm_parameterization(patch, {});
    const DistortionReport d = parameterization_distortion(patch, r);
    EXPECT_EQ(d.flipped, 0);
    EXPECT_LT(d.angle.max - 1, 1e-8);
    EXPECT_LT(d.area_symmetric.max - 1, 1e-8);  // even isometric up to scale
}

namespace {

// The conformal energy Σ_f A_f (½|J|² − det J), evaluated face by face from its definition.
double conformal_energy(const Mesh& mesh, const MatrixXd& uv, const MatrixXi& F) {
    const MatrixXd& V = mesh.positions();
    double energy = 0;
    for (int f = 0; f < F.rows(); ++f) {
        const Vector3d p0 = row3(V, F(f, 0)), e1 = row3(V, F(f, 1)) - p0,
                       e2 = row3(V, F(f, 2)) - p0;
        const Vector3d n = e1.cross(e2);
        const Vector3d x = e1.normalized(), y = n.normalized().cross(x);
        Eigen::Matrix2d P, U;
        P << e1.dot(x), e2.dot(x), e1.dot(y), e2.dot(y);
        U.col(0) = (uv.row(F(f, 1)) - uv.row(F(f, 0))).transpose();
        U.col(1) = (uv.row(F(f, 2)) - uv.row(F(f, 0))).transpose();
        const Eigen::Matrix2d J = U * P.inverse();
        energy += 0.5 * n.norm() * (0.5 * J.squaredNorm() - J.determinant());
    }
    return energy;
}

// The map z ↦ αz + β of uv that sends the pins a, b to (0,0) and (1,0).
MatrixXd align_to_pins(const MatrixXd& uv, int a, int b) {
    using C = std::complex<double>;
    const C za(uv(a, 0), uv(a, 1)), zb(uv(b, 0), uv(b, 1));
    const C alpha = 1.0 / (zb - za);
    MatrixXd out(uv.rows(), 2);
    for (int v = 0; v < uv.rows(); ++v) {
        const C w = alpha * (C(uv(v, 0), uv(v, 1)) - za);
        out.row(v) = Eigen::RowVector2d(w.real(), w.imag());
    }
    return out;
}

}  // namespace

TEST(LscmParameterization, minimizes_the_conformal_energy_on_closed_meshes) {
    // LSCM is the minimizer of E_C among maps with the two pins fixed, so any other map of the
    // same faces, moved by a similarity onto the pins, has at least its energy: here the
    // stereographic projection (conformal in the continuum) and the cotangent harmonic map.
    for (const std::string name : {"icosphere", "homer"}) {
        const Mesh mesh =
            name == "homer" ? read_mesh(test::cgal_mesh_path("homer.off")) : icosphere(3);
        const int center = name == "homer" ? 2441 : 0;
        LscmOptions options;
        options.cut_center = center;
        options.normalize = false;
        const ParameterizationResult r = lscm_parameterization(mesh, options);
        const int a = r.pinned[0], b = r.pinned[1];
        EXPECT_EQ(r.uv.row(a), Eigen::RowVector2d(0, 0));
        EXPECT_EQ(r.uv.row(b), Eigen::RowVector2d(1, 0));
        const double e_lscm = conformal_energy(mesh, r.uv, r.faces);

        HarmonicOptions h;
        h.cut_center = center;
        h.cut_radius = r.disk_cut->radius;  // the same cut
        h.shape = BoundaryShape::Circle;
        const ParameterizationResult harmonic = harmonic_parameterization(mesh, h);
        ASSERT_EQ(harmonic.face_ids, r.face_ids);
        const double e_harmonic = conformal_energy(mesh, align_to_pins(harmonic.uv, a, b), r.faces);
        EXPECT_LE(e_lscm, e_harmonic * (1 + 1e-9)) << name;

        const DistortionReport d = parameterization_distortion(mesh, r);
        const DistortionReport dh = parameterization_distortion(mesh, harmonic);
        std::cout << "[ measured ] LSCM " << name << ", disk radius " << r.disk_cut->radius
                  << ": E_C " << e_lscm << " (harmonic " << e_harmonic << "), flipped " << d.flipped
                  << ", degenerate " << d.degenerate_uv << ", angle median " << d.angle.median
                  << " p99 " << d.angle.p99 << " max " << d.angle.max
                  << " (harmonic circle: median " << dh.angle.median << " p99 " << dh.angle.p99
                  << "), area factor median " << d.area_symmetric.median << " p99 "
                  << d.area_symmetric.p99 << "\n";
        EXPECT_EQ(d.orientation, 1);

        if (name == "icosphere") {
            // Stereographic projection from the cut's centre, oriented like the faces.
            const Vector3d n = row3(mesh.positions(), center);
            const Vector3d x = n.unitOrthogonal(), y = n.cross(x);
            MatrixXd stereo(mesh.num_vertices(), 2);
            for (int v = 0; v < mesh.num_vertices(); ++v) {
                const Vector3d p = row3(mesh.positions(), v);
                const double k = v == center ? 0.0 : 1.0 / (1.0 - p.dot(n));
                stereo.row(v) = Eigen::RowVector2d(k * p.dot(x), k * p.dot(y));
            }
            if (parameterization_distortion(mesh, stereo, r.face_ids).orientation < 0)
                stereo.col(1) *= -1.0;
            const MatrixXd aligned = align_to_pins(stereo, a, b);
            const double e_stereo = conformal_energy(mesh, aligned, r.faces);
            const DistortionReport ds = parameterization_distortion(mesh, aligned, r.face_ids);
            std::cout << "[ measured ] stereographic icosphere: E_C " << e_stereo
                      << ", angle median " << ds.angle.median << " p99 " << ds.angle.p99 << " max "
                      << ds.angle.max << "\n";
            EXPECT_LE(e_lscm, e_stereo * (1 + 1e-9));
            EXPECT_EQ(d.flipped, 0);
        }
    }
}

TEST(LscmParameterization, rejects_bad_pins) {
    const Mesh g = grid(4, 4);
    LscmOptions options;
    options.pins = std::array<int, 2>{3, 3};
    EXPECT_THROW(lscm_parameterization(g, options), InvalidInputException);
    options.pins = std::array<int, 2>{0, 99};
    EXPECT_THROW(lscm_parameterization(g, options), InvalidInputException);
    LscmOptions closed;
    closed.source = BoundarySource::MeshBoundary;
    EXPECT_THROW(lscm_parameterization(icosphere(1), closed), TopologyException);
}

// ---------------------------------------------------------------------------------------------
// Distortion

TEST(Distortion, identity_of_a_planar_mesh_has_none) {
    const Mesh g = jittered_grid(8, 1.0, 0.3, 5);
    const DistortionReport d = parameterization_distortion(g, g.positions().leftCols(2));
    EXPECT_EQ(d.num_faces, g.num_faces());
    EXPECT_EQ(d.flipped, 0);
    EXPECT_EQ(d.degenerate_uv, 0);
    EXPECT_EQ(d.orientation, 1);
    EXPECT_NEAR(d.angle.min, 1, 1e-12);
    EXPECT_NEAR(d.angle.max, 1, 1e-12);
    EXPECT_NEAR(d.area.min, 1, 1e-12);
    EXPECT_NEAR(d.area.max, 1, 1e-12);
    EXPECT_NEAR(d.uv_area, 1.0, 1e-12);
    EXPECT_NEAR(d.surface_area, 1.0, 1e-12);
}

TEST(Distortion, a_stretch_has_the_ratio_of_its_singular_values) {
    const Mesh g = grid(5, 5);
    MatrixXd uv = g.positions().leftCols(2);
    uv.col(0) *= 3.0;  // singular values 3 and 1
    const DistortionReport d = parameterization_distortion(g, uv);
    EXPECT_NEAR(d.angle.min, 3, 1e-12);
    EXPECT_NEAR(d.angle.max, 3, 1e-12);
    EXPECT_NEAR(d.area.max, 1, 1e-12);  // uniform scaling of area is normalized away
    // Mirrored: every face flips relative to the 3D orientation, so the majority is −1 and
    // nothing counts as flipped.
    uv.col(0) *= -1.0;
    const DistortionReport m = parameterization_distortion(g, uv);
    EXPECT_EQ(m.orientation, -1);
    EXPECT_EQ(m.flipped, 0);
}

TEST(Distortion, one_reflected_triangle_is_exactly_one_flip) {
    // The grid corner (nx, 0) lies on one face only; mirroring it across that face's opposite
    // edge reflects that triangle and nothing else.
    const int n = 4;
    const Mesh g = grid(n, n);
    MatrixXd uv = g.positions().leftCols(2);
    const int corner = n;  // (1, 0)
    int face = -1;
    for (int f = 0; f < g.num_faces(); ++f) {
        if ((g.faces().row(f).array() == corner).any()) {
            ASSERT_EQ(face, -1);
            face = f;
        }
    }
    // Opposite edge from (1 − 1/n, 0) to (1, 1/n); mirror (1, 0) across it: (1 − 1/n, 1/n).
    uv.row(corner) = Eigen::RowVector2d(1 - 1.0 / n, 1.0 / n);
    const DistortionReport d = parameterization_distortion(g, uv);
    EXPECT_EQ(d.flipped, 1);
    EXPECT_EQ(d.flipped_faces, std::vector<int>{face});
    EXPECT_EQ(d.orientation, 1);
    // A reflection is anti-conformal: no angle distortion, no area change.
    const auto at = std::find(d.face_ids.begin(), d.face_ids.end(), face) - d.face_ids.begin();
    EXPECT_NEAR(d.angle_distortion[at], 1, 1e-12);
    EXPECT_LT(d.signed_uv_area[at], 0);
    // Only the faces asked for are considered.
    const DistortionReport some = parameterization_distortion(g, uv, std::vector<int>{0, 1});
    EXPECT_EQ(some.num_faces, 2);
    EXPECT_EQ(some.flipped, 0);
}

TEST(Distortion, degenerate_triangles_and_statistics) {
    const Mesh g = grid(2, 1);  // 4 faces
    MatrixXd uv = g.positions().leftCols(2);
    // Collapse vertex 4 (top middle) onto vertex 3 (top left): face (0, 4, 3) becomes a
    // segment, the other faces keep their area.
    uv.row(4) = uv.row(3);
    const DistortionReport d = parameterization_distortion(g, uv);
    EXPECT_EQ(d.degenerate_uv, 1);
    EXPECT_EQ(d.angle.count, 3);
    EXPECT_TRUE(std::isinf(d.angle_distortion.maxCoeff()));
    EXPECT_TRUE(std::isfinite(d.angle.max));
    EXPECT_THROW(parameterization_distortion(g, uv.topRows(3)), InvalidInputException);
    EXPECT_THROW(parameterization_distortion(g, uv, std::vector<int>{9}), InvalidInputException);
    uv(0, 0) = std::nan("");
    EXPECT_THROW(parameterization_distortion(g, uv), InvalidInputException);
}

TEST(ParameterizationNames, round_trip_and_reject) {
    for (const auto m : {ParameterizationMethod::SquareCut, ParameterizationMethod::Harmonic,
                         ParameterizationMethod::Lscm})
        EXPECT_EQ(parameterization_method_from_string(to_string(m)), m);
    EXPECT_EQ(boundary_shape_from_string("circle"), BoundaryShape::Circle);
    EXPECT_EQ(boundary_source_from_string("geodesic_disk"), BoundarySource::GeodesicDisk);
    EXPECT_THROW(parameterization_method_from_string("tutte"), InvalidInputException);
    EXPECT_THROW(boundary_shape_from_string("disk"), InvalidInputException);
}
