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

#include "engine/geometry/factorization.h"

namespace lapedit {

struct MinQuadWithFixedData {
    int n = 0;
    std::vector<int> known;    //!< #k known row ids, in the order given to precompute
    std::vector<int> unknown;  //!< #u the others, ascending
    SparseMatrix Q_uk;         //!< #u by #k coupling block, columns in the order of `known`
    Factorization solver;      //!< of Q_uu
};

//! Factors Q_uu for the given known rows (any order, duplicates rejected).
//! \throw InvalidInputException if Q is not square, a known id is out of range or repeated;
//! SolverException if Q_uu is not positive definite (for a Laplacian: a component without a
//! known vertex).
void min_quad_with_fixed_precompute(const SparseMatrix& Q, const std::vector<int>& known,
                                    MinQuadWithFixedData& data,
                                    SolverBackend backend = default_solver_backend());

//! x (#n by d) for the linear term B (#n by d, or empty for zero) and the known values Y
//! (#k by d, rows in the order `known` was given to precompute).
MatrixXd min_quad_with_fixed_solve(const MinQuadWithFixedData& data, const MatrixXd& B,
                                   const MatrixXd& Y);

}  // namespace lapedit
