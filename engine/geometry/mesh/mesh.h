#pragma once

//! \file The mesh of lapedit: positions, triangles and their cached topology, and the polygon
//! faces of a mesh read or made with faces of more than three corners.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/core/types.h"

namespace lapedit {

//! Connectivity derived from the faces, computed once per Mesh and shared by its copies.
//! Topology never changes during an edit session; positions do.
struct Topology {
    //! CSR vertex adjacency: the neighbours of v are adjacency[adjacency_offsets[v] ..
    //! adjacency_offsets[v+1]), sorted ascending. #V+1 offsets.
    std::vector<int> adjacency_offsets;
    std::vector<int> adjacency;
    //! #E by 2 unique undirected edges, edges(e,0) < edges(e,1), sorted lexicographically.
    MatrixXi edges;
    //! #E number of faces incident to each edge (1 = boundary, 2 = interior, >2 = non-manifold).
    std::vector<int> edge_face_count;
    //! Closed boundary loops, each an ordered list of vertex ids following the face orientation
    //! (where the faces along it are consistently oriented; a Moebius strip's is still one loop).
    std::vector<std::vector<int>> boundary_loops;
    //! #V connected component id of each vertex (isolated vertices get their own component).
    std::vector<int> component;
    int num_components = 0;
    //! Vertices referenced by no face (they are kept: vertex ids are the user's handles).
    std::vector<int> isolated_vertices;
    //! Edges shared by more than two faces (indices into edges).
    std::vector<int> non_manifold_edges;
    //! Vertices whose incident faces do not form a single fan (bow-tie vertices).
    std::vector<int> non_manifold_vertices;

    //! Neighbours of vertex v, ascending.
    std::span<const int> neighbors(int v) const {
        return {adjacency.data() + adjacency_offsets[v],
                adjacency.data() + adjacency_offsets[v + 1]};
    }
    int valence(int v) const { return adjacency_offsets[v + 1] - adjacency_offsets[v]; }
    int num_edges() const { return static_cast<int>(edges.rows()); }
    //! True when no edge and no vertex is non-manifold.
    bool is_manifold() const { return non_manifold_edges.empty() && non_manifold_vertices.empty(); }
};

//! The faces of a polygon mesh as they were given (degree >= 3, mixed), with the triangles the
//! operators use: polygon p's fan triangles (corner 0 with each pair of consecutive corners) are
//! rows triangle_offsets[p] .. triangle_offsets[p+1] of Mesh::faces(), in order.
struct PolygonFaces {
    //! CSR of corner indices: polygon p is corners[offsets[p] .. offsets[p+1]). #P+1 offsets.
    std::vector<int> offsets;
    std::vector<int> corners;
    //! #P+1 offsets into the rows of Mesh::faces(); a polygon has at most degree - 2 triangles
    //! (fewer when a fan triangle repeated an earlier face and was removed).
    std::vector<int> triangle_offsets;
    //! #F: the polygon each triangle of Mesh::faces() belongs to.
    std::vector<int> triangle_polygon;
    //! #E by 2 unique undirected polygon edges (no fan diagonals), edges(e,0) < edges(e,1),
    //! sorted lexicographically.
    MatrixXi edges;
    //! CSR: the polygons around vertex v, ascending (once each). #V+1 offsets. The corners of
    //! these polygons are the vertices the polygon operators couple v with.
    std::vector<int> vertex_polygon_offsets;
    std::vector<int> vertex_polygons;

    int num_polygons() const { return static_cast<int>(offsets.size()) - 1; }
    int degree(int p) const { return offsets[p + 1] - offsets[p]; }
    //! The polygons around vertex v, ascending.
    std::span<const int> polygons_of(int v) const {
        return {vertex_polygons.data() + vertex_polygon_offsets[v],
                vertex_polygons.data() + vertex_polygon_offsets[v + 1]};
    }
    //! Corner ids of polygon p, in the order given.
    std::span<const int> polygon(int p) const {
        return {corners.data() + offsets[p], corners.data() + offsets[p + 1]};
    }
};

//! The vertex that makes a polygon's corner list degenerate, or -1 when none does: two
//! consecutive corners (cyclically) that are the same vertex, or a vertex that repeats other
//! than at the ends of a bridge. A bridge is an edge the polygon runs along once in each
//! direction whose two ends both appear twice, as a polygon with a hole cut open to its
//! outline does (`... u v ... v u ...`); its ends are the only corners that may repeat (a
//! spike `u v u` is refused), and at least three corners must be left off the bridges. For a
//! triangle: the first corner of a repeated pair (a if a == b or a == c, else b).
int repeated_corner(std::span<const int> corners);

//! A triangle mesh: V (#V by 3 double) and F (#F by 3 int, counter-clockwise seen from outside),
//! and for a mesh with faces of more than three corners also those faces (PolygonFaces), whose
//! fan triangulation F is. Vertex order and count are exactly those of the input; anchors refer
//! to vertex ids.
class Mesh {
public:
    Mesh() = default;

