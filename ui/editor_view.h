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
    const Editor& editor;
    std::string mesh_path;
    std::string session_path;    //!< "" until saved or opened
    bool unsaved = false;        //!< edits since the last save
    std::string recovery_offer;  //!< non-empty: a recovery file to restore (its description)
    double frame_ms = 0;
    int framebuffer_width = 1, framebuffer_height = 1;
    float pixel_scale = 1.0f;    //!< framebuffer pixels per window unit
    double bbox_diagonal = 1.0;  //!< of the rest mesh
    //! The surface point under framebuffer pixel (x, y) on the displayed positions.
    std::function<std::optional<PickHit>(double x, double y)> pick;
    //! Vertices within `radius` (world units) of `vertex` along the surface (brushes).
    std::function<std::vector<int>(int vertex, double radius)> geodesic_disk;
    //! Displayed positions (#V by 3).
    const MatrixXd& positions() const { return editor.display_positions(); }
    const Document& doc() const { return editor.document(); }
};

}  // namespace lapedit::ui
