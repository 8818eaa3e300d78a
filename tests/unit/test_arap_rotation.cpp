#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/deform/arap_rotation.h"

using namespace lapedit;

namespace {

// The reference: Eigen's JacobiSVD, R = V Uᵀ with the last column of U (the smallest singular
// value) negated when that product would be a reflection.
Eigen::Matrix3d svd_rotation(const Eigen::Matrix3d& S) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    if ((svd.matrixV() * U.transpose()).determinant() < 0)
        U.col(2) = -U.col(2);
    return svd.matrixV() * U.transpose();
}

void expect_rotation(const Eigen::Matrix3d& R, const char* what, int k) {
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-13) << what << " " << k;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-13) << what << " " << k;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
    std::normal_distribution<double> n(0, 1);
    const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    return q.normalized().toRotationMatrix();
}

// U diag(s) Vᵀ with random orthogonal U, V (a reflection in U when `flip`).
Eigen::Matrix3d with_singular_values(std::mt19937& rng, const Eigen::Vector3d& s, bool flip) {
    Eigen::Matrix3d U = random_rotation(rng);
    if (flip)
        U.col(0) = -U.col(0);
    return U * s.asDiagonal() * random_rotation(rng).transpose();
}

// Covariances of the kind the local step sees: a one-ring of rest edges (flat or not) against
// the same edges rotated, stretched and perturbed.
Eigen::Matrix3d one_ring_covariance(std::mt19937& rng, double height, double noise) {
    std::normal_distribution<double> n(0, 1);
    const Eigen::Matrix3d R = random_rotation(rng);
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 6; ++k) {
        const Eigen::Vector3d e(std::cos(k * 1.047), std::sin(k * 1.047), height * n(rng));
        const Eigen::Vector3d deformed = R * e + noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
        S += (0.5 + std::abs(n(rng))) * e * deformed.transpose();
    }
    return S;
}

}  // namespace

TEST(ArapRotation, equals_the_svd_reference_on_well_determined_covariances) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0, 1);
    std::vector<Eigen::Matrix3d> S;
    for (int k = 0; k < 2000; ++k) {
        Eigen::Matrix3d M;
        for (int i = 0; i < 9; ++i)
            M(i) = n(rng);
        S.push_back(M);  // random: det < 0 about half the time
    }
    for (int k = 0; k < 2000; ++k) {
        S.push_back(one_ring_covariance(rng, 0.0, 0.05));  // flat rest ring: rank 2
        S.push_back(one_ring_covariance(rng, 0.1, 0.05));
        S.push_back(one_ring_covariance(rng, 0.1, 1.0));  // badly distorted
    }
    // Ill-conditioned but well determined: the rotation depends on σ_2 ± σ_3 staying away from 0.
    for (const double small : {1e-3, 1e-6, 1e-9}) {
        for (int k = 0; k < 200; ++k) {
            S.push_back(with_singular_values(rng, {1, small, 0}, k % 2 == 1));
            S.push_back(with_singular_values(rng, {1, 1, small}, k % 2 == 1));
            S.push_back(1e-200 * with_singular_values(rng, {1, 0.5, 0.25}, k % 2 == 1));
            S.push_back(1e200 * with_singular_values(rng, {1, 0.5, 0.25}, k % 2 == 1));
        }
    }
    std::vector<Eigen::Matrix3d> batched(S.size());
    best_rotations(S.data(), static_cast<int>(S.size()), batched.data());
    double worst = 0;
    for (size_t k = 0; k < S.size(); ++k) {
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S[k]);
        const Eigen::Vector3d s = svd.singularValues() / svd.singularValues()[0];
        const double det = S[k].determinant();
        // The rotation's sensitivity to rounding: 1 / (σ_2 + σ_3), or 1 / (σ_2 − σ_3) when the
        // smallest pair is flipped.
        const double gap = det < 0 ? s[1] - s[2] : s[1] + s[2];
        const Eigen::Matrix3d ref = svd_rotation(S[k]);
        const Eigen::Matrix3d R = best_rotation(S[k]);
        expect_rotation(R, "scalar", static_cast<int>(k));
        expect_rotation(batched[k], "batched", static_cast<int>(k));
        EXPECT_LT((R - ref).norm(), 1e-13 / gap) << "matrix " << k;
        EXPECT_LT((batched[k] - ref).norm(), 1e-13 / gap) << "matrix " << k;
        worst = std::max(worst, (batched[k] - ref).norm() * gap);
    }
    // The tolerance above is scaled by the conditioning; on these the error is at rounding.
    EXPECT_LT(worst, 1e-13);
}

