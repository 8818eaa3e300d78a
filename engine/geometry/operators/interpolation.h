#pragma once

//! \file Harmonic interpolation of per-vertex values (both source documents' "function
//! interpolation", and the machinery behind membranes): known vertices keep their values, every
//! other vertex becomes the weighted average of its neighbours.
//!
//! The seed's square system overwrites the rows of known vertices with identity rows and keeps
//! the rows (I − D⁻¹W)_i of the unknown ones with zero right-hand side. Because the right-hand
//! side of an unknown row is zero, scaling that row by D_ii > 0 does not change its solution set,
//! so the unknown rows are equivalently (D − W)_i x = 0: with x_k = y_k on the known rows, that
//! is (D − W)_uu x_u = −(D − W)_uk y, the stationarity condition of
//! min ½ xᵀ(D − W)x subject to x_k = y_k. So the solve is min_quad_with_fixed with the
//! symmetric Laplacian, whose unknown block is symmetric positive definite for non-negative
//! weights when every connected component has a known vertex (Cholesky, not the seed's QR).
//! Unclamped cotangent weights can be negative on obtuse meshes; the block may then be
//! indefinite and the factorization reports it (clamp the weights).

#include <vector>

#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

//! Everything that depends on which vertices are known, not on their values.
struct HarmonicInterpolationData {
    int num_vertices = 0;
    std::vector<int> known;       //!< #k known vertex ids, in the order given
    MinQuadWithFixedData system;  //!< Q = D − W with `known` fixed (empty when nothing is unknown)
};

//! Factors (D − W)_uu for the known vertex set `known` (any order).
//! \throw InvalidInputException for an out-of-range or repeated id, an empty set, or a connected
//! component (an isolated vertex is one) without a known vertex: the message names the component
//! and one of its vertices. SolverException if the block is not positive definite.
void harmonic_interpolation_precompute(const Mesh& mesh, const std::vector<int>& known,
                                       const WeightOptions& weights,
                                       HarmonicInterpolationData& data,
                                       SolverBackend backend = default_solver_backend());

//! X (#V by d) with X.row(known[i]) == Y.row(i) exactly and harmonic values elsewhere.
//! \throw InvalidInputException if Y is not #k by d or has a non-finite entry.
MatrixXd harmonic_interpolation_solve(const HarmonicInterpolationData& data, const MatrixXd& Y);

//! Interpolates a function given at some vertices: `values` (#V), NaN where unknown. Known
//! values are returned unchanged (bitwise), unknown ones are harmonic.
//! \throw InvalidInputException if values.size() != #V, a value is infinite, no value is known,
//! or a connected component has unknown values but no known one (named).
VectorXd interpolate_function(const Mesh& mesh, const VectorXd& values,
                              const WeightOptions& weights = {});

//! Column-wise interpolate_function for `values` #V by d. Columns with the same unknown pattern
//! share one factorization (one factorization when all columns are known at the same vertices).
//! \throw as interpolate_function, naming the column.
MatrixXd interpolate_functions(const Mesh& mesh, const MatrixXd& values,
                               const WeightOptions& weights = {});

}  // namespace lapedit