    //! \throw InvalidInputException if V is not #V by 3 or has a non-finite entry, F is not #F
    //! by 3, a face index is out of range, or a face repeats a vertex (the message names it).
    Mesh(MatrixXd V, MatrixXi F);

    //! A polygon mesh: F must be the fan triangulation `polygons` describes (triangle_offsets
    //! and triangle_polygon filled; `edges` is computed here). Polygons that are all triangles
    //! make a plain triangle mesh (has_polygons() false).
    //! \throw InvalidInputException as above, or if a polygon has a problem (polygon_problem(),
    //! the message names its face id), or F does not match the polygons.
    Mesh(MatrixXd V, MatrixXi F, PolygonFaces polygons);

    int num_vertices() const { return static_cast<int>(V_.rows()); }
    int num_faces() const { return static_cast<int>(F_.rows()); }
    bool empty() const { return V_.rows() == 0; }

    //! #V by 3 vertex positions.
    const MatrixXd& positions() const { return V_; }
    //! #F by 3 vertex ids of each triangle.
    const MatrixXi& faces() const { return F_; }
    //! Connectivity, computed once when the mesh is built.
    const Topology& topology() const { return *topology_; }

    //! True when the mesh keeps polygon faces, at least one of more than three corners.
    bool has_polygons() const { return polygons_ != nullptr; }
    //! The polygon faces; only when has_polygons().
    const PolygonFaces& polygons() const { return *polygons_; }
    //! Number of faces as given: polygons, or triangles for a triangle mesh.
    int num_polygons() const { return polygons_ ? polygons_->num_polygons() : num_faces(); }

    //! Replace the positions (same #V, all finite); topology is kept.
    //! \throw InvalidInputException on a size mismatch or a non-finite value.
    void set_positions(const MatrixXd& V);

    //! Length of the bounding-box diagonal (0 for an empty mesh).
    double bounding_box_diagonal() const;
    //! Mean edge length (0 without edges).
    double mean_edge_length() const;

    //! Euler characteristic V - E + F, counting only referenced vertices.
    int euler_characteristic() const;

    //! What the file reader dropped or ignored to build this mesh ("1 duplicate face removed
    //! ..."), one sentence each, for front ends to show as notes; empty for a mesh built in code.
    const std::vector<std::string>& read_notes() const { return read_notes_; }
    void add_read_note(std::string note) { read_notes_.push_back(std::move(note)); }

private:
    MatrixXd V_;
    MatrixXi F_;
    std::shared_ptr<const Topology> topology_ = std::make_shared<Topology>();
    std::shared_ptr<const PolygonFaces> polygons_;
    std::vector<std::string> read_notes_;
};

//! The polygon mesh of V and the polygons (CSR: offsets, #P+1, into corners), F their fan
//! triangulation (no face is removed). For generators and tests.
//! \throw InvalidInputException as the constructor.
Mesh polygon_mesh(MatrixXd V, std::vector<int> offsets, std::vector<int> corners);

//! The mesh's faces as given, as a CSR (offsets, corners): its polygons, or its triangles.
void face_lists(const Mesh& mesh, std::vector<int>& offsets, std::vector<int>& corners);

//! Builds the topology of #V vertices and the faces F. Exposed for tests.
Topology compute_topology(int num_vertices, const MatrixXi& F);

//! Faces whose vertex set is that of an earlier face (in the same or the opposite orientation),
//! ascending; O(F log F).
std::vector<int> duplicate_faces(const MatrixXi& F);

//! Checks that each of the given vertex ids is in [0, #V).
//! \throw InvalidInputException naming `who`, the offending id and the valid range.
void check_vertex_ids(const Mesh& mesh, std::span<const int> ids, const char* who);

}  // namespace lapedit
