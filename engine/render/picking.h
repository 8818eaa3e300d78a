#pragma once

//! \file Ray picking against a triangle mesh through a bounding volume hierarchy. GL-free: it
//! is its own library target (lapedit::picking), so its tests and benchmarks link no GL.

#include <limits>
#include <optional>
#include <vector>

#include "engine/geometry/mesh/mesh.h"
#include "engine/render/ray.h"

namespace lapedit {

//! The first surface point a ray meets.
struct PickHit {
    //! Index of the hit face in F.
    int face = -1;
    //! Weights of the corners F(face,0), F(face,1), F(face,2) at the hit point (sum to 1).
    Vector3d barycentric = Vector3d::Zero();
    //! The corner of the hit face nearest (Euclidean) to the hit point; on a polygon mesh
    //! (a Picker built from a Mesh with polygons) the nearest corner of the polygon whose fan
    //! triangle was hit.
    int vertex = -1;
    //! Ray parameter of the hit: point = ray.origin + t·ray.direction.
    double t = 0.0;
    Vector3d point = Vector3d::Zero();
};

//! Bounding volume hierarchy over the triangles of a mesh (binned surface-area heuristic, at
//! most 4 triangles a leaf). Built once per topology; when only the positions change, refit()
//! recomputes the boxes bottom-up and keeps the tree, which is O(#F) and several times cheaper
//! than a rebuild (the tree gets looser under large deformations, never wrong).
class Picker {
public:
    //! An empty picker: pick() finds nothing.
    Picker() = default;
    //! Builds the hierarchy over the faces of `mesh` at its current positions (a polygon
    //! mesh's fan triangles; a hit names the nearest corner of its polygon).
    explicit Picker(const Mesh& mesh);
    //! V  #V by 3 positions, F  #F by 3 vertex ids.
    //! \throw InvalidInputException if V or F is not #. by 3, V has a non-finite entry, or a
    //! face refers to a vertex outside [0, #V).
    Picker(const MatrixXd& V, const MatrixXi& F);

    //! New positions for the same vertices (same #V): refits the boxes, keeps the tree.
    //! \throw InvalidInputException on a size mismatch or a non-finite value (nothing changes).
    void refit(const MatrixXd& V);

    //! The nearest hit with t in [0, t_max], both sides of a triangle counting (the visible
    //! surface); nullopt if the ray misses. Degenerate (zero-area) triangles are never hit.
    std::optional<PickHit> pick(const Ray& ray,
                                double t_max = std::numeric_limits<double>::infinity()) const;

    int num_vertices() const { return static_cast<int>(positions_.size() / 3); }
    int num_faces() const { return static_cast<int>(faces_.size() / 3); }
    int num_nodes() const { return static_cast<int>(nodes_.size()); }
    bool empty() const { return faces_.empty(); }

private:
    struct Node {
        double lo[3];
        double hi[3];
        //! Leaf: first triangle slot; internal: index of the left child (right = left + 1).
        int first = 0;
        //! Triangles in a leaf; 0 for an internal node.
        int count = 0;
    };

    void build();
    void refit_boxes();

    //! Positions, x y z interleaved (a copy: picking must not depend on the caller's storage).
    std::vector<double> positions_;
    //! Vertex ids of each triangle slot, in leaf order (3 per slot).
    std::vector<int> faces_;
    //! Face id in F of each triangle slot.
    std::vector<int> face_ids_;
    //! Children always come after their parent, so a reverse sweep refits bottom-up.
    std::vector<Node> nodes_;
    //! A polygon mesh's polygons (PolygonFaces' CSR and triangle_polygon); empty otherwise.
    std::vector<int> polygon_offsets_, polygon_corners_, triangle_polygon_;
};

}  // namespace lapedit
