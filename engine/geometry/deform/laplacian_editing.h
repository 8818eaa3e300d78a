#pragma once

//! \file The seed's Laplacian mesh editing (Sorkine 2005): keep the differential coordinates
//! δ = L·V_rest of the rest pose while anchors pull vertices to targets.
//!
//! Least squares (soft anchors, the seed's formulation): with A = [L; w·S], S selecting the
//! anchors, minimize ‖L V′ − δ‖² + w² Σ_a ‖v′_a − t_a‖², i.e. solve
//! (LᵀL + w² SᵀS) V′ = Lᵀδ + w² SᵀT by a Cholesky factored once per anchor *set*; after the
//! solve the anchors are set exactly to their targets (the seed's step 4, optional).
//! Hard constraints: minimize ‖L V′ − δ‖² with V′_a = t_a exactly (anchors eliminated).
//!
//! Vertices referenced by no face have no Laplacian row; they keep their rest positions, unless
//! anchored: then they go to their targets.
//! Each connected component needs at least one anchor, or the system is singular: precompute
//! says which component has none.

#include <vector>

#include "engine/geometry/linalg/min_quad_with_fixed.h"
#include "engine/geometry/linalg/system_correction.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

struct EditingOptions {
    WeightOptions weights;        //!< cotangent by default, as in `lap`
    double anchor_weight = 1.0;   //!< w, soft anchors only
    bool restore_anchors = true;  //!< soft anchors: snap anchors onto their targets afterwards
    SolverBackend backend = default_solver_backend();
};

//! Everything that depends on the anchor set but not on the targets.
struct LeastSquaresEditingData {
    std::vector<int> anchors;  //!< #a anchored vertex ids, as given
    EditingOptions options;
    MatrixXd rest;              //!< #V by 3 rest positions
    MatrixXd Lt_delta;          //!< #V by 3, Lᵀ·L·V_rest
    std::vector<int> isolated;  //!< vertices without faces, pinned at their rest positions
    Factorization solver;       //!< of LᵀL + w² SᵀS (+ pins of isolated vertices)
    //! The matrix `solver` factors, LᵀL + w² SᵀS (+ pins), L the normalized Laplacian of the
    //! rest pose: kept for the corrections of least_squares_editing_change_anchors.
    SparseMatrix A;
    //! #V: the vertex had an anchor (a w² on the diagonal) when `solver` was factored.
    std::vector<char> factored_anchor;
    //! After least_squares_editing_change_anchors: the correction from the factored anchors to
    //! `anchors` (system_correction.h); empty while they are the factored ones.
    SystemCorrection correction;
};

//! \throw InvalidInputException for an out-of-range or repeated anchor id, a non-positive or
//! non-finite weight, or a component without an anchor (named, with one of its vertices).
void least_squares_editing_precompute(const Mesh& rest, const std::vector<int>& anchors,
                                      const EditingOptions& options, LeastSquaresEditingData& data);

//! New positions (#V by 3) for the anchor targets T (#a by 3, in the order of `anchors`).
//! \throw InvalidInputException if T has the wrong shape or a non-finite entry.
MatrixXd least_squares_editing_solve(const LeastSquaresEditingData& data, const MatrixXd& T);

//! X = (LᵀL + w² SᵀS)⁻¹ B (#V by d) for the current anchors: the factor's solve, plus the
//! correction after least_squares_editing_change_anchors.
MatrixXd least_squares_editing_system_solve(const LeastSquaresEditingData& data, const MatrixXd& B);

//! Makes `anchors` the anchors of `data` without touching the factor: the anchors added and
//! removed since the factorization change the diagonal by ±w², which solves apply by a
//! Sherman–Morrison–Woodbury correction (system_correction.h; one solve with a column per newly
//! changed anchor, no factor update and no simplicial copy). Equal to a precompute with
//! `anchors` up to rounding. Returns false, leaving `data` as it was, if more than `max_touched`
//! vertices changed since the factorization or the isolated vertices' pins would change
//! (precompute instead).
//! \throw InvalidInputException as precompute for bad anchors; SolverException if the changed
//! system is singular. `data` is unchanged then.
bool least_squares_editing_change_anchors(const Mesh& rest, LeastSquaresEditingData& data,
                                          const std::vector<int>& anchors,
                                          int max_touched = kMaxChangedAnchors);

//! Adds a soft anchor at `vertex` without refactoring: a rank-1 update of the factor
//! (A(v,v) += w², Factorization::update_diagonal), milliseconds where a precompute takes
//! seconds. The anchor goes last in data.anchors (its target is the last row of T). Equal, up
//! to rounding, to a precompute with the longer anchor list.
//! \throw InvalidInputException if `vertex` is out of range or already anchored;
//! SolverException if the backend has no rank-1 update (SimplicialLLT). `data` is unchanged
//! then.
void least_squares_editing_add_anchor(LeastSquaresEditingData& data, int vertex);

//! Removes anchor `index` (into data.anchors; the later ones move up) by a rank-1 downdate.
//! \throw InvalidInputException if `index` is out of range or the anchor is the last one of
//! its connected component of `rest` (the system would be singular); SolverException as
//! above. `data` is unchanged then.
void least_squares_editing_remove_anchor(const Mesh& rest, LeastSquaresEditingData& data,
                                         int index);

//! One-shot precompute + solve (tests, batch runs).
MatrixXd least_squares_editing(const Mesh& rest, const std::vector<int>& anchors, const MatrixXd& T,
                               const EditingOptions& options = {});

//! Hard-constrained variant: anchors exactly at their targets, the rest least squares.
struct HardEditingData {
    std::vector<int> anchors;
    MatrixXd Lt_delta;            //!< #V by 3
    MinQuadWithFixedData system;  //!< Q = LᵀL with the anchors (and isolated vertices) known
    MatrixXd rest;
    std::vector<int> isolated;
};

//! \throw as least_squares_editing_precompute.
void hard_editing_precompute(const Mesh& rest, const std::vector<int>& anchors,
                             const EditingOptions& options, HardEditingData& data);
MatrixXd hard_editing_solve(const HardEditingData& data, const MatrixXd& T);

//! Makes `anchors` the anchors of `data` without a new factorization: solves go through the
//! prepared factor and a low-rank correction for the anchors added and released
//! (min_quad_with_fixed_change_known), equal to a precompute with `anchors` up to rounding.
//! Returns false, leaving `data` as it was, if more than `max_touched` vertices changed since
//! the precompute or the isolated vertices' pins would change (precompute instead).
//! \throw InvalidInputException as precompute for bad anchors; SolverException if the changed
//! system is singular. `data` is unchanged then.
bool hard_editing_change_anchors(const Mesh& rest, HardEditingData& data,
                                 const std::vector<int>& anchors,
                                 int max_touched = kMaxChangedAnchors);

//! Checks that every connected component with a face holds at least one of `vertices`.
//! \throw InvalidInputException naming `who`, the component and one vertex of it.
void require_anchor_per_component(const Mesh& mesh, const std::vector<int>& vertices,
                                  const char* who);

}  // namespace lapedit
