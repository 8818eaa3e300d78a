#pragma once

//! \file Face and vertex normals of a triangle mesh.

#include "engine/geometry/mesh.h"

namespace lapedit {

//! Unit normal of each face, #F by 3, following the counter-clockwise orientation of F
//! ((v1 − v0) × (v2 − v0), normalized). A face whose cross product is exactly zero gets a
//! zero row.
MatrixXd face_normals(const Mesh& mesh);

//! Area-weighted vertex normals, #V by 3: the sum of the incident faces' (v1 − v0) × (v2 − v0)
//! (twice area times unit normal), normalized. Isolated vertices, and vertices whose weighted
//! normals cancel exactly, get a zero row.
MatrixXd vertex_normals(const Mesh& mesh);

//! vertex_normals of the mesh's faces at other `positions` (#V by 3), bitwise the same as
//! building a Mesh with them, without copying the mesh: what a drag frame computes.
//! \throw InvalidInputException if positions is not #V by 3.
MatrixXd vertex_normals(const Mesh& mesh, const MatrixXd& positions);

}  // namespace lapedit
