#include "engine/render/mesh_buffers.h"

#include <cmath>
#include <cstdint>

#include "engine/render/gl.h"

namespace lapedit {

namespace {

void to_floats(const MatrixXd& M, int cols, std::vector<float>& out) {
    out.resize(static_cast<size_t>(M.rows()) * cols);
    for (Eigen::Index i = 0; i < M.rows(); ++i)
        for (int k = 0; k < cols; ++k)
            out[cols * i + k] = static_cast<float>(M(i, k));
}

}  // namespace

MeshBuffers::~MeshBuffers() {
    release();
}

void MeshBuffers::release() {
    GLuint buffers[] = {ids_.position, ids_.normal, ids_.index,    ids_.scalar,
                        ids_.color,    ids_.uv,     ids_.uv_index, ids_.roi};
    for (GLuint b : buffers)
        if (b)
            glDeleteBuffers(1, &b);
    if (ids_.edge_mask)
        glDeleteBuffers(1, &ids_.edge_mask);
    if (ids_.edge_mask_texture)
        glDeleteTextures(1, &ids_.edge_mask_texture);
    GLuint arrays[] = {ids_.surface_vao, ids_.uv_vao};
    for (GLuint a : arrays)
        if (a)
            glDeleteVertexArrays(1, &a);
    ids_ = {};
    has_scalar_ = has_colors_ = has_uv_ = has_roi_ = false;
    num_vertices_ = num_faces_ = num_uv_faces_ = 0;
}

void MeshBuffers::upload(unsigned int& buffer, const std::vector<float>& data) {
    if (buffer == 0) {
        glGenBuffers(1, &buffer);
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_DYNAMIC_DRAW);
    } else {
        // Same vertex count as allocated: overwrite in place.
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferSubData(GL_ARRAY_BUFFER, 0, data.size() * sizeof(float), data.data());
    }
}

void MeshBuffers::attach(unsigned int location, unsigned int buffer, int components, bool enable) {
    for (GLuint vao : {ids_.surface_vao, ids_.uv_vao}) {
        glBindVertexArray(vao);
        if (enable) {
            glBindBuffer(GL_ARRAY_BUFFER, buffer);
            glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
            glEnableVertexAttribArray(location);
        } else {
            glDisableVertexAttribArray(location);
        }
    }
    glBindVertexArray(0);
}

