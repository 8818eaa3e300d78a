#pragma once

//! \file The editor's document: everything a Command changes, and so everything undo restores
//! and a session replays. Plain data, no GL, no ImGui; results of background work (positions,
//! fields, uvs) are shared immutable arrays, so an undo snapshot costs pointers, not copies.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/geometry/core/enum_names.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/geometry/operators/weights_names.h"
#include "engine/geometry/param/distortion.h"
#include "engine/render/colormap.h"

namespace lapedit {

//! Words: an *anchor* is any constrained vertex (the session's add_anchor, `lap -anchor`); its
//! kind says how the person uses it: a *handle* is meant to be dragged, a *fixed* anchor to stay.
//! The solvers treat both alike (every anchor row constrains its vertex to its target); the
//! engine's algorithm headers say "handle" for the constrained vertices of the ROI,
//! bi-Laplacian and ARAP methods, where the outside of the region is what stays fixed.
enum class AnchorKind { Fixed, Handle };
const NameTable<AnchorKind>& anchor_kind_names();

//! A constrained vertex and where it should go.
struct Anchor {
    int vertex = -1;
    Vector3d target = Vector3d::Zero();
    AnchorKind kind = AnchorKind::Handle;
};

//! A 3 by 4 affine map [A | c] of rest positions: x -> A x + c.
using Affine34d = Eigen::Matrix<double, 3, 4>;

//! A region of vertices constrained as one (a handle region or a fixed region): vertex j's
//! target is A p_j + c, p_j its rest position, for every method. Groups are numbered in the
//! order they were added; an id is never reused after a remove_group.
struct Group {
    int id = -1;
    std::string name;
    AnchorKind kind = AnchorKind::Handle;
    std::vector<int> vertices;  //!< as given, no duplicates
    Affine34d affine = Affine34d::Identity();
    Eigen::Vector3f colour = Eigen::Vector3f(1, 0.5f, 0);  //!< display only (RGB in [0, 1])
    bool shown = true;                                     //!< display only
};

//! The method the person picks (the session's "method", `lap -method`). "laplacian" runs least
//! squares, hard or ROI editing depending on `hard` and the ROI: engine/edit/editing_methods.h
//! resolves it and defines each method once.
enum class DeformationMethod { Laplacian, Bilaplacian, Arap };
const NameTable<DeformationMethod>& deformation_method_names();
const char* to_string(DeformationMethod method);
//! \throw InvalidInputException naming the unknown name.
DeformationMethod parse_deformation_method(const std::string& name);

//! The deformation settings: each member is one row of engine/edit/deform_options.h (name,
//! range, structure or value, `lap` flag, widget); editing_methods.h says which method reads it.
struct DeformSettings {
    Weights weights = Weights::Cotangent;
    //! A polygon mesh's operators: the polygon Laplacian or its fan triangulation's.
    PolygonOperator polygons = PolygonOperator::Polygon;
    //! w of the soft anchor rows (least squares) or handle rows (ROI); unset = the method's
    //! default (1 and 1000).
    std::optional<double> anchor_weight;
    DeformationMethod method = DeformationMethod::Laplacian;
    int iterations = 10;              //!< ARAP: at most this many iterations
    double tolerance = 1e-6;          //!< ARAP: stop once the energy falls by less (relative)
    bool hard = false;                //!< anchors as hard constraints
    bool handle_as_boundary = false;  //!< ROI: handle without its Laplacian row
    bool live = true;                 //!< solve on every move, or only on `update` (SPACE)
};

//! SignedMeanCurvature: the mean curvature with its sign against the vertex normal
//! (signed_mean_curvature: + where convex, − where concave), beside the unsigned one.
enum class FieldKind {
    None,
    MeanCurvature,
    NaiveCurvature,
    Function,
    Eigenvector,
    Distortion,
    SignedMeanCurvature
};
const NameTable<FieldKind>& field_kind_names();
const char* to_string(FieldKind kind);
FieldKind parse_field_kind(const std::string& name);

enum class RangeMode { Auto, Percentile, Manual };
const NameTable<RangeMode>& range_mode_names();

//! Which scalar field is shown and how it maps to colours.
struct FieldSettings {
    FieldKind kind = FieldKind::None;
    int eigen_index = 1;  //!< which eigenvector (0 = the constant one), < #V
    Colormap colormap = Colormap::Viridis;
    RangeMode range = RangeMode::Auto;
    double percentile = 2.0;  //!< clip this percentage at both ends
    double min = 0, max = 1;  //!< manual range
    bool interpolate = true;  //!< function painting: show the harmonic interpolation
};

//! The colormap a field of `kind` starts with when the kind is chosen and no colormap is named:
//! a diverging one (Coolwarm, zero in its middle) for a signed field; none (the current one
//! stays) for the others.
std::optional<Colormap> default_colormap(FieldKind kind);
//! `f` switched to show `kind`, with `kind`'s default colormap if it has one: what show_field
//! does without a "colormap" and what the Fields panel sends.
FieldSettings with_field_kind(FieldSettings f, FieldKind kind);

//! How the mesh is drawn.
struct ViewSettings {
    bool uv_view = false;  //!< the 2D parameterization instead of the surface
    bool checker = false;  //!< checkerboard texture through the uvs
    bool wireframe = false;
    bool flat = false;
};

//! Orbit camera: looks at `target` from `distance`, yaw/pitch in degrees.
struct CameraState {
    Vector3d target = Vector3d::Zero();
    double distance = 3.0;
    // A three-quarter view from above: an axis-aligned model shows three of its sides.
    double yaw = 35, pitch = 20, roll = 0;  //!< degrees: about +y, then the camera's x, then z
    double fov = 45.0;                      //!< vertical, degrees
    bool fitted = false;                    //!< false: frame the mesh when first drawn
};

//! Everything a Command changes. Copied for undo (the heavy arrays are shared).
struct Document {
    std::vector<Anchor> anchors;
    //! Region constraints (engine/edit/groups.h expands them into per-vertex anchors).
    std::vector<Group> groups;
    int next_group_id = 0;
    //! The selected vertices (ascending): what a new group, the ROI tools and the gizmo act on.
    std::vector<int> selection;
    std::vector<int> roi;  //!< ascending; empty = the whole mesh is free
    DeformSettings deform;
    FieldSettings field;
    ViewSettings view;
    CameraState camera;
    //! Painted function values, #V, NaN where unknown; empty until something is painted.
    std::shared_ptr<const VectorXd> function_values;
    //! Current positions (#V by 3) and normals; null = the mesh's own positions.
    std::shared_ptr<const MatrixXd> positions, normals;
    //! The rest pose, when a shape was applied as rest (`apply_shape_as_rest`): #V by 3 with
    //! its normals, and its id in the solver cache's key (deformers.h). Null / "" = the mesh's
    //! own positions. Deformations are solved from it; clearing the anchors returns to it.
    std::shared_ptr<const MatrixXd> rest_positions, rest_normals;
    std::string rest_id;
    //! The last parameterization (#V by 2) and the faces it kept (the seed cut removes two).
    std::shared_ptr<const MatrixXd> uv;
    std::shared_ptr<const MatrixXi> uv_faces;
    //! Vertices the last membrane held fixed (ascending; drawn red, the rest yellow); null =
    //! no membrane. Shared like the positions it came with: an undo step costs a pointer.
    std::shared_ptr<const std::vector<int>> membrane_fixed;
    //! How much the last parameterization distorts (flips, angle and area distortion).
    std::shared_ptr<const DistortionReport> distortion;
    //! The field being shown, #V; null when none or not computed yet.
    std::shared_ptr<const VectorXd> field_values;
    //! Eigenvalues computed with the last eigenvector field (ascending), for the spectrum plot.
    std::shared_ptr<const VectorXd> eigenvalues;

    //! Index into anchors of the anchor on `vertex`, or -1.
    int find_anchor(int vertex) const;
    //! Index into groups of the group numbered `id`, or -1.
    int find_group(int id) const;
    //! Index into groups of the group holding `vertex`, or -1.
    int group_of(int vertex) const;
    //! Whether anything constrains the solve (a single anchor or a group).
    bool has_constraints() const { return !anchors.empty() || !groups.empty(); }
};

}  // namespace lapedit
