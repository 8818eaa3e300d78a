#pragma once

//! \file Mesh statistics: counts, Euler characteristic and genus per connected component,
//! boundary loops, manifoldness and orientability. quick_statistics reads the Mesh's cached
//! Topology in constant time (every frame is fine); mesh_statistics is linear in the mesh (a few
//! ms at 100k faces), for once per mesh or on demand. The editor's Info panel shows them.

#include <optional>
#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! One connected component that has faces (isolated vertices are counted apart).
struct ComponentStatistics {
    int vertices = 0, edges = 0, faces = 0;
    int boundary_loops = 0;
    int euler_characteristic = 0;       //!< V - E + F of the component
    bool manifold = true;               //!< no non-manifold edge or vertex in it
    bool orientable = true;             //!< its faces can be oriented consistently
    bool consistently_oriented = true;  //!< and they already are
    //! (2 - χ - b) / 2 for a manifold orientable component; unset otherwise.
    std::optional<int> genus;
};

struct MeshStatistics {
    int vertices = 0, faces = 0, edges = 0;
    int components = 0;  //!< components with faces (isolated vertices not included)
    int isolated_vertices = 0;
    //! Connected pieces of the boundary edges (one-face edges), orientation not needed.
    //! quick_statistics: Topology::boundary_loops (a closed walk through a bow-tie vertex
    //! counts once there).
    int boundary_loops = 0;
    int non_manifold_edges = 0, non_manifold_vertices = 0;
    int euler_characteristic = 0;  //!< V - E + F over referenced vertices (sum over components)
    //! Faces with the vertices of an earlier face, either orientation (duplicate_faces(); the
    //! readers remove them, so only a mesh built in code has any). mesh_statistics only.
    int duplicate_faces = 0;
    //! Faces as given (Mesh::num_polygons(): a polygon mesh's polygons; `faces` counts the
    //! triangles the operators use).
    int polygons = 0;
    //! The face-degree histogram of the faces as given: triangles, quads, more corners.
    //! mesh_statistics only.
    int triangles = 0, quads = 0, larger_polygons = 0;
    //! Whether orientation, per-component figures and the bounds below were computed
    //! (mesh_statistics); quick_statistics leaves them at their defaults.
    bool detailed = false;
    bool orientable = true;  //!< every component is
    bool consistently_oriented = true;
    //! The genus when the mesh is one manifold component: (2 - χ - b) / 2, which assumes it
    //! orientable (checked when `detailed`); unset otherwise: then read the components.
    std::optional<int> genus;
    std::vector<ComponentStatistics> per_component;  //!< largest (by faces) first
    Vector3d bbox_min = Vector3d::Zero(), bbox_max = Vector3d::Zero();  //!< rest positions
};

//! The counts the Topology already holds, in constant time: vertices, faces, edges,
//! components, isolated and non-manifold elements, χ, boundary loops as traced by the
//! Topology, and the genus of a single manifold component assuming it is orientable.
MeshStatistics quick_statistics(const Mesh& mesh);

//! Statistics of `mesh`. Orientability is decided by propagating face orientations across
//! manifold edges (a component is non-orientable when the propagation contradicts itself, as
//! on a Möbius strip); faces across a non-manifold edge are not linked.
MeshStatistics mesh_statistics(const Mesh& mesh);

//! Axis-aligned bounds of V (#V by 3); zeros for an empty matrix.
void bounding_box(const MatrixXd& V, Vector3d& lo, Vector3d& hi);

}  // namespace lapedit
