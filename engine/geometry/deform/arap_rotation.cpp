#include "engine/geometry/deform/arap_rotation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace lapedit {

namespace {

constexpr double kTol = 1e-15;  // columns orthogonal once |b_p·b_q| <= kTol ‖b_p‖ ‖b_q‖
constexpr int kFirst[3] = {0, 0, 1}, kSecond[3] = {1, 2, 2};

// R = V Uᵀ from converged columns b_k = σ_k u_k of S V and the columns v_k of V.
Eigen::Matrix3d rotation_from(const Eigen::Vector3d b[3], const Eigen::Vector3d v[3]) {
    // The two largest singular pairs (σ² = ‖b‖²).
    const double n[3] = {b[0].squaredNorm(), b[1].squaredNorm(), b[2].squaredNorm()};
    const int i1 = n[0] >= n[1] ? (n[0] >= n[2] ? 0 : 2) : (n[1] >= n[2] ? 1 : 2);
    const int i2 = n[(i1 + 1) % 3] >= n[(i1 + 2) % 3] ? (i1 + 1) % 3 : (i1 + 2) % 3;
    const Eigen::Vector3d u1 = b[i1] / std::sqrt(n[i1]);  // n[i1] >= ‖S/largest‖²/3 > 0
    Eigen::Vector3d u2 = b[i2] - u1.dot(b[i2]) * u1;
    const double u2_norm = u2.norm();
    if (u2_norm > 1e-150) {
        u2 /= u2_norm;
    } else {
        // Rank 1: every rotation taking v_1 to u_1 is a maximizer; complete u_1 by the
        // coordinate axis least parallel to it.
        Eigen::Index axis;
        u1.cwiseAbs().minCoeff(&axis);
        u2 = u1.cross(Eigen::Vector3d::Unit(axis)).normalized();
    }
    const Eigen::Vector3d& v1 = v[i1];
    const Eigen::Vector3d& v2 = v[i2];
    return v1 * u1.transpose() + v2 * u2.transpose() + v1.cross(v2) * u1.cross(u2).transpose();
}

// Hestenes sweeps on four matrices at once, lane by lane the same arithmetic as
// best_rotation's but without its convergence tests (a rotation of a converged pair is by an
// angle of rounding size), so the compiler emits packed SSE2/AVX for it.
using Lanes = Eigen::Array4d;
constexpr int kLanes = 4;
// Fixed sweeps per batch: enough for nearly every ARAP covariance; a lane that has not converged
// reruns the scalar iteration.
constexpr int kBatchSweeps = 4;

void rotate_lanes(Lanes bp[3], Lanes bq[3], Lanes vp[3], Lanes vq[3]) {
    const Lanes alpha = bp[0] * bp[0] + bp[1] * bp[1] + bp[2] * bp[2];
    const Lanes beta = bq[0] * bq[0] + bq[1] * bq[1] + bq[2] * bq[2];
    const Lanes gamma = bp[0] * bq[0] + bp[1] * bq[1] + bp[2] * bq[2];
    const Lanes d = beta - alpha;
    const Lanes root = (d * d + 4 * gamma * gamma).sqrt();
    const Lanes den = d + (d >= 0).select(root, -root);
    // den = 0 only when γ = 0 and α = β: nothing to rotate.
    const Lanes t = (den != 0).select(2 * gamma / den, Lanes::Zero());
    const Lanes c = (1 + t * t).sqrt().inverse(), s = c * t;
    for (int r = 0; r < 3; ++r) {
        const Lanes b0 = bp[r], v0 = vp[r];
        bp[r] = c * b0 - s * bq[r];
        bq[r] = s * b0 + c * bq[r];
        vp[r] = c * v0 - s * vq[r];
        vq[r] = s * v0 + c * vq[r];
    }
}

}  // namespace

