#pragma once

//! \file Solving a system whose constrained rows changed through the factor of the original one:
//! a low-rank, exact correction instead of a new factorization.
//!
//! The base: a symmetric matrix Q (#n by #n) whose *free* rows U are factored (A = Q_UU) and
//! whose other rows K are *known* (held at given values, min_quad_with_fixed), or with every
//! row free (least squares: A = Q). The changed system differs on a few *touched* rows v, each
//! now either
//! - known: x_v = y_v (a hard anchor added at a free row, or a released one held again), or
//! - free: (Q x)_v + s_v x_v = b_v (a known row released, or a free row whose diagonal moved
//!   by s_v: a soft anchor added, s = +w², or removed, s = −w²).
//! Each touched row has one response column w_v: for a base-free row A⁻¹e_v (on U, 0 on K),
//! for a base-known row the response to a unit value there (1 at v, −A⁻¹Q_Uv on U). Every
//! solution of the changed system is a base solution plus a combination of these columns, and
//! the combination is fixed by the touched rows' conditions: a #t by #t dense (capacitance)
//! system C c = values − F(x), F the conditions' left-hand sides. So a solve of the changed
//! system is one base solve plus a dense #n by #t product, and the correction costs one
//! #t-column solve to build (the bordered / Schur-complement form of the change, the
//! Sherman–Morrison–Woodbury formula for the diagonal ones).
//!
//! Touched rows stay touched (their columns are kept) when they return to their base state,
//! with the base condition: the correction then changes nothing there, and any vector of
//! "base solution + columns of the previous correction" is a valid input of the next one,
//! which is what lets a caller update a solution (a handle basis column) instead of solving
//! again.

#include <cstdint>
#include <vector>

#include <Eigen/LU>

#include "engine/geometry/linalg/factorization.h"

namespace lapedit {

//! The most anchors that may change since a structure's factorization before a change
//! prepares anew: beyond it the correction's dense part nears the cost of a sweep. The
//! `*_change_anchors` functions take it as their default bound; the SolveService and the bench
//! use it.
inline constexpr int kMaxChangedAnchors = 32;

//! The factored base system (see the file comment); the references must outlive the use.
struct CorrectionBase {
    const SparseMatrix& Q;  //!< #n by #n, both triangles
    //! #n: index of each row among the factored (free) rows, -1 for a row the base holds
    //! known; null: every row free, in order (A = Q).
    const std::vector<int>* slot;
    const Factorization& solver;  //!< of Q on the free rows, in slot order
};

//! The correction of one changed system.
struct SystemCorrection {
    std::vector<int> rows;      //!< #t touched rows, in the order they were first touched
    std::vector<char> known;    //!< #t: the row is now known (else free)
    std::vector<double> shift;  //!< #t: free rows: s_v added to Q(v, v); 0 for known rows
    //! #d indices into `rows`, ascending: the touched rows whose state differs from the
    //! correction this one was built from (rows it did not have included), every row when it
    //! was built from none. A solution of that previous system misses only these conditions.
    std::vector<int> changed;
    MatrixXd W;          //!< #n by #t response columns, each scaled to a unit maximum
    MatrixXd C;          //!< #t by #t conditions of the columns (rows scaled by row_scale)
    VectorXd row_scale;  //!< #t
    Eigen::PartialPivLU<MatrixXd> lu;  //!< of C

    bool empty() const { return rows.empty(); }
    int size() const { return static_cast<int>(rows.size()); }
};

//! The correction for touched `rows` (distinct, in range) with their new states `known` and
//! `shift` (#t each). Columns of rows that `previous` (may be null) already has are taken from
//! it, the others cost one multi-column solve.
//! \throw InvalidInputException for mismatched sizes or a row out of range or repeated;
//! SolverException if the changed system is singular (C is, to 1e-13 in its reciprocal
//! condition number).
SystemCorrection system_correction_build(const CorrectionBase& base, const std::vector<int>& rows,
                                         const std::vector<char>& known,
                                         const std::vector<double>& shift,
                                         const SystemCorrection* previous = nullptr);

//! As system_correction_build from `previous`, taking its response columns instead of copying
//! them when its rows are the first of `rows` (as the `*_change_anchors` functions give them):
//! on success `previous` has lost its columns (W is empty), on an exception it is as it was.
//! The columns and the result are those of system_correction_build.
SystemCorrection system_correction_extend(const CorrectionBase& base, const std::vector<int>& rows,
                                          const std::vector<char>& known,
                                          const std::vector<double>& shift,
                                          SystemCorrection& previous);

//! Turns X (#n by d) into the solution of the changed system: X must be a solution of the base
//! system (its free rows' equations hold, its known rows hold the values the changed system
//! keeps there) or such a solution plus columns of the correction it came from. `values`
//! (#t by d): for each touched row its value if it is now known, its right-hand side b_v if it
//! is free.
//! \throw InvalidInputException for mismatched shapes.
void system_correction_apply(const CorrectionBase& base, const SystemCorrection& correction,
                             const MatrixXd& values, MatrixXd& X);

//! The response of the changed system to its changed rows (SystemCorrection::changed): the
//! #n by #d columns W C⁻¹ E_d, one per changed row. What system_correction_apply_changed adds.
MatrixXd system_correction_changed_response(const SystemCorrection& correction);

//! Turns X (#n by d), a solution of the system `correction` was built from (`previous` of
//! system_correction_build: every touched row's condition holds there, with the values the
//! changed system keeps, except on the changed rows), into a solution of the changed system:
//! X += Z · (values − F(X)) over the changed rows only, O(#n · #d) per column where
//! system_correction_apply is O(#n · #t). `Z` from system_correction_changed_response;
//! `values` (#d by d) as system_correction_apply's for the changed rows, in their order.
//! Equal to system_correction_apply up to rounding (it leaves the previous system's own
//! rounding on the other rows as it was).
//! \throw InvalidInputException for mismatched shapes.
void system_correction_apply_changed(const CorrectionBase& base, const SystemCorrection& correction,
                                     const MatrixXd& Z, const MatrixXd& values, MatrixXd& X);

//! Bytes of the correction's dense parts.
std::int64_t system_correction_bytes(const SystemCorrection& correction);

//! The corrections' work in this process so far (every thread), for tests that check that a
//! change of the anchors reuses what came before, by counting rather than timing.
struct CorrectionWork {
    std::int64_t solved_columns = 0;   //!< response columns solved (system_correction_build)
    std::int64_t full_columns = 0;     //!< columns through system_correction_apply (#n · #t each)
    std::int64_t changed_columns = 0;  //!< through system_correction_apply_changed (#n · #d each)
};
CorrectionWork correction_work();

}  // namespace lapedit
