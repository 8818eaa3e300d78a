#pragma once

//! \file Vertex selections over a mesh's connectivity: grow or shrink by one ring, the
//! connected part, the inverse, and combining a picked set with the current selection.
//! Selections are ascending vertex ids without duplicates (as the `select` command stores them).
//! A vertex's neighbours are the Topology's; on a polygon mesh every other corner of the
//! polygons around it (both diagonal corners of a quad, not the fan's one diagonal).

#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! How a picked set changes the selection: replace it, add to it, take from it.
enum class SelectOp { Set, Add, Remove };

//! The selection after picking `ids` with `op` (both ascending or not; the result ascending).
std::vector<int> combine_selection(const std::vector<int>& selection, std::vector<int> ids,
                                   SelectOp op);

//! `selection` and every neighbour of it: one ring more.
std::vector<int> grow_selection(const Mesh& mesh, const std::vector<int>& selection);

//! `selection` without the vertices that have a neighbour outside it: one ring less.
std::vector<int> shrink_selection(const Mesh& mesh, const std::vector<int>& selection);

//! The vertices of `region` reached from `seeds` through edges inside `region` (an empty region
//! is the whole mesh: the seeds' connected components). Seeds outside the region reach nothing.
std::vector<int> connected_part(const Mesh& mesh, const std::vector<int>& region,
                                const std::vector<int>& seeds);

//! Every vertex not in `selection`.
std::vector<int> invert_selection(const Mesh& mesh, const std::vector<int>& selection);

}  // namespace lapedit
