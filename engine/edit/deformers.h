#pragma once

//! \file The bridge between the editor's document and engine/geometry's deformation methods:
//! a document's constraint structure as a key, and the SolverFactory that prepares a
//! PreparedSolver for a key (least squares, hard, ROI, bi-Laplacian, ARAP).

#include <memory>
#include <string>

#include "engine/edit/editor_state.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh.h"

namespace lapedit {

//! The structure of `doc`'s deformation as a canonical JSON string: method, weights, flags,
//! anchor ids and kinds, ROI. Equal keys share a factorization.
std::string structure_key(const Document& doc);

//! #anchors by 3 targets of `doc`, in anchor order.
MatrixXd anchor_targets(const Document& doc);

//! Prepares solvers for structure keys over one rest mesh.
std::unique_ptr<SolverFactory> make_deformer_factory(std::shared_ptr<const Mesh> rest);

}  // namespace lapedit
