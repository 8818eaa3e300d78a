#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/geodesic.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

constexpr double kPi = 3.14159265358979323846;

MatrixXd rest_rows(const Mesh& mesh, const std::vector<int>& ids) {
    MatrixXd T(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        T.row(i) = mesh.positions().row(ids[i]);
    return T;
}

// The rotation taking the `from` edges onto the `to` edges best in the weighted least-squares
// sense, by Horn's quaternion method (the top eigenvector of a 4 by 4 matrix): a different
// algorithm from the SVD of the code under test.
Eigen::Matrix3d horn_rotation(const std::vector<Vector3d>& from, const std::vector<Vector3d>& to,
                              const std::vector<double>& w) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // M(a, b) = Σ w from_a to_b
    for (size_t k = 0; k < from.size(); ++k)
        M += w[k] * from[k] * to[k].transpose();
    const double xx = M(0, 0), xy = M(0, 1), xz = M(0, 2), yx = M(1, 0), yy = M(1, 1), yz = M(1, 2),
                 zx = M(2, 0), zy = M(2, 1), zz = M(2, 2);
    Eigen::Matrix4d N;
    N << xx + yy + zz, yz - zy, zx - xz, xy - yx,  //
        yz - zy, xx - yy - zz, xy + yx, zx + xz,   //
        zx - xz, xy + yx, -xx + yy - zz, yz + zy,  //
        xy - yx, zx + xz, yz + zy, -xx - yy + zz;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(N);
    const Eigen::Vector4d q = eig.eigenvectors().col(3);
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// The ARAP energy min_R E(V′, R) of positions X, computed from the weights alone.
double arap_energy(const Mesh& mesh, const MatrixXd& X, const WeightOptions& weights) {
    const SparseMatrix W = weight_matrix(mesh, weights);
    const MatrixXd& V = mesh.positions();
    double energy = 0;
    for (int i = 0; i < mesh.num_vertices(); ++i) {
        std::vector<Vector3d> from, to;
        std::vector<double> w;
        for (SparseMatrix::InnerIterator it(W, i); it; ++it) {
            from.push_back(row3(V, i) - row3(V, static_cast<int>(it.row())));
            to.push_back(row3(X, i) - row3(X, static_cast<int>(it.row())));
            w.push_back(it.value());
        }
        if (from.empty())
            continue;
        const Eigen::Matrix3d R = horn_rotation(from, to, w);
        for (size_t k = 0; k < from.size(); ++k)
            energy += w[k] * (to[k] - R * from[k]).squaredNorm();
    }
    return energy;
}

// Σ w ‖e‖² over the half-edges: the scale of E (the energy of collapsing every edge).
double energy_scale(const Mesh& mesh, const WeightOptions& weights) {
    return arap_energy(mesh, MatrixXd::Zero(mesh.num_vertices(), 3), weights);
}

std::vector<int> where_z(const Mesh& mesh, double z) {
    std::vector<int> ids;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (std::abs(mesh.positions()(v, 2) - z) < 1e-9)
            ids.push_back(v);
    }
    return ids;
}

// A bar of length 4 with its z = 0 end held and its z = 4 end swung sideways and turned.
struct BentBar {
    Mesh mesh = bar(16);
    std::vector<int> handles;
    MatrixXd targets;
    explicit BentBar(double degrees = 60) {
        handles = where_z(mesh, 0.0);
        const std::vector<int> end = where_z(mesh, 4.0);
        handles.insert(handles.end(), end.begin(), end.end());
        targets = rest_rows(mesh, handles);
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(degrees * kPi / 180, Vector3d::UnitY()).toRotationMatrix();
        const Vector3d c(0, 0, 4);
        for (size_t i = handles.size() - end.size(); i < handles.size(); ++i) {
            const Vector3d p = targets.row(i).transpose();
            targets.row(i) = (R * (p - c) + c + Vector3d(1.5, 0, -0.8)).transpose();
        }
    }
};

}  // namespace

