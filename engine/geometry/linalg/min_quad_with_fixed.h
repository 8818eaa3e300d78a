#pragma once

//! \file Minimize ½ xᵀQx − xᵀb subject to x_k = y_k on a set of known rows (libigl's
//! min_quad_with_fixed): the hard-constraint machinery behind membranes, function
//! interpolation, parameterization, bi-Laplacian and ARAP. Q is #n by #n symmetric positive
//! definite on the unknown rows; the unknown block is factored once in precompute.
//!
//! Sign convention: the linear term is *subtracted* here (− xᵀb, so the minimizer solves Q x = b
//! on the unknowns), whereas libigl's igl::min_quad_with_fixed minimizes ½ xᵀAx + xᵀB (its B
//! enters with a plus, so it solves A x = −B). Passing libigl's B means passing −B here. The
//! callers' right-hand sides (Lᵀδ, ARAP's b, ...) are the b of "Q x = b" as the papers write it.

#include <vector>

#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/linalg/system_correction.h"

namespace lapedit {

struct MinQuadWithFixedData {
    int n = 0;
    //! #k known row ids, in the order given to precompute (or to the last
    //! min_quad_with_fixed_change_known)
    std::vector<int> known;
    std::vector<int> unknown;  //!< #u the others, ascending
    SparseMatrix Q_uk;         //!< #u by #k coupling block, columns in the order of `known`
    //! Of Q_uu for the known rows of precompute (the *factored* ones). After a change of the
    //! known rows, solves go through it and `correction` (system_correction.h).
    Factorization solver;
    SparseMatrix Q;               //!< #n by #n, kept to change the known rows
    std::vector<int> slot;        //!< #n: row's index among the factored unknown rows, or -1
    std::vector<int> position;    //!< #n: row's index in `unknown`, or -1 (after a change)
    SystemCorrection correction;  //!< empty while `known` is the factored set
};

//! Factors Q_uu for the given known rows (any order, duplicates rejected); `sweep_layout` as
//! Factorization's (AutoFrames for a system solved on every frame).
//! \throw InvalidInputException if Q is not square, a known id is out of range or repeated;
//! SolverException if Q_uu is not positive definite (for a Laplacian: a component without a
//! known vertex). Q is kept in `data` (data.Q): pass a matrix built for it by std::move (or a
//! temporary) to keep it without a copy.
void min_quad_with_fixed_precompute(SparseMatrix Q, const std::vector<int>& known,
                                    MinQuadWithFixedData& data,
                                    SolverBackend backend = default_solver_backend(),
                                    SweepLayout sweep_layout = SweepLayout::Auto);

//! x (#n by d) for the linear term B (#n by d, or empty for zero) and the known values Y
//! (#k by d, rows in the order `known` was given to precompute).
MatrixXd min_quad_with_fixed_solve(const MinQuadWithFixedData& data, const MatrixXd& B,
                                   const MatrixXd& Y);

//! Z (#u by d) solving Q_uu Z = R for R #u by d in the order of data.unknown: the factor's
//! solve, plus the correction after a change of the known rows.
//! \throw SolverException if not precomputed; InvalidInputException if R has the wrong rows.
MatrixXd min_quad_with_fixed_solve_unknowns(const MinQuadWithFixedData& data, const MatrixXd& R);

//! Makes `known` (any order, distinct, in range) the known rows without a new factorization:
//! the rows whose state differs from the factored set (and those that differed before) get a
//! low-rank correction (system_correction.h; one solve with a column per newly touched row).
//! Solves then equal those of a precompute with these known rows up to rounding. Returns false,
//! leaving `data` as it was, if more than `max_touched` rows would be touched (precompute
//! again) or nothing was factored.
//! \throw InvalidInputException for a bad id; SolverException if the changed system is
//! singular. `data` is unchanged then.
bool min_quad_with_fixed_change_known(MinQuadWithFixedData& data, const std::vector<int>& known,
                                      int max_touched = kMaxChangedAnchors);

}  // namespace lapedit
