#pragma once

//! \file Discrete mean curvature at the vertices of a triangle mesh.
//!
//! `mean_curvature` is the estimate to use: the cotangent formula of Meyer et al. 2003,
//! H_i = |Σ_j (cot α_ij + cot β_ij)(v_i − v_j)| / (4 A_i) with A_i the mixed Voronoi area,
//! which converges to H = (κ1 + κ2) / 2 (a sphere of radius r gives 1/r, a cylinder 1/(2r)).
//! In terms of laplacian.h: H_i = |(L V)_i| / (2 A_i), L = symmetric_laplacian (cotangent).
//!
//! `naive_mean_curvature` and `laplacian_curvature` are the seed documents' estimates, kept
//! for comparison. They are not curvatures: they scale with the square of the edge length.
//! On a sphere of radius r the umbrella δ_i = v_i − mean_j v_j has normal component exactly
//! (1/k_i) Σ_j |v_i − v_j|² / (2r) (k_i the valence), so on a mesh of edge length h the naive
//! estimate is about H·h²/2 and laplacian_curvature about H·h²/4: halving the edge length
//! roughly quarters them, and scaling a mesh by s scales them by s (where H scales by 1/s).
//! The umbrella δ also has a tangential part where the spacing is uneven, O(h) instead of
//! O(h²) across a kink in the spacing: on an icosphere the naive value varies several-fold over
//! the sphere (largest along the base icosahedron's edges). The cotangent δ has no such drift.
//!
//! Boundary vertices: on the boundary Σ_j w_ij (v_i − v_j) measures the curvature of the
//! boundary curve, not of the surface (it is nonzero on a flat disc), so mean_curvature and
//! signed_mean_curvature return 0 there. Isolated vertices get 0 from every function.

#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

//! Unsigned mean curvature H_i = |Σ_j (cot α_ij + cot β_ij)(v_i − v_j)| / (4 A_i), #V.
//! 0 on boundary vertices (endpoints of an edge with one face) and isolated vertices.
//! A mesh with a zero-area face is mollified (laplacian.h, Mollification).
VectorXd mean_curvature(const Mesh& mesh);

//! mean_curvature with a sign, #V: positive where the mean-curvature normal
//! Σ_j (cot α_ij + cot β_ij)(v_j − v_i) points against the outward (area-weighted, see
//! normals.h) vertex normal, i.e. where the surface is convex: a sphere with outward faces
//! gives +1/r, the same sphere with flipped faces −1/r, a saddle with H = 0 about 0.
//! 0 on boundary and isolated vertices.
//! A mesh with a zero-area face is mollified (laplacian.h, Mollification).
VectorXd signed_mean_curvature(const Mesh& mesh);

//! The first seed document's first attempt, #V: |δ_i| with δ = L·V and L = I − D⁻¹W the
//! normalized umbrella Laplacian (δ_i = v_i − the mean of its neighbours). Applied at every
//! vertex, boundary included. About H·h²/2 for edge length h (see the file comment).
VectorXd naive_mean_curvature(const Mesh& mesh);

//! The second seed document's curvature, #V: |δ_i| / 2 with δ = L·V and L = I − D⁻¹W the
//! normalized Laplacian of the given weights. Uniform weights give naive_mean_curvature / 2.
//! Cotangent weights give exactly A_i H_i / Σ_j w_ij at interior vertices (A_i the mixed
//! Voronoi area), about H·h²/4 on well-shaped meshes. Applied at every vertex.
//! \throw InvalidInputException as normalized_laplacian does (a vertex whose cotangent weights
//! sum to zero or less; a zero-area face is mollified).
VectorXd laplacian_curvature(const Mesh& mesh, Weights weights);

}  // namespace lapedit