TEST(Arap, horn_reference_recovers_a_known_rotation) {
    // The test's own reference must be right before it judges anything.
    const Eigen::Matrix3d R0 = Eigen::AngleAxisd(1.1, Vector3d(1, -2, 0.5).normalized()).matrix();
    std::vector<Vector3d> from{{1, 0, 0}, {0, 2, 0}, {0.3, 0.1, -1}}, to;
    for (const auto& e : from)
        to.push_back(R0 * e);
    EXPECT_LT((horn_rotation(from, to, {1, 2, 0.5}) - R0).norm(), 1e-12);
}

TEST(Arap, rigidly_moved_handles_give_the_rigid_motion) {
    const Mesh mesh = icosphere(3);
    std::vector<int> handles;
    for (int v = 0; v < mesh.num_vertices(); v += 41)
        handles.push_back(v);
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(30 * kPi / 180, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::RowVector3d t(0.5, -0.2, 1.0);
    const MatrixXd moved = (mesh.positions() * R.transpose()).rowwise() + t;
    ArapOptions options;
    options.iterations = 150;  // measured: 1e-6 after 64, 1e-11 after 128
    const ArapResult r =
        arap_deform(mesh, handles, {}, rest_rows(Mesh(moved, mesh.faces()), handles), options);
    EXPECT_LT((r.positions - moved).cwiseAbs().maxCoeff(), 1e-6 * mesh.bounding_box_diagonal());
    EXPECT_LT(r.energy.back(), 1e-12 * energy_scale(mesh, options.weights));
    EXPECT_GT(r.initial_energy, 1e-3 * energy_scale(mesh, options.weights));
}

TEST(Arap, energy_never_increases_while_bending_a_bar) {
    const BentBar b;
    // The bar's triangles are right or acute: every cotangent weight is >= 0 even unclamped,
    // so both block steps are exact minimizations with and without the clamp.
    ASSERT_GE(weight_matrix(b.mesh).coeffs().minCoeff(), 0.0);
    for (const bool clamp : {true, false}) {
        ArapOptions options;
        options.weights.clamp = clamp;
        options.iterations = 60;
        const ArapResult r = arap_deform(b.mesh, b.handles, {}, b.targets, options);
        ASSERT_EQ(r.energy.size(), 60u);
        ASSERT_EQ(r.iteration_seconds.size(), 60u);
        EXPECT_LE(r.energy[0], r.initial_energy);
        for (size_t k = 1; k < r.energy.size(); ++k)
            EXPECT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12)) << "iteration " << k;
        EXPECT_LT(r.energy.back(), 0.5 * r.energy.front());  // and it does go down
        EXPECT_GT(r.energy.back(), 0.0);                     // a real bend costs energy
    }
}