TEST(ArapRotation, degenerate_covariances_give_a_best_rotation) {
    // Rank 1, zero, and det < 0 with σ_2 = σ_3: the maximizer is not unique, so compare
    // tr(R S) with the reference's rather than R.
    std::mt19937 rng(11);
    std::vector<Eigen::Matrix3d> S{Eigen::Matrix3d::Zero()};
    const Eigen::Vector3d a(1, 2, 3), b(-1, 0.5, 2);
    S.push_back(a * b.transpose());                                                // rank 1
    S.push_back(Eigen::Vector3d::UnitZ() * Eigen::Vector3d::UnitZ().transpose());  // axis-aligned
    S.push_back(-Eigen::Matrix3d::Identity());            // σ all equal, det < 0
    S.push_back(Eigen::Vector3d(1, 1, -1).asDiagonal());  // det < 0, σ_2 = σ_3
    for (int k = 0; k < 100; ++k) {
        S.push_back(with_singular_values(rng, {1, 0, 0}, false));
        S.push_back(with_singular_values(rng, {2, 1, 1}, true));
        S.push_back(with_singular_values(rng, {1, 1e-17, 0}, k % 2 == 1));
    }
    std::vector<Eigen::Matrix3d> batched(S.size());
    best_rotations(S.data(), static_cast<int>(S.size()), batched.data());
    for (size_t k = 0; k < S.size(); ++k) {
        const Eigen::Matrix3d R = best_rotation(S[k]);
        expect_rotation(R, "scalar", static_cast<int>(k));
        expect_rotation(batched[k], "batched", static_cast<int>(k));
        const double best = (svd_rotation(S[k]) * S[k]).trace();
        const double scale = 1e-13 * (1 + S[k].norm());
        EXPECT_NEAR((R * S[k]).trace(), best, scale) << "matrix " << k;
        EXPECT_NEAR((batched[k] * S[k]).trace(), best, scale) << "matrix " << k;
    }
    EXPECT_EQ(best_rotation(Eigen::Matrix3d::Zero()), Eigen::Matrix3d::Identity());
}

TEST(ArapRotation, a_known_rotation_is_recovered) {
    // S = C R0ᵀ for a symmetric positive definite C: the answer is R0 exactly.
    const Eigen::Matrix3d R0 =
        Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    const Eigen::Matrix3d C = Eigen::Vector3d(3, 2, 0.1).asDiagonal();
    EXPECT_LT((best_rotation(C * R0.transpose()) - R0).norm(), 1e-14);
    const Eigen::Matrix3d flat = Eigen::Vector3d(1, 1, 0).asDiagonal();  // a flat one-ring
    EXPECT_LT((best_rotation(flat * R0.transpose()) - R0).norm(), 1e-14);
}

TEST(ArapRotation, a_batch_result_does_not_depend_on_its_neighbours) {
    // The local step cuts the vertices into chunks: the same S must give the same bits in
    // any lane of any batch, next to any other matrices.
    std::mt19937 rng(3);
    std::vector<Eigen::Matrix3d> S;
    for (int k = 0; k < 37; ++k)
        S.push_back(one_ring_covariance(rng, 0.1, k % 3 == 0 ? 1.0 : 0.05));
    S[5] = Eigen::Matrix3d::Zero();
    S[9] = with_singular_values(rng, {1, 1e-12, 0}, true);
    std::vector<Eigen::Matrix3d> all(S.size());
    best_rotations(S.data(), static_cast<int>(S.size()), all.data());
    for (int offset = 0; offset < 4; ++offset) {
        for (int count = 1; offset + count <= static_cast<int>(S.size()); count += 5) {
            std::vector<Eigen::Matrix3d> part(count);
            best_rotations(S.data() + offset, count, part.data());
            for (int k = 0; k < count; ++k)
                ASSERT_EQ(part[k], all[offset + k]) << "offset " << offset << " count " << count;
        }
    }
}
