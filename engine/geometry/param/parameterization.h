#pragma once

//! \file 2D parameterizations of a triangle mesh: the first write-up's square cut (umbrella
//! weights, four vertices pinned to the unit square), harmonic maps (Tutte / cotangent) onto a
//! square or a circle, and least-squares conformal maps (Lévy et al. 2002).
//!
//! Every method maps a disk-like set of faces: the mesh minus a cut. The cut is
//! - square cut: the two faces on one edge (v1, v2); the quad (v4, v2, v3, v1) goes to the square;
//! - harmonic / LSCM on a mesh with a boundary: nothing; the longest boundary loop is the
//!   boundary (other loops, holes, stay free);
//! - harmonic / LSCM on a closed mesh: a geodesic disk around a vertex. A closed genus-0
//!   surface minus a disk is a disk, so the disk's rim is the one boundary loop.
//!
//! uv is #V by 2 for every vertex of the mesh, so it can be written as `vt` or as the seed's
//! coordinate file. Vertices that lie only on cut faces (the interior of a removed disk) get a
//! uniform-Laplacian (harmonic) fill from the rim, so those faces are drawable; they overlap the
//! chart and are not part of `face_ids`. Vertices on no face at all get (0, 0).
//!
//! Orientation: faces are counter-clockwise seen from outside (mesh.h); every method here maps
//! them counter-clockwise in the uv plane (positive signed area), so a flipped triangle is one
//! with negative signed uv area.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/core/enum_names.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {

//! The methods behind `lap -param_method square_cut|harmonic|lscm` (the first write-up's square
//! cut was called "seed"; that spelling is still accepted).
enum class ParameterizationMethod { SquareCut, Harmonic, Lscm };
//! Where a harmonic map puts the boundary loop (`-param_boundary square|circle`).
enum class BoundaryShape { Square, Circle };
//! Which loop is the boundary of a harmonic map or LSCM.
enum class BoundarySource {
    Auto,          //!< MeshBoundary if the mesh has a boundary, else GeodesicDisk
    MeshBoundary,  //!< the mesh's longest boundary loop; a closed mesh is an error
    GeodesicDisk,  //!< cut a geodesic disk around a vertex and use its rim
};

//! The name tables (enum_names.h): "square_cut" (old spelling "seed") / "harmonic" / "lscm",
//! "square" / "circle", "auto" / "mesh_boundary" / "geodesic_disk".
const NameTable<ParameterizationMethod>& parameterization_method_names();
const NameTable<BoundaryShape>& boundary_shape_names();
const NameTable<BoundarySource>& boundary_source_names();
const char* to_string(ParameterizationMethod method);
const char* to_string(BoundaryShape shape);
const char* to_string(BoundarySource source);
//! Inverses of to_string.
//! \throw InvalidInputException naming the text and the accepted spellings.
ParameterizationMethod parameterization_method_from_string(const std::string& text);
BoundaryShape boundary_shape_from_string(const std::string& text);
BoundarySource boundary_source_from_string(const std::string& text);

//! The square cut of the first write-up: edge (v1, v2) and the third vertices of its two faces.
//! With faces counter-clockwise seen from outside, the face in which v1→v2 appears in its own
//! order has its third vertex on the left of v1→v2: v1, v2, v3 is the counter-clockwise turn.
//! The other face holds v2→v1; its third vertex v4 makes the clockwise turn.
struct SquareCut {
    int v1 = -1, v2 = -1, v3 = -1, v4 = -1;
    //! Face ids: [0] holds v1→v2 (gives v3), [1] holds v2→v1 (gives v4).
    std::array<int, 2> removed_faces{-1, -1};
};

//! Finds the square cut at vertex v1. Without v2, v2 is the lowest-id neighbour of v1 across an
//! interior edge (two faces), so the choice is deterministic.
//! \throw InvalidInputException if v1 or v2 is out of range, v1 == v2, or (v1, v2) is not an
//! edge; TopologyException if the edge is on the boundary (one face), non-manifold (more than
//! two faces), its two faces are inconsistently oriented or share their third vertex, or v1 has
//! no interior edge at all.
SquareCut find_square_cut(const Mesh& mesh, int v1, std::optional<int> v2 = std::nullopt);

