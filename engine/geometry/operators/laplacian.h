#pragma once

#include <string>
#include <vector>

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
//!
//! Every form is assembled in one pass over the faces (cotangent) or the edges (uniform) into
//! triplets, summed by setFromTriplets. The off-diagonal pattern is exactly the edge set (for a
//! polygon mesh's polygon operators: every corner pair of a polygon, or its sides for uniform
//! weights; see PolygonOperator): a
//! weight that sums to 0 (the diagonals of a right isosceles grid) stays as an explicit zero,
//! so the pattern depends on the connectivity only. The forms with a diagonal store it for
//! every vertex that has an edge.
//! A face has "zero area" when twice its area is at most 1e-13 times its longest edge squared
//! (zero up to the rounding of the cross product); a mesh with such a face is mollified
//! (Mollification below) instead of refused.

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

enum class Weights { Uniform, Cotangent };

//! How the operators treat the polygons of a polygon mesh (Mesh::has_polygons(); a triangle
//! mesh ignores it and takes the triangle path, bit for bit).
//! - Polygon: the polygon Laplacian of Bunge, Herholz, Kazhdan and Botsch, "Polygon Laplacian
//!   Made Simple" (Eurographics 2020). Each polygon of more than three corners gets a virtual
//!   vertex x = Σ w_i x_i (Σ w_i = 1), the point minimizing the sum of squared areas of the
//!   triangles (x, x_i, x_i+1), with the least-norm weights w that give it; P prolongs corner
//!   values to the corners and the virtual vertices (identity, plus the row w per polygon), and
//!   the operators are L = Pᵀ L_fan P and M = lumped Pᵀ M_fan P over that refined fan. A
//!   triangle is its own cotangent element. L couples every pair of corners of a polygon (its
//!   diagonals too) and reproduces linear functions on planar polygons. Uniform (umbrella)
//!   weights are 1 on the polygon edges, never on a diagonal. No mollification: a fan triangle
//!   of zero area adds nothing.
//! - Fan: the triangle operators of the mesh's fan triangulation (Mesh::faces()).
enum class PolygonOperator { Polygon, Fan };

//! Human-readable name: "polygon" / "fan".
const char* to_string(PolygonOperator op);

//! Options of the weight computation.
struct WeightOptions {
    Weights weights = Weights::Cotangent;
    //! Clamp each cotangent weight from below at `clamp_min` (off by default). The summed edge
    //! weight w_ij is clamped, not the two half-terms; uniform weights are never clamped.
    bool clamp = false;
    double clamp_min = 0.0;
    //! A polygon mesh's operators (ignored for a triangle mesh).
    PolygonOperator polygons = PolygonOperator::Polygon;
};

//! The virtual vertex of a polygon (Bunge et al. 2020): the affine weights w (n, Σ w = 1) of
//! its corners (`corners`, n by 3, n >= 3) whose point x = Σ w_i x_i minimizes the sum of the
//! squared areas of the fan triangles (x, x_i, x_i+1), the least-norm weights that give it. The
//! corners are taken relative to their centroid; corners on one line give the centroid.
VectorXd virtual_vertex_weights(const MatrixXd& corners);

//! The polygon Laplacian of one polygon (corners n by 3, n >= 3), n by n in the D − W form:
//! Pᵀ L_fan P over the fan around its virtual vertex, for triangles too (where it equals the
//! triangle's cotangent matrix up to rounding; the operators above use the triangle's own).
MatrixXd polygon_laplacian_element(const MatrixXd& corners);

//! Intrinsic mollification (Sharp & Crane 2020, "A Laplacian for Nonmanifold Triangle
//! Meshes", §4.5), used automatically when a mesh has a degenerate face (zero area up to
//! rounding: |a×b| <= 1e-13 · (longest edge)²): every edge length is lengthened by the same ε,
//! the least value for which every face satisfies each triangle inequality with the margin
//! δ = kMollifyMargin · (mean edge length), and cotangent weights, cotangents and areas are
//! computed from those lengths alone (Heron's formula, the law of cosines). A mesh without a
//! degenerate face never takes this path: its results stay bitwise the same.
inline constexpr double kMollifyMargin = 1e-5;

