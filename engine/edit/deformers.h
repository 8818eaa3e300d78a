#pragma once

//! \file The bridge between the editor's document and engine/geometry's deformation methods:
//! a document's constraint structure as a key, and the SolverFactory that prepares a
//! PreparedSolver for a key (least squares, hard, ROI, bi-Laplacian, ARAP).

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "engine/edit/editor_state.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh.h"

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

//! The structure of `doc`'s deformation as a canonical JSON string: method, weights, flags,
//! anchor ids and kinds, ROI, the rest pose's id if a shape was applied as rest. Equal keys
//! share a factorization.
std::string structure_key(const Document& doc);

//! #anchors by 3 targets of `doc`, in anchor order.
MatrixXd anchor_targets(const Document& doc);

//! Prepares solvers for structure keys over one rest mesh (its positions replaced by
//! `poses`' entry when the key names a rest pose).
std::unique_ptr<SolverFactory> make_deformer_factory(
    std::shared_ptr<const Mesh> rest, std::shared_ptr<const RestPoses> poses = nullptr);

}  // namespace lapedit
