#pragma once

//! \file Region constraints: the affine maps of groups and their expansion into per-vertex
//! anchors. The expansion is the semantics every method solves (a group of k vertices gives
//! exactly what k single anchors at A p_j + c give); GL-free, shared by the editor, replay and
//! the tools.

#include <optional>
#include <vector>

#include "engine/edit/document.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! The rest pose a document's groups map: the shape applied as rest, or the mesh's positions.
inline const MatrixXd& document_rest(const Document& doc, const Mesh& mesh) {
    return doc.rest_positions ? *doc.rest_positions : mesh.positions();
}

//! The centroid of `group`'s vertices at the rest positions (#V by 3).
Vector3d group_rest_centroid(const Group& group, const MatrixXd& rest);

//! The affine map "scale, then rotate about `pivot`, then translate":
//! x -> R S (x - pivot) + pivot + translate, R the rotation by `degrees` about `axis`, S the
//! diagonal of `scale`.
//! \throw InvalidInputException when `axis` is (near) zero or a number is not finite.
Affine34d compose_affine(const Vector3d& translate, const Vector3d& axis, double degrees,
                         const Vector3d& scale, const Vector3d& pivot);

//! Applies [A | c] to a point.
inline Vector3d apply_affine(const Affine34d& m, const Vector3d& p) {
    return m.leftCols<3>() * p + m.col(3);
}

//! The affine map [A | c] that best fits `vertices`' rest positions to their `positions`
//! (least squares: Σ_j |A p_j + c − x_j|² least), #V by 3 each. Where the vertices do not fix
//! A (fewer than four, or all in a plane or on a line) the A closest to the identity is taken,
//! so a translated set fits as a translation. Exact for positions that are an affine image.
//! \throw InvalidInputException when `vertices` is empty or an id is out of range.
Affine34d fit_affine(const MatrixXd& rest, const MatrixXd& positions,
                     const std::vector<int>& vertices);

//! `m` (an affine map) followed by `then`: x -> then(m(x)).
Affine34d chain_affine(const Affine34d& m, const Affine34d& then);

//! Every constrained vertex with its target: the single anchors in order, then each group's
//! vertices (in group order, then vertex order) at A p_j + c of the rest positions.
std::vector<Anchor> constraint_anchors(const Document& doc, const MatrixXd& rest);

//! The default colour of the group numbered `id` (a small palette, handles warm, fixed cool).
Eigen::Vector3f default_group_colour(int id, AnchorKind kind);

//! Translation, rotation (axis-angle in degrees) and scale read back from an affine map about
//! `pivot`, for the panel's fields: the polar decomposition A = R S with S symmetric, S's
//! diagonal reported as the scale (exact for a composed map with axis-aligned scale).
struct AffineParts {
    Vector3d translate = Vector3d::Zero();
    Vector3d axis = Vector3d::UnitZ();
    double degrees = 0;
    Vector3d scale = Vector3d::Ones();
};
AffineParts decompose_affine(const Affine34d& m, const Vector3d& pivot);

}  // namespace lapedit
