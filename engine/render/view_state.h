#pragma once

//! \file What to draw, as plain data (no GL types): document_view_state (engine/scene) fills it
//! from a Document for the window and for replay alike, so both draw the same picture. Heavy
//! per-vertex data (positions, fields, colours, uvs, ROI mask) is uploaded once through the
//! Renderer's setters; this struct only says how to show it.

#include <vector>

#include <Eigen/Core>

#include "engine/render/colormap.h"

namespace lapedit {

//! Straight (non-premultiplied) RGBA in [0, 1].
struct Rgba {
    float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};

enum class Shading {
    //! Interpolated vertex normals.
    Smooth,
    //! One normal per face (computed per triangle on the GPU).
    Flat,
};

//! Where the surface colour comes from.
enum class SurfaceColor {
    Uniform,
    //! Renderer::set_scalar_field through `colormap` over [field_min, field_max].
    ScalarField,
    //! Renderer::set_vertex_colors.
    VertexColors,
    //! Renderer::set_texture looked up through Renderer::set_uv.
    Texture,
};

enum class AnchorRole {
    //! Holds its vertex in place.
    Fixed,
    //! Moved by the user.
    Handle,
};

//! An anchor drawn at its target position (which may differ from its vertex while solving).
struct AnchorMarker {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    AnchorRole role = AnchorRole::Fixed;
    bool selected = false;
};

//! A set of mesh vertices drawn as dots of one colour; they follow update_positions (e.g. the
//! membrane's fixed points in red and the interpolated ones in yellow).
struct VertexPointSet {
    std::vector<int> vertices;
    Rgba color{1.0f, 0.0f, 0.0f, 1.0f};
    //! Diameter in logical pixels (times pixel_scale).
    float size = 6.0f;
};

struct ViewState {
    Rgba background{1.0f, 1.0f, 1.0f, 1.0f};
    //! Framebuffer pixels per logical pixel (the window's content scale on HiDPI screens);
    //! scales line widths, point sizes and the legend.
    float pixel_scale = 1.0f;

    // --- surface ---
    bool show_surface = true;
    Shading shading = Shading::Smooth;
    SurfaceColor color_source = SurfaceColor::Uniform;
    Rgba surface_color{0.72f, 0.76f, 0.84f, 1.0f};
    //! Headlight diffuse + specular; off shows the colours as they are.
    bool lighting = true;

    // --- wireframe overlay ---
    bool show_wireframe = false;
    //! Line width in logical pixels.
    float wireframe_width = 1.0f;
    Rgba wireframe_color{0.1f, 0.1f, 0.12f, 1.0f};

    // --- scalar field ---
    Colormap colormap = Colormap::Viridis;
    double field_min = 0.0;
    double field_max = 1.0;
    //! Colour of vertices whose value is NaN (the seed shows "empty" vertices in yellow).
    Rgba missing_color{1.0f, 0.9f, 0.1f, 1.0f};
    //! Colour bar with the range printed at its ends, when the field is shown.
    bool show_legend = true;
    //! The legend also shows a swatch of missing_color left of the bar (some values unknown).
    bool legend_unknown = false;
    Rgba legend_text_color{0.1f, 0.1f, 0.1f, 1.0f};

    // --- region of interest ---
    //! Tints the vertices of Renderer::set_roi_mask; `roi_color.a` is the tint strength.
    bool show_roi = false;
    Rgba roi_color{1.0f, 0.5f, 0.0f, 0.55f};

    // --- markers ---
    std::vector<AnchorMarker> anchors;
    //! Diameter in logical pixels; a selected anchor is drawn 1.4 times larger with a ring.
    float anchor_size = 12.0f;
    Rgba fixed_anchor_color{0.15f, 0.4f, 1.0f, 1.0f};
    Rgba handle_color{1.0f, 0.45f, 0.0f, 1.0f};
    Rgba selected_color{1.0f, 0.95f, 0.2f, 1.0f};
    std::vector<VertexPointSet> point_sets;

    // --- 2D parameterization view ---
    //! Draws the mesh at its uvs (Renderer::set_uv) in the z = 0 plane, flat and unlit; pair
    //! it with an orthographic camera such as make_uv_camera().
    bool uv_view = false;
};

}  // namespace lapedit
