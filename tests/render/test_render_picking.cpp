// BVH picking against a second method: a brute-force loop over all faces with a different
// intersection test (ray/plane, then the signs of sub-triangle areas).
#include <cmath>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/render/picking.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

using Eigen::Vector3d;

struct BruteHit {
    int face = -1;
    double t = 0.0;
};

// Independent reference: plane intersection, then an inside test with the normal.
std::optional<BruteHit> brute_force(const MatrixXd& V, const MatrixXi& F, const Ray& ray) {
    std::optional<BruteHit> best;
    for (int f = 0; f < F.rows(); ++f) {
        const Vector3d a = row3(V, F(f, 0)), b = row3(V, F(f, 1)), c = row3(V, F(f, 2));
        const Vector3d n = (b - a).cross(c - a);
        const double denom = n.dot(ray.direction);
        if (std::abs(denom) < 1e-300)
            continue;
        const double t = n.dot(a - ray.origin) / denom;
        if (t < 0.0 || (best && t >= best->t))
            continue;
        const Vector3d p = ray.at(t);
        // Inside when p lies on the inner side of all three edges (tolerant on the edges).
        const double eps = -1e-12 * n.squaredNorm();
        if ((b - a).cross(p - a).dot(n) < eps || (c - b).cross(p - b).dot(n) < eps ||
            (a - c).cross(p - c).dot(n) < eps)
            continue;
        best = BruteHit{f, t};
    }
    return best;
}

// Origins on a sphere of `radius`·scale around `center`, aimed at random points of the box of
// half size 1.2·scale there: most rays hit a unit-sized mesh, some miss.
std::vector<Ray> random_rays(int count, double radius, unsigned seed,
                             const Vector3d& center = Vector3d::Zero(), double scale = 1.0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        Vector3d o(normal(rng), normal(rng), normal(rng));
        o = center + scale * radius * o.normalized();
        const Vector3d aim =
            center + 1.2 * scale * Vector3d(uniform(rng), uniform(rng), uniform(rng));
        rays.push_back({o, (aim - o).normalized()});
    }
    return rays;
}

void expect_same_as_brute_force(const Picker& picker, const MatrixXd& V, const MatrixXi& F,
                                const std::vector<Ray>& rays, int* hits_out = nullptr) {
    int hits = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const auto expected = brute_force(V, F, rays[i]);
        const auto actual = picker.pick(rays[i]);
        ASSERT_EQ(expected.has_value(), actual.has_value()) << "ray " << i;
        if (!expected)
            continue;
        ++hits;
        EXPECT_NEAR(actual->t, expected->t, 1e-9) << "ray " << i;
        if (actual->face != expected->face) {
            // A ray through a shared edge may report either face; the point must agree.
            EXPECT_LT((actual->point - rays[i].at(expected->t)).norm(), 1e-9) << "ray " << i;
        }
        // The barycentrics reproduce the hit point.
        Vector3d p = Vector3d::Zero();
        for (int c = 0; c < 3; ++c)
            p += actual->barycentric[c] * row3(V, F(actual->face, c));
        EXPECT_LT((p - actual->point).norm(), 1e-9);
        EXPECT_NEAR(actual->barycentric.sum(), 1.0, 1e-12);
        // The reported vertex is the nearest corner of the hit face.
        double nearest = 1e300;
        int corner = -1;
        for (int c = 0; c < 3; ++c) {
            const double d = (row3(V, F(actual->face, c)) - actual->point).norm();
            if (d < nearest)
                nearest = d, corner = F(actual->face, c);
        }
        EXPECT_EQ(actual->vertex, corner);
    }
    if (hits_out)
        *hits_out = hits;
}

