#pragma once

//! \file Face and vertex normals of a triangle mesh.

#include <array>
#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! Unit normal of each face, #F by 3, following the counter-clockwise orientation of F
//! ((v1 − v0) × (v2 − v0), normalized). A face whose cross product is exactly zero gets a
//! zero row.
MatrixXd face_normals(const Mesh& mesh);

//! Area-weighted vertex normals, #V by 3: the sum of the incident faces' (v1 − v0) × (v2 − v0)
//! (twice area times unit normal), added in increasing face index, normalized. Isolated
//! vertices, and vertices whose weighted normals cancel exactly, get a zero row.
MatrixXd vertex_normals(const Mesh& mesh);

//! vertex_normals of the mesh's faces at other `positions` (#V by 3), bitwise the same as
//! building a Mesh with them, without copying the mesh. One serial pass over the faces: for a
//! single evaluation; a drag's frames use VertexNormalsData below.
//! \throw InvalidInputException if positions is not #V by 3.
MatrixXd vertex_normals(const Mesh& mesh, const MatrixXd& positions);

//! What vertex_normals needs of one mesh's faces to evaluate at many positions (a drag's
//! frames), built once per mesh by vertex_normals_precompute; its owner builds a new one for
//! another mesh (the faces of a Mesh never change). Vertices and faces are renumbered into a
//! local order (a Morton curve through the rest positions, faces by their first local corner)
//! so that a frame reads and writes memory that is close together: a mesh's own vertex order
//! is often random (armadillo's, and its midpoint subdivisions', whose edge-midpoint vertices
//! are numbered by edge), which made the plain scatter over faces touch a dozen scattered cache
//! lines per face. The order changes only the speed, never a bit of the result.
struct VertexNormalsData {
    int num_vertices = 0;
    //! #V local id of each vertex.
    std::vector<int> local;
    //! #F faces in local order, corners as local vertex ids in the face's own corner order.
    std::vector<std::array<int, 3>> faces;
    //! CSR per local vertex (#V+1 offsets): its faces (indices into `faces`), in increasing
    //! original face index, so a vertex's sum adds the same terms in the same order as the
    //! serial pass.
    std::vector<int> offsets, incident;
    //! Scratch of the last evaluation (positions in local order, then the local normals; face
    //! normals), kept so a frame does not fault in fresh pages: 9 doubles a vertex. This is
    //! why one VertexNormalsData must not be evaluated by two threads at once.
    std::vector<double> scratch, face_scratch;
};

//! Builds `data` for `mesh` (its faces; the rest positions only choose the local order).
void vertex_normals_precompute(const Mesh& mesh, VertexNormalsData& data);

//! vertex_normals(mesh, positions) of the mesh `data` was built from, bitwise the same at any
//! thread count: face normals, then a gather per vertex over its faces in increasing face
//! index. `threads` 1 or 2; two threads are used only on a machine with at least two hardware
//! threads and at least 8192 vertices (below, starting a thread costs more than it saves).
//! \throw InvalidInputException if positions is not #V by 3 or threads is not 1 or 2.
MatrixXd vertex_normals(VertexNormalsData& data, const MatrixXd& positions, int threads = 2);

}  // namespace lapedit
