#pragma once

//! \file How much a parameterization distorts: flips, degenerate triangles, and per-face angle
//! and area distortion with summary statistics (the editor draws their histograms).
//!
//! Per face, J is the 2 by 2 Jacobian of the affine map from the triangle (in an orthonormal
//! frame of its plane, oriented by its normal) to its uv triangle, with singular values
//! σ1 ≥ σ2 ≥ 0. Angle (conformal) distortion is σ1 / σ2: 1 for a similarity, larger the more
//! the triangle is sheared. Area distortion is (|A_uv| / Σ|A_uv|) / (A_3d / ΣA_3d) over the
//! faces considered: 1 where the map scales area like the chart does on average.

#include <optional>
#include <vector>

#include "engine/geometry/param/parameterization.h"

namespace lapedit {

//! Summary of one per-face quantity over the faces that are not degenerate.
struct DistortionStats {
    int count = 0;  //!< faces summarized
    double mean = 0, min = 0, max = 0;
    double median = 0, p90 = 0, p95 = 0, p99 = 0;  //!< nearest-rank percentiles
};

struct DistortionReport {
    //! A polygon mesh's report is per polygon: face_ids, flipped_faces and the per-face values
    //! are its polygons' (the polygons whose fan triangles were all considered), each measured
    //! by the least-squares affine map of its corners (exact for a planar polygon mapped
    //! affinely; a triangle's Jacobian).
    bool per_polygon = false;
    int num_faces = 0;          //!< faces considered (= face_ids.size())
    int flipped = 0;            //!< non-degenerate faces whose uv orientation opposes the majority
    int degenerate_uv = 0;      //!< uv triangles whose signed area is zero or below rounding noise
    int degenerate_3d = 0;      //!< faces of zero area in 3D (no distortion is defined; skipped)
    int orientation = 1;        //!< +1 if most non-degenerate uv triangles are counter-clockwise
    double uv_area = 0;         //!< Σ|A_uv| over the faces considered
    double surface_area = 0;    //!< ΣA_3d over the faces considered
    std::vector<int> face_ids;  //!< #num_faces, the order of the per-face values below
    std::vector<int> flipped_faces;  //!< ascending face ids
    VectorXd signed_uv_area;         //!< #num_faces, positive when counter-clockwise in uv
    VectorXd angle_distortion;  //!< #num_faces σ1/σ2 ≥ 1; +inf for a degenerate uv triangle,
                                //!< NaN for a degenerate 3D one
    VectorXd area_distortion;   //!< #num_faces, see the file comment; 0 for a degenerate uv
                                //!< triangle, NaN for a degenerate 3D one
    DistortionStats angle;      //!< of angle_distortion (non-degenerate faces)
    DistortionStats area;       //!< of area_distortion (non-degenerate faces)
    DistortionStats area_symmetric;  //!< of max(r, 1/r), r = area_distortion: the worst factor
};

//! Distortion of `uv` (#V by 2) over the faces `face_ids` (ids into mesh.faces(); all faces
//! when not given); on a polygon mesh over the polygons they cover whole (per_polygon). A uv
//! triangle is degenerate when |e1 × e2| ≤ 16 ε |e1| |e2| (its sine is at the level of
//! rounding, ε = machine epsilon) or it has a zero-length edge (a polygon: its shoelace area
//! against its corners' spread); flips are counted among the others against the majority
//! orientation.
//! \throw InvalidInputException if uv is not #V by 2 or not finite, or a face id is out of
//! range.
DistortionReport parameterization_distortion(const Mesh& mesh, const MatrixXd& uv,
                                             std::optional<std::vector<int>> face_ids = {});

//! The distortion of a parameterization over the faces it mapped.
DistortionReport parameterization_distortion(const Mesh& mesh,
                                             const ParameterizationResult& result);

//! Per-vertex angle distortion (#V): the mean of report.angle_distortion over the considered
//! faces around each vertex, 0 at a vertex on none of them (the editor's distortion field).
VectorXd vertex_angle_distortion(const Mesh& mesh, const DistortionReport& report);

}  // namespace lapedit
