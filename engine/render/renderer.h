#pragma once

//! \file The renderer: owns the GL programs and the mesh's buffers and draws a ViewState into
//! a RenderTarget. One per GL context, used only on the thread that owns the context, and
//! destroyed while that context is current (before the context itself).
//!
//! \code
//!   auto context = create_headless_context(800, 600);
//!   Renderer renderer;
//!   renderer.set_mesh(mesh);                       // buffers built once per topology
//!   RenderTarget target(800, 600);
//!   renderer.draw(view, camera, target);           // camera's aspect follows the target
//!   write_png("shot.png", target.read_pixels());
//!   renderer.update_positions(V, N);               // each drag frame: in place
//! \endcode

#include <memory>

#include "engine/geometry/mesh/mesh.h"
#include "engine/geometry/param/texture.h"
#include "engine/render/camera.h"
#include "engine/render/image.h"
#include "engine/render/mesh_buffers.h"
#include "engine/render/render_target.h"
#include "engine/render/view_state.h"

namespace lapedit {

class Renderer {
public:
    //! Compiles the programs and makes the colormap textures.
    //! \throw RenderException if no context is current, it is older than OpenGL 3.3 core, or a
    //! shader fails to compile.
    Renderer();
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    //! Builds the GPU buffers of `mesh` (positions, area-weighted normals, faces) and clears
    //! every per-vertex layer. Call once per topology; use update_positions while editing.
    void set_mesh(const Mesh& mesh);
    //! New positions V and normals N (both #V by 3) uploaded into the existing buffers.
    //! \throw InvalidInputException on a size mismatch or a non-finite value (nothing changes).
    void update_positions(const MatrixXd& V, const MatrixXd& N);
    //! As above with normals from compute_vertex_normals.
    void update_positions(const MatrixXd& V);

    //! Per-vertex scalar field (#V; NaN marks a vertex without a value, drawn in the
    //! ViewState's missing_color). Empty clears it.
    //! \throw InvalidInputException if the size is neither 0 nor #V.
    void set_scalar_field(const VectorXd& values);
    //! Per-vertex RGB in [0, 1] (#V by 3); empty clears.
    void set_vertex_colors(const MatrixXd& colors);
    //! Per-vertex texture coordinates (#V by 2), for the texture and the uv view; empty clears.
    void set_uv(const MatrixXd& uv);
    //! The faces the uv view draws (a parameterization may drop some: the seed's cut removes
    //! two); empty: every face. \throw InvalidInputException for a vertex id out of range.
    void set_uv_faces(const MatrixXi& F);
    //! Region-of-interest weights in [0, 1] per vertex (#V; 1 = inside); empty clears.
    void set_roi_mask(const VectorXd& mask);
    //! The texture looked up through the uvs (linear, mipmapped), repeated outside [0, 1],
    //! with engine/geometry/param/texture.h's convention: v = 0 is the bottom row of the image. An
    //! empty texture clears it.
    void set_texture(const Texture& texture);

    //! Draws `view` seen by `camera` (its viewport is taken from the target) into `target`
    //! and resolves it, ready for read_pixels() or blit_to_default_framebuffer().
    //! A colour source whose data is missing falls back to the uniform colour.
    //! \throw InvalidInputException if a point set names a vertex outside [0, #V).
    void draw(const ViewState& view, const Camera& camera, RenderTarget& target);

    //! Convenience for screenshots: draws into a target kept by the renderer (reallocated only
    //! when the size changes) and returns its pixels.
    Image render_image(const ViewState& view, const Camera& camera, int width, int height);

    int num_vertices() const;
    int num_faces() const;
    //! GL names of the mesh's buffers (for tests: updates must not create new ones).
    MeshBufferIds buffer_ids() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace lapedit
