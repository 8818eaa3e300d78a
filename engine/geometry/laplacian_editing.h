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

#include "engine/geometry/laplacian.h"
#include "engine/geometry/min_quad_with_fixed.h"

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
    SparseMatrix L;             //!< #V by #V normalized Laplacian of the rest pose
    MatrixXd rest;              //!< #V by 3 rest positions
    MatrixXd Lt_delta;          //!< #V by 3, Lᵀ·L·V_rest
    std::vector<int> isolated;  //!< vertices without faces, pinned at their rest positions
    Factorization solver;       //!< of LᵀL + w² SᵀS (+ pins of isolated vertices)
};

//! \throw InvalidInputException for an out-of-range or repeated anchor id, a non-positive or
//! non-finite weight, or a component without an anchor (named, with one of its vertices).
void least_squares_editing_precompute(const Mesh& rest, const std::vector<int>& anchors,
                                      const EditingOptions& options, LeastSquaresEditingData& data);

//! New positions (#V by 3) for the anchor targets T (#a by 3, in the order of `anchors`).
//! \throw InvalidInputException if T has the wrong shape or a non-finite entry.
MatrixXd least_squares_editing_solve(const LeastSquaresEditingData& data, const MatrixXd& T);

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

//! Checks that every connected component with a face holds at least one of `vertices`.
//! \throw InvalidInputException naming `who`, the component and one vertex of it.
void require_anchor_per_component(const Mesh& mesh, const std::vector<int>& vertices,
                                  const char* who);

}  // namespace lapedit
