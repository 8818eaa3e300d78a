#pragma once

//! \file Graph geodesics by Dijkstra over edge lengths, and the regions of interest built from
//! them (the second source document's ROI and membrane region).

#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! Shortest edge-path distance from the nearest of `sources` to every vertex (#V);
//! +infinity where unreachable (another component, isolated vertices). On a polygon mesh the
//! paths run between any two corners of a polygon (its sides and diagonals), not along the
//! fan triangulation's edges.
//! \throw InvalidInputException if a source id is out of range or `sources` is empty.
VectorXd dijkstra_distances(const Mesh& mesh, const std::vector<int>& sources);

//! Vertices whose distance from `center` is at most `radius`, ascending.
//! \throw InvalidInputException for an out-of-range center or a radius that is not positive.
std::vector<int> vertices_within(const Mesh& mesh, int center, double radius);

//! A region of interest: the inside vertices and the boundary ring around them.
struct Region {
    std::vector<int> inside;  //!< ascending vertex ids with distance <= radius
    std::vector<int> ring;    //!< ascending ids outside the region adjacent to an inside vertex
};

//! The geodesic disk of `radius` around `center` and its one-ring boundary.
Region geodesic_region(const Mesh& mesh, int center, double radius);

//! The region made of the given vertices (e.g. painted by a brush) and its boundary ring.
Region region_from_vertices(const Mesh& mesh, std::vector<int> vertices);

}  // namespace lapedit
