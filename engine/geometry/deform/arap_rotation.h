#pragma once

//! \file The local step's kernel: the rotation nearest to a 3 by 3 covariance, ARAP's
//! Procrustes problem, computed by a one-sided Jacobi SVD written out for the fixed 3 by 3 case
//! (faster than Eigen's general decompositions: docs/performance.md, "ARAP re-run after the
//! local and global step work"; as accurate as JacobiSVD: tests/unit/test_arap_rotation.cpp).

#include <Eigen/Core>

namespace lapedit {

//! The rotation R (det +1) maximizing tr(R S), i.e. minimizing Σ_k w_k ‖e′_k − R e_k‖² for the
//! covariance S = Σ_k w_k e_k e′_kᵀ: R = V Uᵀ from the SVD S = U Σ Vᵀ, with the sign of the
//! smallest singular pair flipped when det S < 0 (the best rotation, never a reflection).
//!
//! When the maximizer is not unique (rank S ≤ 1, or det S < 0 with the two smallest singular
//! values equal), one of the maximizers; S = 0 gives the identity. A pure function of S: the
//! same S gives the same bits, whatever thread or call history.
Eigen::Matrix3d best_rotation(const Eigen::Matrix3d& S);

//! best_rotation of `count` covariances S[0 .. count) into R[0 .. count), four at a time in
//! SIMD lanes (what the local step calls). R[k] depends on S[k] alone, not on its batch: the
//! same S gives the same bits wherever it stands. Equal to best_rotation up to rounding.
void best_rotations(const Eigen::Matrix3d* S, int count, Eigen::Matrix3d* R);

}  // namespace lapedit
