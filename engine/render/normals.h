#pragma once

//! \file Per-vertex normals for shading, cheap enough to recompute every frame of a drag.

#include "engine/geometry/core/types.h"

namespace lapedit {

//! Area-weighted vertex normals: the normalized sum of the (unnormalized) face normals
//! (p1 - p0) x (p2 - p0) around each vertex. One pass over the faces, no allocation when N
//! already has the right size.
//! V  #V by 3 positions, F  #F by 3 faces, N  #V by 3 output (resized if needed).
//! A vertex with no face of nonzero area gets (0, 0, 1).
void compute_vertex_normals(const MatrixXd& V, const MatrixXi& F, MatrixXd& N);

}  // namespace lapedit