TEST(Picking, ray_down_minus_z_at_a_front_vertex_returns_that_vertex) {
    const Mesh mesh = icosphere(3);
    const Picker picker(mesh);
    int checked = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const Vector3d p = row3(mesh.positions(), v);
        if (p.z() < 0.3)
            continue;
        const Ray ray{Vector3d(p.x(), p.y(), 10.0), Vector3d(0, 0, -1)};
        const auto hit = picker.pick(ray);
        ASSERT_TRUE(hit);
        EXPECT_EQ(hit->vertex, v);
        EXPECT_NEAR(hit->t, 10.0 - p.z(), 1e-9);
        EXPECT_LT((hit->point - p).norm(), 1e-9);
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(Picking, an_occluded_vertex_on_the_back_is_not_picked) {
    const Mesh mesh = icosphere(3);
    const Picker picker(mesh);
    int checked = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        const Vector3d p = row3(mesh.positions(), v);
        if (p.z() > -0.3)
            continue;
        const auto front = picker.pick({Vector3d(p.x(), p.y(), 10.0), Vector3d(0, 0, -1)});
        ASSERT_TRUE(front);
        EXPECT_NE(front->vertex, v);
        EXPECT_GT(front->point.z(), 0.29);  // the visible surface, in front
        // Seen from behind, it is the first hit.
        const auto back = picker.pick({Vector3d(p.x(), p.y(), -10.0), Vector3d(0, 0, 1)});
        ASSERT_TRUE(back);
        EXPECT_EQ(back->vertex, v);
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(Picking, bvh_equals_brute_force_for_random_rays) {
    for (const Mesh& mesh : {icosphere(3), torus(48, 24), bar(20)}) {
        const Picker picker(mesh);
        int hits = 0;
        expect_same_as_brute_force(picker, mesh.positions(), mesh.faces(),
                                   random_rays(1000, 4.0, 7), &hits);
        EXPECT_GT(hits, 300);   // the test exercises hits ...
        EXPECT_LT(hits, 1000);  // ... and misses
    }
}

TEST(Picking, bvh_equals_brute_force_on_real_meshes) {
    for (const char* name : {"homer.off", "elephant.off"}) {
        const Mesh mesh = read_mesh(test::cgal_mesh_path(name));
        // Scale the rays to the mesh: origins around it, aimed inside its box.
        const Vector3d lo = mesh.positions().colwise().minCoeff().transpose();
        const Vector3d hi = mesh.positions().colwise().maxCoeff().transpose();
        const Vector3d c = 0.5 * (lo + hi);
        const double r = 0.5 * (hi - lo).norm();
        const std::vector<Ray> rays = random_rays(400, 4.0, 5, c, r / 1.7);
        const Picker picker(mesh);
        int hits = 0;
        expect_same_as_brute_force(picker, mesh.positions(), mesh.faces(), rays, &hits);
        EXPECT_GT(hits, 50) << name;
    }
}

TEST(Picking, refit_after_moving_positions_matches_brute_force_on_the_moved_mesh) {
    const Mesh mesh = torus(48, 24);
    Picker picker(mesh);
    const int nodes = picker.num_nodes();
    // Twist, stretch and shift: far from the rest pose the tree was built for.
    MatrixXd moved = mesh.positions();
    for (int i = 0; i < moved.rows(); ++i) {
        const double z = moved(i, 2), angle = 2.0 * z;
        const double x = moved(i, 0), y = moved(i, 1);
        moved(i, 0) = 0.7 * (std::cos(angle) * x - std::sin(angle) * y) + 0.2;
        moved(i, 1) = 1.3 * (std::sin(angle) * x + std::cos(angle) * y);
        moved(i, 2) = 3.0 * z;
    }
    const std::vector<Ray> rays = random_rays(1000, 4.0, 11);
    // The answers really change, so the check below can fail.
    int changed = 0;
    for (const Ray& ray : rays) {
        const auto a = brute_force(mesh.positions(), mesh.faces(), ray);
        const auto b = brute_force(moved, mesh.faces(), ray);
        changed += a.has_value() != b.has_value() || (a && b && std::abs(a->t - b->t) > 1e-6);
    }
    EXPECT_GT(changed, 200);

    picker.refit(moved);
    EXPECT_EQ(picker.num_nodes(), nodes);  // same tree
    expect_same_as_brute_force(picker, moved, mesh.faces(), rays);
}

TEST(Picking, t_max_and_misses) {
    const Mesh mesh = icosphere(2);
    const Picker picker(mesh);
    const Ray ray{Vector3d(0, 0, 5), Vector3d(0, 0, -1)};
    ASSERT_TRUE(picker.pick(ray));
    EXPECT_FALSE(picker.pick(ray, 3.0));  // the sphere starts at t = 4
    EXPECT_FALSE(picker.pick({Vector3d(0, 0, 5), Vector3d(0, 0, 1)}));  // pointing away
    EXPECT_FALSE(picker.pick({Vector3d(3, 3, 5), Vector3d(0, 0, -1)}));
    EXPECT_FALSE(picker.pick({Vector3d(0, 0, 5), Vector3d(0, 0, 0)}));  // no direction
    EXPECT_FALSE(Picker().pick(ray));
    // A ray starting inside hits the far wall.
    const auto inside = picker.pick({Vector3d::Zero(), Vector3d(1, 0, 0)});
    ASSERT_TRUE(inside);
    EXPECT_NEAR(inside->point.x(), 1.0, 0.02);
}

TEST(Picking, bad_input_throws_and_refit_leaves_the_picker_unchanged) {
    const Mesh mesh = icosphere(1);
    MatrixXi bad_faces = mesh.faces();
    bad_faces(3, 1) = mesh.num_vertices();
    EXPECT_THROW(Picker(mesh.positions(), bad_faces), InvalidInputException);
    EXPECT_THROW(Picker(MatrixXd(4, 2), MatrixXi(0, 3)), InvalidInputException);

    Picker picker(mesh);
    const Ray ray{Vector3d(0.1, 0.2, 5), Vector3d(0, 0, -1)};
    const auto before = picker.pick(ray);
    EXPECT_THROW(picker.refit(MatrixXd::Zero(3, 3)), InvalidInputException);
    MatrixXd nan = mesh.positions();
    nan(0, 0) = std::nan("");
    EXPECT_THROW(picker.refit(nan), InvalidInputException);
    const auto after = picker.pick(ray);
    ASSERT_TRUE(before && after);
    EXPECT_EQ(before->face, after->face);
    EXPECT_EQ(before->t, after->t);
}

}  // namespace
}  // namespace lapedit