//! What mollification does to a mesh (docs/robustness.md).
struct Mollification {
    int degenerate_faces = 0;  //!< faces of zero area; 0 = not mollified
    double epsilon = 0;        //!< added to every edge length (0 when not mollified)
    double delta = 0;          //!< the triangle-inequality margin it ensures
    bool applied() const { return degenerate_faces > 0; }
};

//! Whether (and by how much) the cotangent operators below mollify `mesh`.
Mollification mollification(const Mesh& mesh);

//! "3 degenerate faces: cotangent weights and areas from edge lengths mollified by 1.2e-05
//! (Sharp & Crane 2020)", or "" when the mesh has none. For front ends to show as a note.
std::string mollification_note(const Mesh& mesh);

//! Every note for front ends to show about `mesh`: what its reader dropped or ignored
//! (Mesh::read_notes()), then the mollification note, if any.
std::vector<std::string> mesh_notes(const Mesh& mesh);

//! Human-readable name: "uniform" / "cotangent".
const char* to_string(Weights weights);

//! Symmetric weight matrix W (#V by #V, zero diagonal). With cotangent weights, a mesh with a
//! degenerate face is mollified (see Mollification).
SparseMatrix weight_matrix(const Mesh& mesh, const WeightOptions& options = {});

//! D − W (mollified as weight_matrix).
SparseMatrix symmetric_laplacian(const Mesh& mesh, const WeightOptions& options = {});

//! I − D⁻¹W (1 on the diagonal). An isolated vertex's row is all zero, its diagonal included.
//! A vertex's cotangent weights always sum to a positive value, even when some are negative:
//! each incident face adds (cot β + cot γ) / 2 = sin α / (2 sin β sin γ) > 0, α its angle at
//! the vertex, and clamping only raises weights. The check is a guard against rounding.
//! With cotangent weights a mesh with a degenerate face is mollified (see Mollification).
//! \throw InvalidInputException if a vertex's weights sum to zero or less (the message names
//! the vertex).
SparseMatrix normalized_laplacian(const Mesh& mesh, const WeightOptions& options = {});

//! Cotangents of the three corner angles of each face: #F by 3, column k the angle at corner k.
//! cot = (a·b) / |a×b| with a, b the two edges leaving the corner; for a mesh with a degenerate
//! face, (b² + c² − a²) / 4A from the mollified lengths (see Mollification).
MatrixXd face_cotangents(const Mesh& mesh);

//! Area of each face, #F (from the mollified lengths for a mesh with a degenerate face).
VectorXd face_areas(const Mesh& mesh);

enum class MassType { Barycentric, MixedVoronoi };

//! Per-vertex area (#V): a third of the incident faces' areas (barycentric), or the mixed
//! Voronoi area of Meyer et al. 2003 (Voronoi region for non-obtuse triangles, half / quarter
//! of the area at the obtuse / other corners of obtuse ones). Both sum to the total area.
//! A mesh with a degenerate face is mollified (see Mollification), so every face has an area
//! to share. Right triangles take the Voronoi branch (the circumcentre is on the hypotenuse).
//! A polygon mesh with PolygonOperator::Polygon: the lumped Pᵀ M_fan P, i.e. each corner's share
//! of its polygon's refined fan plus w_i times the virtual vertex's share (`type` gives the
//! shares of each fan triangle); a triangle of a mixed mesh gives its shares as above.
VectorXd vertex_areas(const Mesh& mesh, MassType type = MassType::MixedVoronoi,
                      PolygonOperator polygons = PolygonOperator::Polygon);

//! Diagonal mass matrix diag(vertex_areas). Isolated vertices get mass 0.
SparseMatrix mass_matrix(const Mesh& mesh, MassType type = MassType::MixedVoronoi,
                         PolygonOperator polygons = PolygonOperator::Polygon);

}  // namespace lapedit
