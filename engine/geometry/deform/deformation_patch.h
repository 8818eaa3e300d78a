#pragma once

//! \file What the bi-Laplacian and ARAP deformations have in common, so `lap` and the editor
//! can treat them alike: the constraint structure, and the region a method solves over (the
//! region of interest plus the rings of fixed vertices around it). The method names
//! (DeformationMethod) live with the editor's settings, engine/edit/document.h.
//!
//! Every method takes the same constraint structure:
//! - `handles`  #h constrained vertex ids; each solve gives one target per handle, in this order.
//!   A vertex that should stay where it is is a handle whose target is its rest position.
//! - `roi`      the vertices that may move (a set: order and repetition do not matter), e.g.
//!   `vertices_within(mesh, center, radius)` for `lap -roi centerID radius`. Empty means the
//!   whole mesh. Every vertex outside the ROI keeps its rest position exactly, without a target.
//! Vertices referenced by no face never move unless they are handles.

#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! The vertices a deformation solves over, in local numbering: the ROI first (ascending ids),
//! then each ring of fixed vertices around it (ring r = vertices outside the ROI at graph
//! distance r from it, ascending). With no ROI the patch is the whole mesh and has no rings.
struct DeformationPatch {
    std::vector<int> vertices;  //!< local -> global vertex id
    //! layer_end[0] = #ROI; layer_end[r] = end of ring r in `vertices`.
    std::vector<int> layer_end;
    std::vector<int> local;  //!< #V global -> local id, -1 outside the patch
    bool whole_mesh = false;

    int roi_size() const { return layer_end.front(); }
    int size() const { return static_cast<int>(vertices.size()); }
};

//! Checks a constraint structure (see the file comment) and builds its patch with `rings` rings
//! of fixed vertices around the ROI.
//! \throw InvalidInputException naming `who` for an out-of-range or repeated handle, an
//! out-of-range ROI vertex, a handle outside a non-empty ROI, or a connected component that
//! would have no fixed vertex (no handle and no vertex outside the ROI: the system is singular).
DeformationPatch make_deformation_patch(const Mesh& mesh, const std::vector<int>& handles,
                                        const std::vector<int>& roi, int rings, const char* who);

//! Whether `handles` keep `patch` (built with `rings` rings): checks them as
//! make_deformation_patch does (and throws as it does), then compares the vertices. A handle
//! change that keeps the patch can be a correction of the prepared system; one that does not
//! needs a precompute.
bool deformation_patch_unchanged(const Mesh& mesh, const DeformationPatch& patch,
                                 const std::vector<int>& handles, int rings, const char* who);

//! Checks a solve's targets: #h by 3 and finite.
//! \throw InvalidInputException naming `who` and the shape found.
void check_deformation_targets(const MatrixXd& targets, size_t num_handles, const char* who);

}  // namespace lapedit
