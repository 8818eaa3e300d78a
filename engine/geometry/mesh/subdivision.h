#pragma once

//! \file 1:4 midpoint subdivision: every triangle split into four at its edge midpoints, the
//! positions unchanged otherwise (no smoothing). `lapedit bench` makes the 104K and 416K
//! armadillos from the 26K one this way: the same shape with 4× and 16× the vertices.

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! #V + #E vertices (the original ones first, in order, then one per edge of
//! Topology::edges, in that order) and 4·#F faces, each face's orientation kept.
//! \throw InvalidInputException if the mesh has no faces.
Mesh midpoint_subdivision(const Mesh& mesh);

}  // namespace lapedit