TEST(Arap, targets_at_rest_return_the_rest_pose_with_zero_energy) {
    const BentBar b;
    const ArapResult r = arap_deform(b.mesh, b.handles, {}, rest_rows(b.mesh, b.handles));
    EXPECT_LT((r.positions - b.mesh.positions()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(r.energy.back(), 1e-24 * energy_scale(b.mesh, ArapOptions{}.weights));
}

TEST(Arap, reported_energy_is_the_arap_energy_of_the_returned_positions) {
    const BentBar b;
    ArapData data;
    const ArapOptions options;
    arap_precompute(b.mesh, b.handles, {}, options, data);
    // Initial guess = rest with the handles moved onto their targets.
    MatrixXd guess = b.mesh.positions();
    for (size_t i = 0; i < b.handles.size(); ++i)
        guess.row(b.handles[i]) = b.targets.row(i);
    const ArapResult r = arap_solve(data, b.targets, 5);
    const double ref_initial = arap_energy(b.mesh, guess, options.weights);
    const double ref_final = arap_energy(b.mesh, r.positions, options.weights);
    EXPECT_NEAR(r.initial_energy, ref_initial, 1e-10 * ref_initial);
    EXPECT_NEAR(r.energy.back(), ref_final, 1e-10 * ref_final);
}

TEST(Arap, energy_is_right_for_squashed_and_collapsed_one_rings) {
    // Every vertex a handle: the solve is the local step alone, so its energy checks the best
    // rotations directly, from a well-conditioned covariance down to a one-ring squashed onto a
    // line (rank 1, where the best rotation is not unique but the energy is).
    const Mesh mesh = grid(6, 5);
    std::vector<int> all(mesh.num_vertices());
    for (int v = 0; v < mesh.num_vertices(); ++v)
        all[v] = v;
    for (const double squash : {1.0, 0.5, 0.05, 0.005, 1e-7, 0.0}) {
        MatrixXd T = mesh.positions();
        T.col(1) *= squash;
        T.col(2) = 0.3 * T.col(0).array().square();  // and bent, so it is not planar
        ArapOptions options;
        const ArapResult r = arap_deform(mesh, all, {}, T, options);
        const double ref = arap_energy(mesh, T, options.weights);
        EXPECT_NEAR(r.energy.back(), ref, 1e-10 * ref) << "squash " << squash;
        EXPECT_EQ(r.positions, T);
    }
}

TEST(Arap, warm_start_from_the_previous_frame_beats_a_cold_start) {
    const BentBar b;
    ArapData data;
    arap_precompute(b.mesh, b.handles, {}, {}, data);
    EXPECT_EQ(data.guess, b.mesh.positions());
    const ArapResult first = arap_solve(data, b.targets, 20);
    EXPECT_EQ(data.guess, first.positions);  // the next solve starts here

    // Same targets again: one warm iteration against one from the rest pose.
    const ArapResult warm = arap_solve(data, b.targets, 1);
    data.guess = data.rest;
    const ArapResult cold = arap_solve(data, b.targets, 1);
    EXPECT_LE(warm.energy[0], first.energy.back() * (1 + 1e-12));
    EXPECT_LT(warm.energy[0], 0.5 * cold.energy[0]);

    // A drag: the handle end moves on a little; the previous frame is still the better start.
    MatrixXd next = b.targets;
    next.bottomRows(9).col(0).array() += 0.1;
    data.guess = first.positions;
    const ArapResult drag_warm = arap_solve(data, next, 1);
    data.guess = data.rest;
    const ArapResult drag_cold = arap_solve(data, next, 1);
    EXPECT_LT(drag_warm.energy[0], drag_cold.energy[0]);
}

TEST(Arap, rotations_stay_proper_when_the_targets_mirror_the_mesh) {
    // Mirrored targets make many covariances prefer a reflection; the local step must still
    // return rotations (det +1).
    const Mesh mesh = icosphere(2);
    std::vector<int> handles;
    for (int v = 0; v < mesh.num_vertices(); v += 9)
        handles.push_back(v);
    MatrixXd T = rest_rows(mesh, handles);
    T.col(0) = -T.col(0);
    ArapData data;
    arap_precompute(mesh, handles, {}, {}, data);
    const ArapResult r = arap_solve(data, T, 10);
    ASSERT_EQ(data.rotations.size(), static_cast<size_t>(mesh.num_vertices()));
    for (const Eigen::Matrix3d& R : data.rotations) {
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    }
    for (size_t k = 1; k < r.energy.size(); ++k)
        EXPECT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12));
}

TEST(Arap, roi_solve_equals_the_whole_mesh_solve_with_the_outside_pinned) {
    // Second method: the ROI patch (ROI + two rings) against the whole mesh with every vertex
    // outside the ROI a handle at its rest position.
    const Mesh mesh = icosphere(4);
    const int center = 7;
    const std::vector<int> roi = vertices_within(mesh, center, 1.0);
    const std::vector<int> handles{center, roi[roi.size() / 3]};
    MatrixXd T = rest_rows(mesh, handles);
    T.row(0) *= 1.4;
    T.row(1) += Eigen::RowVector3d(0.1, -0.2, 0.05);
    ArapOptions options;
    options.iterations = 15;
    const ArapResult local = arap_deform(mesh, handles, roi, T, options);

    std::vector<char> in_roi(mesh.num_vertices(), 0);
    for (const int v : roi)
        in_roi[v] = 1;
    std::vector<int> all = handles;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!in_roi[v])
            all.push_back(v);
    }
    MatrixXd T_all = rest_rows(mesh, all);
    T_all.topRows(handles.size()) = T;
    const ArapResult global = arap_deform(mesh, all, {}, T_all, options);

    EXPECT_LT((local.positions - global.positions).cwiseAbs().maxCoeff(), 1e-10);
    for (int k = 0; k < options.iterations; ++k)
        EXPECT_NEAR(local.energy[k], global.energy[k], 1e-10 * global.energy[k]);
    // Outside the ROI: the rest pose bit for bit; handles exactly on their targets.
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!in_roi[v])
            EXPECT_EQ(local.positions.row(v), mesh.positions().row(v)) << "vertex " << v;
    }
    for (size_t i = 0; i < handles.size(); ++i)
        EXPECT_EQ(local.positions.row(handles[i]), T.row(i));
}