// One-sided (Hestenes) Jacobi: plane rotations applied from the right, S V = B, until the
// columns of B are orthogonal; then B = U Σ, so u_k = b_k / ‖b_k‖ and σ_k = ‖b_k‖. Unlike an
// eigen solve of SᵀS it never squares the condition number, so it needs no fallback for
// nearly collinear or collapsed one-rings, and every rotation is a few flops on six 3-vectors
// (Eigen's JacobiSVD is two-sided and general; SelfAdjointEigenSolver tridiagonalizes first).
//
// The third pair is not read off B: v_3 = v_1 × v_2 and u_3 = u_1 × u_2 have det +1 on both
// sides, which is exactly the reflection fix (the smallest singular value's sign flipped when
// det S < 0), and a zero σ_3 (a flat one-ring) is never divided by.
Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& S) {
    // The rotation does not depend on the scale of S; scaling to max |S_ij| = 1 keeps the
    // products below from under- or overflowing whatever the mesh's units.
    const double largest = S.cwiseAbs().maxCoeff();
    if (!(largest > 0))
        return Eigen::Matrix3d::Identity();  // no deformed edge: every rotation is as good
    const double inv = 1 / largest;
    Eigen::Vector3d b[3] = {S.col(0) * inv, S.col(1) * inv, S.col(2) * inv};
    Eigen::Vector3d v[3] = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                            Eigen::Vector3d::UnitZ()};

    // Convergence is quadratic: 3 to 5 sweeps on ARAP's covariances; the sweep bound is never
    // reached in practice.
    constexpr int max_sweeps = 16;
    for (int sweep = 0; sweep < max_sweeps; ++sweep) {
        bool rotated = false;
        for (int k = 0; k < 3; ++k) {
            Eigen::Vector3d& bp = b[kFirst[k]];
            Eigen::Vector3d& bq = b[kSecond[k]];
            const double alpha = bp.squaredNorm(), beta = bq.squaredNorm(), gamma = bp.dot(bq);
            if (!(gamma * gamma > kTol * kTol * alpha * beta))
                continue;
            rotated = true;
            // The rotation zeroing b_p·b_q (Golub & Van Loan's symmetric Schur 2 by 2 on the
            // Gram block [α γ; γ β]), the smaller of the two angles that do:
            // t = tan θ = 1 / (ζ + sign(ζ) √(1 + ζ²)) with ζ = (β − α) / 2γ, multiplied out.
            const double d = beta - alpha;
            const double t =
                2 * gamma / (d + std::copysign(std::sqrt(d * d + 4 * gamma * gamma), d));
            const double c = 1 / std::sqrt(1 + t * t), s = c * t;
            const Eigen::Vector3d bp0 = bp;
            bp = c * bp0 - s * bq;
            bq = s * bp0 + c * bq;
            Eigen::Vector3d& vp = v[kFirst[k]];
            Eigen::Vector3d& vq = v[kSecond[k]];
            const Eigen::Vector3d vp0 = vp;
            vp = c * vp0 - s * vq;
            vq = s * vp0 + c * vq;
        }
        if (!rotated)
            break;
    }

    return rotation_from(b, v);
}

void best_rotations(const Eigen::Matrix3d* S, int count, Eigen::Matrix3d* R) {
    for (int base = 0; base < count; base += kLanes) {
        const int lanes = std::min(kLanes, count - base);
        Lanes b[3][3], v[3][3];  // [column][row], one matrix per lane
        Lanes largest = Lanes::Zero();
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r) {
                for (int l = 0; l < kLanes; ++l)
                    b[c][r][l] = l < lanes ? S[base + l](r, c) : 0.0;
                largest = largest.max(b[c][r].abs());
                v[c][r] = c == r ? 1.0 : 0.0;
            }
        }
        const Lanes inv = (largest > 0).select(largest.inverse(), Lanes::Zero());
        for (int c = 0; c < 3; ++c) {
            for (int r = 0; r < 3; ++r)
                b[c][r] *= inv;
        }
        for (int sweep = 0; sweep < kBatchSweeps; ++sweep) {
            for (int k = 0; k < 3; ++k)
                rotate_lanes(b[kFirst[k]], b[kSecond[k]], v[kFirst[k]], v[kSecond[k]]);
        }
        for (int l = 0; l < lanes; ++l) {
            if (!(largest[l] > 0)) {
                R[base + l].setIdentity();
                continue;
            }
            Eigen::Vector3d bl[3], vl[3];
            for (int c = 0; c < 3; ++c) {
                bl[c] = Eigen::Vector3d(b[c][0][l], b[c][1][l], b[c][2][l]);
                vl[c] = Eigen::Vector3d(v[c][0][l], v[c][1][l], v[c][2][l]);
            }
            bool converged = true;
            for (int k = 0; k < 3; ++k) {
                const Eigen::Vector3d& bp = bl[kFirst[k]];
                const Eigen::Vector3d& bq = bl[kSecond[k]];
                const double gamma = bp.dot(bq);
                converged = converged &&
                            !(gamma * gamma > kTol * kTol * bp.squaredNorm() * bq.squaredNorm());
            }
            // Not yet orthogonal after the batch's sweeps: the scalar iteration from the start
            // (a pure function of S either way).
            R[base + l] = converged ? rotation_from(bl, vl) : best_rotation(S[base + l]);
        }
    }
}

}  // namespace lapedit
