#pragma once

//! \file What panels and tools read: the editor (document, status, figures) and what only the
//! window knows (mesh path, frame time, sizes, the picker). Read-only by construction.

#include <functional>
#include <optional>
#include <string>

#include "engine/edit/editor.h"
#include "engine/render/picking.h"

namespace lapedit::ui {

struct EditorView {
    explicit EditorView(const Editor& shown) : editor(shown) {}

    const Editor& editor;
    std::string mesh_path;
    std::string session_path;        //!< "" until saved or opened
    bool unsaved = false;            //!< edits since the last save
    bool has_vertex_colors = false;  //!< the mesh file came with vertex colours (PLY)
    std::string recovery_offer;      //!< non-empty: a recovery file to restore (its description)
    double frame_ms = 0;
    //! The 3D view: its top-left corner in window units and its size in framebuffer pixels
    //! (the camera's viewport). The side panel covers the rest of the window.
    double viewport_x = 0, viewport_y = 0;
    int viewport_width = 1, viewport_height = 1;
    float pixel_scale = 1.0f;    //!< framebuffer pixels per window unit
    double bbox_diagonal = 1.0;  //!< of the rest mesh
    //! The surface point under viewport pixel (x, y) on the displayed positions.
    std::function<std::optional<PickHit>(double x, double y)> pick;
    //! Vertices within `radius` (world units) of `vertex` along the surface (brushes).
    std::function<std::vector<int>(int vertex, double radius)> geodesic_disk;
    //! A cursor position (window units, as ImGui reports it) in viewport framebuffer pixels.
    Eigen::Vector2d to_viewport(double window_x, double window_y) const {
        return {(window_x - viewport_x) * pixel_scale, (window_y - viewport_y) * pixel_scale};
    }
    bool in_viewport(double window_x, double window_y) const {
        const Eigen::Vector2d p = to_viewport(window_x, window_y);
        return p.x() >= 0 && p.y() >= 0 && p.x() < viewport_width && p.y() < viewport_height;
    }
    //! Displayed positions (#V by 3).
    const MatrixXd& positions() const { return editor.display_positions(); }
    const Document& doc() const { return editor.document(); }
};

}  // namespace lapedit::ui
