#pragma once

//! \file Helpers shared by the parameterization sources (not part of the public API).

#include <string>
#include <vector>

#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit::detail {

//! The same vertices (same ids) with only the faces `face_ids` (vertices on none become
//! isolated).
Mesh submesh(const Mesh& mesh, const std::vector<int>& face_ids);

//! Ascending ids of the faces not in `removed`.
std::vector<int> complement_faces(int num_faces, const std::vector<int>& removed);

//! One vertex of each connected component that holds at least one face.
std::vector<int> face_component_examples(const Mesh& mesh);

//! \throw TopologyException naming `who` if the mesh's faces form more than one component.
void require_single_component(const Mesh& mesh, const char* who);

//! \throw TopologyException naming `who`, the component and one of its vertices, if a
//! component with faces holds none of `pinned`.
void require_pinned_per_component(const Mesh& mesh, const std::vector<int>& pinned,
                                  const char* who);

//! Minimizes ½ xᵀQx with x[known[i]] = Y.row(i) (Q #n by #n, Y #known by d) through
//! min_quad_with_fixed; returns #n by d. Works when nothing is unknown.
MatrixXd solve_pinned(const SparseMatrix& Q, const std::vector<int>& known, const MatrixXd& Y,
                      SolverBackend backend);

//! Gives the vertices on faces of `mesh` but on none of `chart` (the cap of a cut) the
//! uniform-Laplacian harmonic extension of the uv of the others; uv rows of vertices on no face
//! at all are set to 0. `uv` #V by 2, updated in place.
void fill_off_chart(const Mesh& mesh, const Mesh& chart, MatrixXd& uv, SolverBackend backend);

//! Index of undirected edge (a, b) in topology.edges, or -1.
int find_edge(const Topology& topology, int a, int b);

}  // namespace lapedit::detail