//! A geodesic disk cut out of a closed mesh.
struct DiskCut {
    int center = -1;
    double radius = 0;               //!< the radius actually used (after halving, if automatic)
    std::vector<int> removed_faces;  //!< ascending: faces with a vertex within `radius`, plus
                                     //!< any pocket the disk enclosed
    std::vector<int> cap_vertices;   //!< ascending: vertices left on no remaining face
    std::vector<int> boundary;       //!< the rim: the remaining faces' boundary loop, in their
                                     //!< orientation (counter-clockwise around the remaining disk)
};

//! Removes the faces touching the Dijkstra disk of `radius` around `center` (faces with any
//! vertex at distance <= radius) and checks that what remains is a disk: connected, manifold,
//! one boundary loop, Euler characteristic 1. Without a radius, starts at 0.1 × the bounding-box
//! diagonal and halves it until the remainder is a disk (a radius below the shortest edge
//! removes just the star of `center`, which always works on a closed manifold genus-0 mesh).
//! \throw InvalidInputException for an out-of-range center or a radius that is not positive;
//! TopologyException if the mesh has a boundary, several components, non-manifold edges or
//! vertices, genus > 0 (the remainder would keep a handle), if `center` is on no face, or if
//! the given radius does not leave a disk (the message says what it left).
DiskCut geodesic_disk_cut(const Mesh& mesh, int center, std::optional<double> radius = {});

//! The longest boundary loop of the mesh (by length in 3D), in face orientation, starting at
//! its lowest vertex id.
//! \throw TopologyException if the mesh has no boundary.
std::vector<int> longest_boundary_loop(const Mesh& mesh);

//! uv (#loop by 2) of a closed loop of vertices spread by 3D arc length over the unit square's
//! perimeter, counter-clockwise from (0,0): (0,0) → (1,0) → (1,1) → (0,1). The loop's first
//! vertex is the corner (0,0); the other three corners are the loop vertices nearest to a
//! quarter, half and three quarters of the length, and each side is spread by arc length
//! between its corners, so every corner is a vertex.
//! \throw InvalidInputException if the loop has fewer than 4 vertices or zero length.
MatrixXd map_boundary_to_square(const Mesh& mesh, const std::vector<int>& loop);

//! uv (#loop by 2) of the loop spread by arc length over the unit circle (centre 0, radius 1),
//! counter-clockwise from (1, 0) at the loop's first vertex.
//! \throw InvalidInputException if the loop has fewer than 3 vertices or zero length.
MatrixXd map_boundary_to_circle(const Mesh& mesh, const std::vector<int>& loop);

//! A parameterization: uv for every vertex plus what was mapped.
struct ParameterizationResult {
    ParameterizationMethod method = ParameterizationMethod::SquareCut;
    MatrixXd uv;                     //!< #V by 2
    std::vector<int> face_ids;       //!< ascending ids of the faces that were parameterized
    MatrixXi faces;                  //!< #face_ids by 3, those faces' rows of mesh.faces()
    std::vector<int> removed_faces;  //!< ascending ids of the cut faces (not in face_ids)
    std::vector<int> boundary;       //!< the loop that carries the boundary condition, in
                                     //!< order (square cut: v1, v3, v2, v4 — the quad's rim)
    std::vector<int> pinned;         //!< vertices whose uv was prescribed, in that order
    std::optional<SquareCut> square_cut;
    std::optional<DiskCut> disk_cut;
};

