#pragma once

//! \file The bridge from the editor model to the render engine: what a Document looks like.
//! The interactive editor and `lapedit replay` both draw through it, so a replayed screenshot
//! shows what the window showed. GL work happens only inside sync() (through the Renderer);
//! the rest is plain maths and is tested without a context.

#include <memory>
#include <vector>

#include "engine/edit/editor.h"
#include "engine/render/camera.h"
#include "engine/render/renderer.h"
#include "engine/render/view_state.h"

namespace lapedit {

//! Things the UI overlays that are not part of the document.
struct SceneOverlay {
    int selected_vertex = -1;  //!< the anchor drawn as selected
    //! While dragging: the handle's current target (drawn there before the solve catches up).
    int dragged_vertex = -1;
    Vector3d dragged_target = Vector3d::Zero();
    float pixel_scale = 1.0f;  //!< framebuffer pixels per window unit (HiDPI)
};

//! The [min, max] the field is mapped over: its finite range (auto), the range with
//! `percentile` percent clipped at each end, or the manual one. A constant field gets a range
//! of width 1 around its value; a field without finite values gets [0, 1].
std::pair<double, double> field_range(const VectorXd& values, const FieldSettings& settings);

//! The colour of vertices without a value (a painted function shown raw, unpainted vertices):
//! magenta, which none of the colormaps contains (tests/unit/test_ui_panels.cpp checks), so an
//! unknown value never reads as a colormap's end.
inline constexpr Rgba kUnknownValueColor{1.0f, 0.0f, 1.0f, 1.0f};

//! The shown field's colours per vertex (#V by 3 in [0, 1]: the colormap over the field's
//! range, kUnknownValueColor where a value is not finite), for exports; empty when no field
//! is shown.
MatrixXd shown_field_colors(const Document& doc);

//! The ViewState of `doc` (anchors, field, ROI, membrane points, uv view, wireframe ...).
//! `range`, when given, is field_range() of the shown field, computed earlier (it sorts every
//! value in percentile mode, too slow to redo each frame on a large mesh).
ViewState document_view_state(const Document& doc, const SceneOverlay& overlay = {},
                              const std::pair<double, double>* range = nullptr);

//! The camera of `doc` for a width × height viewport: framed on `V` (#V by 3, the rest pose, so
//! framing does not move while editing) unless the document's camera was set, in which case
//! its pose is used (the clip range still comes from the framing). The uv view gets an
//! orthographic camera on the uv rectangle.
Camera document_camera(const Document& doc, const MatrixXd& V, int width, int height);

//! The pose of a camera as a CameraState (for the `camera` command a session records).
CameraState camera_state_from(const Camera& camera);
//! The orientation a CameraState stands for: yaw about +y, then pitch (positive looks down)
//! about the camera's x axis, then roll about its view axis.
Eigen::Quaterniond camera_orientation(const CameraState& state);

//! Keeps a Renderer's per-vertex layers in step with an Editor. Each layer is uploaded when
//! its source changes (a new shared array, a new ROI), in place: a drag re-uploads positions
//! and normals only.
class DocumentScene {
public:
    //! Binds the renderer to the editor's mesh (Renderer::set_mesh).
    DocumentScene(const Editor& editor, Renderer& renderer);

    //! Uploads what changed since the last call. Call with the renderer's context current.
    void sync();

    //! The view state of the editor's document with `overlay`.
    ViewState view_state(const SceneOverlay& overlay = {}) const;
    //! The camera of the editor's document (document_camera on the rest pose).
    Camera camera(int width, int height) const;

private:
    ViewState field_view_state(const SceneOverlay& overlay) const;

    const Editor& editor_;
    Renderer& renderer_;
    std::shared_ptr<const MatrixXd> positions_, normals_, uv_;
    std::shared_ptr<const VectorXd> field_, function_;
    std::vector<int> roi_;
    // field_range() of the shown field, for the values and settings it was computed from.
    struct RangeCache {
        std::shared_ptr<const VectorXd> values;
        FieldSettings settings;
        std::pair<double, double> range{0.0, 1.0};
    };
    mutable RangeCache range_cache_;
    bool checker_uploaded_ = false;
    bool first_ = true;
};

//! Renders `editor`'s document offscreen at width × height (what a screenshot command shows).
//! Needs a current GL context; the renderer must have been bound by a DocumentScene.
Image render_document(DocumentScene& scene, Renderer& renderer, int width, int height,
                      const SceneOverlay& overlay = {});

}  // namespace lapedit
