#pragma once

//! \file The bridge between the editor's document and the editing methods
//! (engine/edit/editing_methods.h): a document's structure key, its targets, the shapes applied
//! as rest poses, and the SolverFactory the SolveService prepares solvers with.

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "engine/edit/document.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! Shapes applied as the rest pose (`apply_shape_as_rest`), by their id (rest_pose_id): what the
//! factory prepares a key with a "rest" id on. Shared by the Editor (which adds) and the
//! factory (which reads on the worker thread). Entries stay: undo may come back to them.
class RestPoses {
public:
    void add(const std::string& id, std::shared_ptr<const MatrixXd> positions);
    //! nullptr if unknown.
    std::shared_ptr<const MatrixXd> find(const std::string& id) const;

private:
    mutable std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const MatrixXd>> poses_;
};

//! A content hash of #V by 3 positions (16 hex digits): the id of a rest pose.
std::string rest_pose_id(const MatrixXd& positions);

//! The structure of `doc`'s deformation: what the precompute of its method reads
//! (make_structure_key) over the constrained ids (single anchors, then the groups' vertices),
//! plus the rest pose's id if a shape was applied as rest.
StructureKey structure_key(const Document& doc);

//! The constrained vertices of `doc` (single anchors and every group's vertices, as
//! structure_key orders them) outside its region of interest: what the Deformation panel and
//! the solve's error both count.
AnchorsOutsideRoi anchors_outside_roi(const Document& doc);

//! #constrained by 3 targets of `doc` in structure_key's order: the anchors' targets, then
//! each group's A p_j + c of the rest positions `rest` (#V by 3).
MatrixXd anchor_targets(const Document& doc, const MatrixXd& rest);

//! Prepares solvers for structure keys over one rest mesh (its positions replaced by
//! `poses`' entry when the key names a rest pose): prepare_editing, plus the residual of every
//! solve. The residual's operator (the normalized Laplacian of the rest shape and its δ) is
//! built once per rest shape and weights and shared by the structures prepared from it; its
//! analyse() (SolverFactory) builds it too, after the analysis, so the first anchor's
//! preparation after a mesh opens assembles, factors and builds its basis, nothing more.
std::unique_ptr<SolverFactory> make_deformer_factory(
    std::shared_ptr<const Mesh> rest, std::shared_ptr<const RestPoses> poses = nullptr);

//! How many residual operators `factory` has built; -1 if make_deformer_factory did not make
//! it. For tests: a preparation that finds the one made at open builds none.
int residual_operator_builds(const SolverFactory& factory);

}  // namespace lapedit
