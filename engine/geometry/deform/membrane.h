#pragma once

//! \file Membrane surfaces (the first source document's "soap film over fixed vertices", and the
//! second's membrane over a Dijkstra region): fixed vertices stay at their given positions, the
//! Laplacian coordinates of all others are set to zero, so each free vertex is the weighted
//! average of its neighbours. That is harmonic interpolation of the positions
//! (interpolation.h, which explains why the symmetric D − W gives the seed's solution), so every
//! free vertex lies in the convex hull of the fixed ones for non-negative weights.
//!
//! Vertices referenced by no face have no neighbours to average: they keep their positions.

#include <span>
#include <string>
#include <vector>

#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

//! A membrane together with the vertices it held fixed, for display (`-membraneColor`: fixed
//! red, interpolated yellow).
struct MembraneResult {
    MatrixXd positions;             //!< #V by 3
    std::vector<int> fixed;         //!< ascending ids held at their positions (incl. isolated)
    std::vector<int> interpolated;  //!< ascending ids solved for (the complement of `fixed`)
};

//! Number of vertices the seed's `-membrane` fixes when no anchor is given.
inline constexpr int kDefaultMembraneSamples = 100;

//! Why no membrane goes through `fixed` on `mesh`, "" when one does: "no fixed
//! vertex given", or a connected component with faces holding exactly one fixed vertex. That
//! one is refused rather than solved: every vertex of the component is the average of its
//! neighbours and one of them is fixed, so the whole component collapses onto that vertex, a
//! result nobody asks for. A component holding none is require_anchor_per_component's
//! error, and out-of-range ids check_vertex_ids', left to them. The message names the component and
//! the vertex; it carries no function name (the callers prefix theirs: membrane, membrane_sampled,
//! the editor's `membrane` command through engine/edit/operations.h, and so `lap -membrane`).
std::string membrane_fixed_refusal(const Mesh& mesh, std::span<const int> fixed);

//! Membrane through `fixed` (#f ids, any order) placed at `fixed_positions` (#f by 3). Rows
//! fixed[i] of the result equal fixed_positions.row(i) exactly.
//! \throw InvalidInputException for no fixed vertex, an out-of-range or repeated id, positions
//! of the wrong shape or not finite, a component without a fixed vertex (named), or one with a
//! single fixed vertex (membrane_fixed_refusal).
MatrixXd membrane(const Mesh& mesh, const std::vector<int>& fixed, const MatrixXd& fixed_positions,
                  const WeightOptions& weights = {});

//! `count` distinct vertex ids drawn uniformly at random, ascending. Deterministic for a seed on
//! every platform: std::mt19937 (whose output the standard fixes) with lapedit's own unbiased
//! mapping to a range (std::uniform_int_distribution differs between standard libraries).
//! count >= #V gives every vertex.
//! \throw InvalidInputException if count is negative.
std::vector<int> sample_vertices(const Mesh& mesh, int count, unsigned seed);

//! The seed's `-membrane` without anchors: `count` random vertices fixed where they are.
//! \throw InvalidInputException as membrane, e.g. when a component got no sample or only one.
MembraneResult membrane_sampled(const Mesh& mesh, int count, unsigned seed,
                                const WeightOptions& weights = {});

//! The second document's membrane over a region: the geodesic disk of `radius` around `center`
//! (geodesic_region) is solved harmonic while its boundary ring, and every vertex beyond it,
//! stays where it is.
//! \throw InvalidInputException for an out-of-range center, a non-positive radius, or a disk that
//! covers a whole connected component (then nothing holds it).
MembraneResult membrane_in_region(const Mesh& mesh, int center, double radius,
                                  const WeightOptions& weights = {});

}  // namespace lapedit