TEST(Arap, thread_count_does_not_change_the_result) {
    // The bar is below the size where a second thread starts: this checks the option only.
    const BentBar b;
    ArapOptions one, two;
    one.threads = 1;
    two.threads = 2;
    one.iterations = two.iterations = 8;
    const ArapResult r1 = arap_deform(b.mesh, b.handles, {}, b.targets, one);
    const ArapResult r2 = arap_deform(b.mesh, b.handles, {}, b.targets, two);
    EXPECT_EQ(r1.positions, r2.positions);
    EXPECT_EQ(r1.energy, r2.energy);
}

TEST(Arap, two_threads_on_a_large_mesh_give_the_bits_of_one) {
    // 10242 vertices: above the size where the second thread runs, so the chunks really are
    // split between two threads (in whatever order the scheduler picks).
    const Mesh mesh = icosphere(5);
    ASSERT_GE(mesh.num_vertices(), 8192);
    std::vector<int> handles;
    for (int v = 0; v < mesh.num_vertices(); v += 997)
        handles.push_back(v);
    MatrixXd T = rest_rows(mesh, handles);
    T.row(0) *= 1.3;
    T.row(1) *= 0.8;
    ArapOptions one, two;
    one.threads = 1;
    two.threads = 2;
    one.iterations = two.iterations = 3;
    ArapData d1, d2;
    arap_precompute(mesh, handles, {}, one, d1);
    arap_precompute(mesh, handles, {}, two, d2);
    for (int frame = 0; frame < 3; ++frame) {  // warm starts included
        const ArapResult r1 = arap_solve(d1, T);
        const ArapResult r2 = arap_solve(d2, T);
        ASSERT_EQ(r1.positions, r2.positions) << "frame " << frame;
        ASSERT_EQ(r1.energy, r2.energy) << "frame " << frame;
        ASSERT_EQ(r1.initial_energy, r2.initial_energy) << "frame " << frame;
        T.row(0) *= 1.05;
    }
}

TEST(Arap, the_partial_first_local_step_of_a_frame_gives_the_bits_of_a_full_one) {
    // A drag frame's first local step recomputes only the rotations around what moved; a fresh
    // ArapData started from the same guess recomputes all of them. Same bits either way.
    const BentBar b(40);
    ArapOptions options;
    options.iterations = 2;
    ArapData warm;
    arap_precompute(b.mesh, b.handles, {}, options, warm);
    MatrixXd T = b.targets;
    for (int frame = 0; frame < 4; ++frame) {
        ArapData cold;
        arap_precompute(b.mesh, b.handles, {}, options, cold);
        cold.guess = warm.guess;
        const ArapResult rw = arap_solve(warm, T);
        const ArapResult rc = arap_solve(cold, T);
        ASSERT_EQ(rw.positions, rc.positions) << "frame " << frame;
        ASSERT_EQ(rw.initial_energy, rc.initial_energy) << "frame " << frame;
        ASSERT_EQ(rw.energy, rc.energy) << "frame " << frame;
        T.bottomRows(4).array() += 0.05;  // drag the last handles a little further
    }
    // An assigned guess (here: the rest pose) is seen as moved, not served from the cache.
    ArapData cold;
    arap_precompute(b.mesh, b.handles, {}, options, cold);
    warm.guess = warm.rest;
    EXPECT_EQ(arap_solve(warm, T).positions, arap_solve(cold, T).positions);
}