//! The first write-up's parameterization. With the cut of find_square_cut(mesh, v1, v2),
//! the two faces on edge (v1, v2) are removed and (v4, v2, v3, v1) are pinned at
//! (0,0), (0,1), (1,1), (1,0); every other vertex is the average of its neighbours (umbrella
//! weights, zero deltas). Positive weights keep each vertex in the convex hull of its
//! neighbours, so on a closed genus-0 mesh the remainder (a disk with the square as boundary)
//! is embedded without flips inside the square (Tutte's theorem). The remainder's rim runs
//! v1 → v3 → v2 → v4, i.e. (1,0) → (1,1) → (0,1) → (0,0): counter-clockwise, so the remaining
//! faces keep a positive uv orientation (the two removed faces would cover the whole square).
//! The document overwrites the four rows of the square normalized Laplacian with identity rows;
//! here min_quad_with_fixed eliminates those four vertices from the symmetric uniform Laplacian
//! of the mesh without the two faces. Both leave, for each free vertex i, the equation
//! d_i x_i − Σ_j x_j = 0 over the same neighbours (only edge v1v2 disappears with the faces,
//! and both its ends are pinned), so the solutions are identical; the symmetric form gives a
//! positive definite system for Cholesky.
//! Works on any connected mesh (e.g. a torus, with more distortion and no guarantee against
//! flips); faces of other components would be unconstrained.
//! \throw as find_square_cut; TopologyException if the mesh without the two faces has a
//! component without a pinned vertex (the message names it).
ParameterizationResult square_cut_parameterization(
    const Mesh& mesh, int v1, std::optional<int> v2 = std::nullopt,
    SolverBackend backend = default_solver_backend());

struct HarmonicOptions {
    //! Cotangent: discrete harmonic map (linear precision: a planar mesh with its boundary
    //! mapped affinely is reproduced). Uniform: Tutte's embedding, guaranteed free of flips
    //! when the boundary is convex.
    Weights weights = Weights::Cotangent;
    BoundaryShape shape = BoundaryShape::Square;
    BoundarySource source = BoundarySource::Auto;
    int cut_center = 0;                 //!< GeodesicDisk: the disk's centre
    std::optional<double> cut_radius;   //!< GeodesicDisk: radius; automatic when empty
    std::optional<int> boundary_start;  //!< loop vertex mapped to (0,0) / angle 0; default: the
                                        //!< loop's lowest vertex id
    SolverBackend backend = default_solver_backend();
};

//! Harmonic map: the boundary loop pinned on the square or circle by arc length (see
//! map_boundary_to_square / circle), every other vertex solves Σ_j w_ij (x_i − x_j) = 0 with
//! the symmetric Laplacian of the remaining faces, through min_quad_with_fixed. Holes other
//! than the chosen loop keep their natural (free) boundary condition.
//! \throw TopologyException for a closed mesh with source MeshBoundary, several components,
//! non-manifold meshes, or a failed disk cut (see geodesic_disk_cut);
//! InvalidInputException for a boundary_start not on the loop or a degenerate face with
//! cotangent weights.
ParameterizationResult harmonic_parameterization(const Mesh& mesh,
                                                 const HarmonicOptions& options = {});

struct LscmOptions {
    BoundarySource source = BoundarySource::Auto;
    int cut_center = 0;
    std::optional<double> cut_radius;
    //! Two vertices pinned at (0,0) and (1,0). Default: the two boundary-loop vertices farthest
    //! apart in 3D (exact up to 4096 loop vertices, else a farthest-point double sweep).
    std::optional<std::array<int, 2>> pins;
    //! Afterwards, translate and scale uniformly so the chart's bounding box has its lower
    //! corner at (0,0) and its longer side 1 (a similarity: conformality is unchanged).
    bool normalize = true;
    SolverBackend backend = default_solver_backend();
};

//! Least-squares conformal map (Lévy, Petitjean, Ray, Maillot 2002) with a free boundary.
//! Minimizes the conformal energy E_C = ½∫|∇u|² + ½∫|∇v|² − A(u,v), where A is the signed uv
//! area; per face ½|J|² − det J = ½((a − d)² + (b + c)²) ≥ 0 for J = [a b; c d], zero exactly
//! for similarities. As a quadratic form in x = [u; v] (2#V): Q = [L −M; M L], L the cotangent
//! Laplacian D − W, M the antisymmetric matrix with uᵀMv = A(u,v) (½ per directed face edge).
//! Q is symmetric positive semi-definite with the similarities as kernel; pinning two vertices
//! makes it definite, solved with min_quad_with_fixed.
//! \throw as harmonic_parameterization; InvalidInputException for pins out of range, equal, or
//! not on a parameterized face.
ParameterizationResult lscm_parameterization(const Mesh& mesh, const LscmOptions& options = {});

}  // namespace lapedit
