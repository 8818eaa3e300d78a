#include "engine/scene/document_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/param/texture.h"

namespace lapedit {
namespace {

double radians(double degrees) {
    return degrees * std::numbers::pi / 180.0;
}
double degrees(double radians) {
    return radians * 180.0 / std::numbers::pi;
}

}  // namespace

std::pair<double, double> field_range(const VectorXd& values, const FieldSettings& settings) {
    if (settings.range == RangeMode::Manual)
        return {settings.min, settings.max};
    std::vector<double> finite;
    finite.reserve(values.size());
    for (const double x : values) {
        if (std::isfinite(x))
            finite.push_back(x);
    }
    if (finite.empty())
        return {0.0, 1.0};
    double lo = 0, hi = 0;
    if (settings.range == RangeMode::Percentile && settings.percentile > 0) {
        // Nearest rank on the sorted values: robust to a few extreme vertices.
        std::sort(finite.begin(), finite.end());
        const double n = static_cast<double>(finite.size() - 1);
        lo = finite[static_cast<size_t>(std::lround(n * settings.percentile / 100.0))];
        hi = finite[static_cast<size_t>(std::lround(n * (1.0 - settings.percentile / 100.0)))];
    } else {
        const auto [mn, mx] = std::minmax_element(finite.begin(), finite.end());
        lo = *mn;
        hi = *mx;
    }
    if (!(hi > lo))
        return {lo - 0.5, lo + 0.5};
    return {lo, hi};
}

MatrixXd shown_field_colors(const Document& doc) {
    if (doc.field.kind == FieldKind::None || !doc.field_values)
        return MatrixXd();
    const VectorXd& values = *doc.field_values;
    const Colormap map = doc.field.colormap;
    const auto [lo, hi] = field_range(values, doc.field);
    MatrixXd colors(values.size(), 3);
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) {
            colors.row(i) << kUnknownValueColor.r, kUnknownValueColor.g, kUnknownValueColor.b;
            continue;
        }
        const auto c = colormap_color(map, (values[i] - lo) / (hi - lo));
        colors.row(i) << c[0], c[1], c[2];
    }
    return colors;
}

ViewState document_view_state(const Document& doc, const SceneOverlay& overlay,
                              const std::pair<double, double>* range) {
    ViewState v;
    v.pixel_scale = overlay.pixel_scale;
    v.shading = doc.view.flat ? Shading::Flat : Shading::Smooth;
    v.show_wireframe = doc.view.wireframe;
    v.uv_view = doc.view.uv_view && doc.uv != nullptr;

    if (doc.field.kind != FieldKind::None && doc.field_values) {
        v.color_source = SurfaceColor::ScalarField;
        v.colormap = doc.field.colormap;
        std::tie(v.field_min, v.field_max) =
            range ? *range : field_range(*doc.field_values, doc.field);
        v.show_legend = true;
        v.missing_color = kUnknownValueColor;
        // Painted values shown raw: the vertices not painted have none.
        v.legend_unknown = doc.field.kind == FieldKind::Function && !doc.field.interpolate;
    } else if (doc.view.checker && doc.uv) {
        v.color_source = SurfaceColor::Texture;
    }
    // The uv view is a flat chart: lighting would only darken it.
    if (v.uv_view)
        v.lighting = false;

    v.show_roi = !doc.roi.empty() && !v.uv_view;
    if (!v.uv_view) {
        for (const Anchor& a : doc.anchors) {
            AnchorMarker m;
            m.position = a.vertex == overlay.dragged_vertex ? overlay.dragged_target : a.target;
            m.role = a.kind == AnchorKind::Fixed ? AnchorRole::Fixed : AnchorRole::Handle;
            m.selected = a.vertex == overlay.selected_vertex;
            v.anchors.push_back(m);
        }
        if (doc.membrane_fixed && !doc.membrane_fixed->empty()) {
            VertexPointSet fixed;
            fixed.vertices = *doc.membrane_fixed;
            fixed.color = {0.9f, 0.1f, 0.1f, 1.0f};
            fixed.size = 7.0f;
            v.point_sets.push_back(std::move(fixed));
        }
    }
    return v;
}

Eigen::Quaterniond camera_orientation(const CameraState& s) {
    using Eigen::AngleAxisd;
    using Eigen::Vector3d;
    return Eigen::Quaterniond(AngleAxisd(radians(s.yaw), Vector3d::UnitY()) *
                              AngleAxisd(radians(-s.pitch), Vector3d::UnitX()) *
                              AngleAxisd(radians(s.roll), Vector3d::UnitZ()))
        .normalized();
}

CameraState camera_state_from(const Camera& camera) {
    const CameraPose& p = camera.pose();
    CameraState s;
    s.target = p.target;
    s.distance = p.distance;
    s.fov = p.fov_y_degrees;
    // R = Ry(yaw) Rx(-pitch) Rz(roll): Eigen's (1, 0, 2) Euler decomposition.
    const Eigen::Vector3d e = p.orientation.toRotationMatrix().eulerAngles(1, 0, 2);
    s.yaw = degrees(e[0]);
    s.pitch = -degrees(e[1]);
    s.roll = degrees(e[2]);
    s.fitted = true;
    return s;
}