TEST(Arap, real_mesh_energy_is_monotone_with_clamped_weights) {
    // homer has obtuse triangles (negative cotangent weights); clamped at 0 the guarantee holds.
    const Mesh mesh = read_mesh(test::cgal_mesh_path("homer.off"));
    ASSERT_LT(weight_matrix(mesh).coeffs().minCoeff(), 0.0);
    const int hand = 41;
    const std::vector<int> roi = vertices_within(mesh, hand, 0.3 * mesh.bounding_box_diagonal());
    MatrixXd T = mesh.positions().row(hand);
    T(0, 1) += 0.1 * mesh.bounding_box_diagonal();
    ArapOptions options;
    options.iterations = 20;
    const ArapResult r = arap_deform(mesh, {hand}, roi, T, options);
    EXPECT_LE(r.energy[0], r.initial_energy);
    for (size_t k = 1; k < r.energy.size(); ++k)
        EXPECT_LE(r.energy[k], r.energy[k - 1] * (1 + 1e-12)) << "iteration " << k;
    EXPECT_NEAR(r.energy.back(), arap_energy(mesh, r.positions, options.weights),
                1e-9 * r.energy.back());
}

TEST(Arap, bad_input_is_rejected_with_typed_errors) {
    const Mesh mesh = icosphere(2);
    const int n = mesh.num_vertices();
    const std::vector<int> roi = vertices_within(mesh, 0, 0.5);
    ArapData data;
    arap_precompute(mesh, {0}, roi, {}, data);
    EXPECT_THROW(arap_precompute(mesh, {n - 1}, roi, {}, data), InvalidInputException)
        << "handle outside the ROI";
    EXPECT_THROW(arap_precompute(mesh, {n}, {}, {}, data), InvalidInputException);
    EXPECT_THROW(arap_precompute(mesh, {0}, {-2}, {}, data), InvalidInputException);
    EXPECT_THROW(arap_precompute(mesh, {3, 3}, {}, {}, data), InvalidInputException);
    EXPECT_THROW(arap_precompute(mesh, {}, {}, {}, data), InvalidInputException);
    ArapOptions bad;
    bad.iterations = 0;
    EXPECT_THROW(arap_precompute(mesh, {0}, {}, bad, data), InvalidInputException);
    bad = {};
    bad.threads = 0;
    EXPECT_THROW(arap_precompute(mesh, {0}, {}, bad, data), InvalidInputException);
    // Nothing changed by the failures.
    EXPECT_EQ(data.handles, std::vector<int>{0});
    EXPECT_EQ(data.patch.roi_size(), static_cast<int>(roi.size()));

    const MatrixXd T = rest_rows(mesh, {0});
    EXPECT_THROW(arap_solve(data, MatrixXd::Zero(2, 3), 1), InvalidInputException);
    EXPECT_THROW(arap_solve(data, MatrixXd::Zero(1, 4), 1), InvalidInputException);
    EXPECT_THROW(arap_solve(data, T, 0), InvalidInputException);
    EXPECT_THROW(arap_solve(data, T, -3), InvalidInputException);
    MatrixXd inf = T;
    inf(0, 2) = std::numeric_limits<double>::infinity();
    EXPECT_THROW(arap_solve(data, inf, 1), InvalidInputException);
    data.guess = MatrixXd::Zero(3, 3);
    EXPECT_THROW(arap_solve(data, T, 1), InvalidInputException);
    EXPECT_EQ(data.guess, MatrixXd::Zero(3, 3));
    try {
        data.guess = data.rest;
        arap_solve(data, T, 0);
        FAIL();
    } catch (const InvalidInputException& e) {
        EXPECT_EQ(std::string(e.what()).rfind("arap_solve:", 0), 0u) << e.what();
    }
    EXPECT_NO_THROW(arap_solve(data, T));
    ArapData empty;
    EXPECT_THROW(arap_solve(empty, MatrixXd(0, 3), 1), InvalidInputException);
}
