#pragma once

//! \file Laplacian operators over a triangle mesh, as free functions returning sparse matrices.
//!
//! Conventions (the seed documents' and Sorkine 2005's):
//! - W is the symmetric #V by #V weight matrix with zero diagonal: w_ij = 1 (uniform) or
//!   w_ij = (cot α_ij + cot β_ij) / 2 (cotangent), α and β the angles opposite edge ij; an
//!   edge on the boundary has one term. Cotangent weights are not clamped unless asked:
//!   they may be negative on obtuse triangles.
//! - symmetric form L = D − W with D = diag(Σ_j w_ij): symmetric positive semi-definite for
//!   non-negative weights, L·1 = 0. Used for spectra, membranes, interpolation, ARAP.
//! - normalized form L = I − D⁻¹W: 1 on the diagonal, −w_ij / Σ_k w_ik off it; the seed's
//!   δ = L·V. Not symmetric. Used by the seed's least-squares editing.
//! An isolated vertex (no incident face) gets an all-zero row and column in every form.

#include "engine/geometry/mesh.h"

namespace lapedit {

enum class Weights { Uniform, Cotangent };

//! Options of the weight computation.
struct WeightOptions {
    Weights weights = Weights::Cotangent;
    //! Clamp each cotangent weight from below at `clamp_min` (off by default).
    bool clamp = false;
    double clamp_min = 0.0;
};

//! Human-readable name: "uniform" / "cotangent".
const char* to_string(Weights weights);

//! Symmetric weight matrix W (#V by #V, zero diagonal).
//! \throw InvalidInputException if a face has zero area and cotangent weights are asked for
//! (the message names the face).
SparseMatrix weight_matrix(const Mesh& mesh, const WeightOptions& options = {});

//! D − W.
SparseMatrix symmetric_laplacian(const Mesh& mesh, const WeightOptions& options = {});

//! I − D⁻¹W (1 on the diagonal).
//! \throw InvalidInputException if a vertex's weights sum to zero or less (possible with
//! unclamped cotangent weights on badly shaped meshes; the message names the vertex).
SparseMatrix normalized_laplacian(const Mesh& mesh, const WeightOptions& options = {});

//! Cotangents of the three corner angles of each face: #F by 3, column k the angle at corner k.
MatrixXd face_cotangents(const Mesh& mesh);

//! Area of each face, #F.
VectorXd face_areas(const Mesh& mesh);

enum class MassType { Barycentric, MixedVoronoi };

//! Per-vertex area (#V): a third of the incident faces' areas (barycentric), or the mixed
//! Voronoi area of Meyer et al. 2003 (Voronoi region for non-obtuse triangles, half / quarter
//! of the area at the obtuse / other corners of obtuse ones). Both sum to the total area.
VectorXd vertex_areas(const Mesh& mesh, MassType type = MassType::MixedVoronoi);

//! Diagonal mass matrix diag(vertex_areas). Isolated vertices get mass 0.
SparseMatrix mass_matrix(const Mesh& mesh, MassType type = MassType::MixedVoronoi);

}  // namespace lapedit
