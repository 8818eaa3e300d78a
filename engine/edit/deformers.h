#pragma once

//! \file The bridge between the editor's document and the editing methods
//! (engine/edit/editing_methods.h): a document's structure key, its targets and solve values,
//! and the SolverFactory the SolveService prepares solvers with.

#include <memory>

#include "engine/edit/document.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh.h"

namespace lapedit {

//! The structure of `doc`'s deformation: what the precompute of its method reads.
StructureKey structure_key(const Document& doc);

//! #anchors by 3 targets of `doc`, in anchor order.
MatrixXd anchor_targets(const Document& doc);

//! Prepares solvers for structure keys over one rest mesh (prepare_editing, plus the residual
//! of every solve).
std::unique_ptr<SolverFactory> make_deformer_factory(std::shared_ptr<const Mesh> rest);

}  // namespace lapedit
