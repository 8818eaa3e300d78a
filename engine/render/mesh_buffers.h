#pragma once

//! \file The GPU copy of a mesh: one buffer per vertex attribute, an index buffer, and a host
//! copy of what was uploaded (polyscope-style). Built once per mesh topology; positions,
//! normals and per-vertex data are then updated in place with glBufferSubData, never
//! reallocated (a rebuild per drag frame would cost more than the solve).

#include <vector>

#include "engine/geometry/core/types.h"

namespace lapedit {

//! GL object names, exposed so tests can check that updates happen in place.
struct MeshBufferIds {
    unsigned int position = 0;
    unsigned int normal = 0;
    unsigned int index = 0;
    unsigned int scalar = 0;
    unsigned int color = 0;
    unsigned int uv = 0;
    unsigned int uv_index = 0;  //!< the faces the parameterization kept (set_uv_faces)
    unsigned int roi = 0;
    unsigned int edge_mask = 0;          //!< buffer of the per-triangle edge bits (a polygon mesh)
    unsigned int edge_mask_texture = 0;  //!< its buffer texture
    unsigned int surface_vao = 0;
    unsigned int uv_vao = 0;
};

//! Attribute locations shared with the mesh program.
enum MeshAttribute : unsigned int {
    kAttribPosition = 0,
    kAttribNormal = 1,
    kAttribScalar = 2,
    kAttribColor = 3,
    kAttribUv = 4,
    kAttribRoi = 5,
};

//! Requires a current GL context for every call, including destruction.
class MeshBuffers {
public:
    MeshBuffers() = default;
    ~MeshBuffers();
    MeshBuffers(const MeshBuffers&) = delete;
    MeshBuffers& operator=(const MeshBuffers&) = delete;

    //! Releases previous buffers and creates new ones for V (#V by 3), N (#V by 3), F (#F by 3).
    void build(const MatrixXd& V, const MatrixXd& N, const MatrixXi& F);
    //! Same sizes as built; uploads in place.
    void update_positions(const MatrixXd& V, const MatrixXd& N);

    //! Optional per-vertex layers; each is allocated on first use and updated in place after.
    //! An empty argument disables the layer. Sizes are checked by the Renderer.
    void set_scalar(const VectorXd& values);
    void set_colors(const MatrixXd& colors);
    void set_uv(const MatrixXd& uv);
    //! The faces the uv view draws (#faces by 3); empty: all of them.
    void set_uv_faces(const MatrixXi& F);
    void set_roi(const VectorXd& mask);
    //! Which edges of each triangle the wireframe draws (#F bytes, bit k: the edge opposite
    //! corner k): a polygon mesh's sides, not its fan diagonals. Empty: every edge.
    void set_edge_mask(const std::vector<unsigned char>& mask);
    bool has_edge_mask() const { return ids_.edge_mask_texture != 0; }

    bool has_scalar() const { return has_scalar_; }
    bool has_colors() const { return has_colors_; }
    bool has_uv() const { return has_uv_; }
    bool has_roi() const { return has_roi_; }

    //! Binds the VAO whose positions are the 3D positions, or the uvs (z = 0), and draws.
    void draw(bool uv_positions) const;

    int num_vertices() const { return num_vertices_; }
    int num_faces() const { return num_faces_; }
    //! Positions as uploaded, x y z interleaved.
    const std::vector<float>& host_positions() const { return positions_; }
    MeshBufferIds ids() const { return ids_; }

private:
    void release();
    void upload(unsigned int& buffer, const std::vector<float>& data);
    void attach(unsigned int location, unsigned int buffer, int components, bool enable);

    MeshBufferIds ids_;
    int num_vertices_ = 0;
    int num_faces_ = 0;
    int num_uv_faces_ = 0;
    bool has_scalar_ = false, has_colors_ = false, has_uv_ = false, has_roi_ = false;
    std::vector<float> positions_, normals_, scratch_;
};

}  // namespace lapedit