Camera document_camera(const Document& doc, const MatrixXd& V, int width, int height) {
    if (doc.view.uv_view && doc.uv)
        return make_uv_camera(*doc.uv, width, height);
    Camera camera;
    camera.set_viewport(width, height);
    CameraPose pose = camera.pose();
    pose.orientation = camera_orientation(doc.camera);
    pose.fov_y_degrees = doc.camera.fov;
    camera.set_pose(pose);
    camera.fit_to_points(V);  // sets the clip range (and the framing when the camera is unset)
    if (doc.camera.fitted) {
        pose = camera.pose();
        pose.target = doc.camera.target;
        pose.distance = doc.camera.distance;
        camera.set_pose(pose);
    }
    return camera;
}

DocumentScene::DocumentScene(const Editor& editor, Renderer& renderer)
    : editor_(editor), renderer_(renderer) {
    renderer_.set_mesh(editor_.rest());
}

void DocumentScene::sync() {
    const Document& doc = editor_.document();
    auto positions = editor_.display_positions_shared();
    auto normals = editor_.display_normals_shared();
    if (first_ || positions != positions_) {
        if (positions && normals) {
            renderer_.update_positions(*positions, *normals);
        } else {
            renderer_.update_positions(positions ? *positions : editor_.rest().positions());
        }
        positions_ = std::move(positions);
        normals_ = std::move(normals);
    }
    const auto field = doc.field.kind == FieldKind::None ? nullptr : doc.field_values;
    if (first_ || field != field_) {
        renderer_.set_scalar_field(field ? *field : VectorXd());
        field_ = field;
    }
    if (first_ || doc.uv != uv_) {
        renderer_.set_uv(doc.uv ? *doc.uv : MatrixXd());
        renderer_.set_uv_faces(doc.uv_faces ? *doc.uv_faces : MatrixXi());
        uv_ = doc.uv;
    }
    if (doc.view.checker && !checker_uploaded_) {
        renderer_.set_texture(checkerboard_texture());
        checker_uploaded_ = true;
    }
    if (first_ || doc.roi != roi_) {
        VectorXd mask;
        if (!doc.roi.empty()) {
            mask = VectorXd::Zero(editor_.rest().num_vertices());
            for (const int v : doc.roi)
                mask[v] = 1.0;
        }
        renderer_.set_roi_mask(mask);
        roi_ = doc.roi;
    }
    first_ = false;
}

namespace {

//! The fixed vertices that touch a free one: a membrane held fixed outside a disk shows its
//! rim, not a dot on every outside vertex; scattered fixed points all stay.
std::vector<int> fixed_rim(const Topology& t, const std::vector<int>& fixed, int num_vertices) {
    std::vector<char> is_fixed(num_vertices, 0);
    for (const int v : fixed)
        is_fixed[v] = 1;
    std::vector<int> rim;
    for (const int v : fixed) {
        for (int k = t.adjacency_offsets[v]; k < t.adjacency_offsets[v + 1]; ++k) {
            if (!is_fixed[t.adjacency[k]]) {
                rim.push_back(v);
                break;
            }
        }
    }
    return rim.empty() ? fixed : rim;
}

}  // namespace

ViewState DocumentScene::view_state(const SceneOverlay& overlay) const {
    ViewState v = field_view_state(overlay);
    const Document& doc = editor_.document();
    if (!v.point_sets.empty() && doc.membrane_fixed && !doc.membrane_fixed->empty()) {
        v.point_sets.front().vertices = fixed_rim(editor_.rest().topology(), *doc.membrane_fixed,
                                                  editor_.rest().num_vertices());
    }
    return v;
}

ViewState DocumentScene::field_view_state(const SceneOverlay& overlay) const {
    const Document& doc = editor_.document();
    if (!doc.field_values)
        return document_view_state(doc, overlay);
    RangeCache& c = range_cache_;
    const FieldSettings& f = doc.field;
    const bool same = c.values == doc.field_values && c.settings.range == f.range &&
                      c.settings.percentile == f.percentile && c.settings.min == f.min &&
                      c.settings.max == f.max;
    if (!same) {
        c.values = doc.field_values;
        c.settings = f;
        c.range = field_range(*doc.field_values, f);
    }
    return document_view_state(doc, overlay, &c.range);
}

Camera DocumentScene::camera(int width, int height) const {
    return document_camera(editor_.document(), editor_.rest().positions(), width, height);
}

Image render_document(DocumentScene& scene, Renderer& renderer, int width, int height,
                      const SceneOverlay& overlay) {
    scene.sync();
    return renderer.render_image(scene.view_state(overlay), scene.camera(width, height), width,
                                 height);
}

}  // namespace lapedit