void MeshBuffers::build(const MatrixXd& V, const MatrixXd& N, const MatrixXi& F) {
    release();
    num_vertices_ = static_cast<int>(V.rows());
    num_faces_ = num_uv_faces_ = static_cast<int>(F.rows());
    glGenVertexArrays(1, &ids_.surface_vao);
    glGenVertexArrays(1, &ids_.uv_vao);

    to_floats(V, 3, positions_);
    to_floats(N, 3, normals_);
    upload(ids_.position, positions_);
    upload(ids_.normal, normals_);

    std::vector<std::uint32_t> indices(3 * static_cast<size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            indices[3 * f + k] = static_cast<std::uint32_t>(F(f, k));
    glGenBuffers(1, &ids_.index);
    for (GLuint vao : {ids_.surface_vao, ids_.uv_vao}) {
        glBindVertexArray(vao);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids_.index);
    }
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t), indices.data(),
                 GL_STATIC_DRAW);

    glBindVertexArray(ids_.surface_vao);
    glBindBuffer(GL_ARRAY_BUFFER, ids_.position);
    glVertexAttribPointer(kAttribPosition, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(kAttribPosition);
    glBindBuffer(GL_ARRAY_BUFFER, ids_.normal);
    glVertexAttribPointer(kAttribNormal, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(kAttribNormal);
    // The uv VAO takes its positions from the uv buffer (set_uv); its normal is the constant
    // attribute value the renderer sets.
    glBindVertexArray(0);
}

void MeshBuffers::update_positions(const MatrixXd& V, const MatrixXd& N) {
    to_floats(V, 3, positions_);
    to_floats(N, 3, normals_);
    upload(ids_.position, positions_);
    upload(ids_.normal, normals_);
}

void MeshBuffers::set_scalar(const VectorXd& values) {
    has_scalar_ = values.size() > 0;
    if (has_scalar_) {
        scratch_.resize(2 * static_cast<size_t>(values.size()));
        for (Eigen::Index i = 0; i < values.size(); ++i) {
            const bool known = std::isfinite(values[i]);
            scratch_[2 * i] = known ? static_cast<float>(values[i]) : 0.0f;
            scratch_[2 * i + 1] = known ? 1.0f : 0.0f;
        }
        upload(ids_.scalar, scratch_);
    }
    attach(kAttribScalar, ids_.scalar, 2, has_scalar_);
}

void MeshBuffers::set_colors(const MatrixXd& colors) {
    has_colors_ = colors.rows() > 0;
    if (has_colors_) {
        to_floats(colors, 3, scratch_);
        upload(ids_.color, scratch_);
    }
    attach(kAttribColor, ids_.color, 3, has_colors_);
}

void MeshBuffers::set_uv(const MatrixXd& uv) {
    has_uv_ = uv.rows() > 0;
    if (has_uv_) {
        to_floats(uv, 2, scratch_);
        upload(ids_.uv, scratch_);
    }
    attach(kAttribUv, ids_.uv, 2, has_uv_);
    glBindVertexArray(ids_.uv_vao);
    if (has_uv_) {
        glBindBuffer(GL_ARRAY_BUFFER, ids_.uv);
        glVertexAttribPointer(kAttribPosition, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(kAttribPosition);
    } else {
        glDisableVertexAttribArray(kAttribPosition);
    }
    glBindVertexArray(0);
}

void MeshBuffers::set_roi(const VectorXd& mask) {
    has_roi_ = mask.size() > 0;
    if (has_roi_) {
        scratch_.resize(static_cast<size_t>(mask.size()));
        for (Eigen::Index i = 0; i < mask.size(); ++i)
            scratch_[i] = static_cast<float>(mask[i]);
        upload(ids_.roi, scratch_);
    }
    attach(kAttribRoi, ids_.roi, 1, has_roi_);
}

void MeshBuffers::set_edge_mask(const std::vector<unsigned char>& mask) {
    if (mask.empty()) {
        if (ids_.edge_mask)
            glDeleteBuffers(1, &ids_.edge_mask);
        if (ids_.edge_mask_texture)
            glDeleteTextures(1, &ids_.edge_mask_texture);
        ids_.edge_mask = ids_.edge_mask_texture = 0;
        return;
    }
    if (ids_.edge_mask == 0)
        glGenBuffers(1, &ids_.edge_mask);
    glBindBuffer(GL_TEXTURE_BUFFER, ids_.edge_mask);
    glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(mask.size()), mask.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    if (ids_.edge_mask_texture == 0)
        glGenTextures(1, &ids_.edge_mask_texture);
    glBindTexture(GL_TEXTURE_BUFFER, ids_.edge_mask_texture);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_R8UI, ids_.edge_mask);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
}

void MeshBuffers::set_uv_faces(const MatrixXi& F) {
    glBindVertexArray(ids_.uv_vao);
    if (F.rows() == 0) {
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids_.index);
        num_uv_faces_ = num_faces_;
    } else {
        std::vector<std::uint32_t> indices(3 * static_cast<size_t>(F.rows()));
        for (Eigen::Index f = 0; f < F.rows(); ++f)
            for (int k = 0; k < 3; ++k)
                indices[3 * f + k] = static_cast<std::uint32_t>(F(f, k));
        if (ids_.uv_index == 0)
            glGenBuffers(1, &ids_.uv_index);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids_.uv_index);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(std::uint32_t),
                     indices.data(), GL_STATIC_DRAW);
        num_uv_faces_ = static_cast<int>(F.rows());
    }
    glBindVertexArray(0);
}

void MeshBuffers::draw(bool uv_positions) const {
    if (num_faces_ == 0 || (uv_positions && !has_uv_))
        return;
    glBindVertexArray(uv_positions ? ids_.uv_vao : ids_.surface_vao);
    glDrawElements(GL_TRIANGLES, 3 * (uv_positions ? num_uv_faces_ : num_faces_), GL_UNSIGNED_INT,
                   nullptr);
    glBindVertexArray(0);
}

}  // namespace lapedit
