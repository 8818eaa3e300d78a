#include "engine/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/render/colormap.h"
#include "engine/render/font.h"
#include "engine/render/gl.h"
#include "engine/render/normals.h"
#include "engine/render/render_error.h"
#include "engine/render/shaders.h"

namespace lapedit {

namespace {

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) {
    return m.cast<float>();
}

void set_color(int location, const Rgba& c) {
    glUniform4f(location, c.r, c.g, c.b, c.a);
}

// Floats per marker vertex: position 3, colour 4, size 1, ring 1 (attributes 0 to 3).
constexpr int kPointStride = 9;
constexpr int kPointAttributes[] = {3, 4, 1, 1};
// Floats per overlay vertex: pixel 2, colour 4, colormap coordinate 1 (attributes 0 to 2).
constexpr int kOverlayStride = 7;
constexpr int kOverlayAttributes[] = {2, 4, 1};

// Makes `vao` and its `vbo` of interleaved float vertices, `stride` floats each, whose
// attribute i is `sizes[i]` floats following those before it. Leaves both bound.
void make_float_stream(GLuint& vao, GLuint& vbo, int stride, std::span<const int> sizes) {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &vbo);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    const GLsizei bytes = stride * sizeof(float);
    size_t offset = 0;
    for (GLuint i = 0; i < sizes.size(); ++i) {
        glVertexAttribPointer(i, sizes[i], GL_FLOAT, GL_FALSE, bytes,
                              reinterpret_cast<void*>(offset * sizeof(float)));
        offset += sizes[i];
    }
    for (GLuint i = 0; i < sizes.size(); ++i)
        glEnableVertexAttribArray(i);
}

void push_rect(std::vector<float>& out, const PixelRect& r, const Rgba& c, float t0 = -1.0f,
               float t1 = -1.0f) {
    const float x0 = r.x, y0 = r.y, x1 = r.x + r.w, y1 = r.y + r.h;
    const float corners[6][3] = {{x0, y0, t0}, {x1, y0, t1}, {x1, y1, t1},
                                 {x0, y0, t0}, {x1, y1, t1}, {x0, y1, t0}};
    for (const auto& v : corners)
        out.insert(out.end(), {v[0], v[1], c.r, c.g, c.b, c.a, v[2]});
}

//! `V` in `frame`'s coordinates: `V` itself for the identity frame, else a copy in `scratch`.
const MatrixXd& in_frame(const GeometryFrame& frame, const MatrixXd& V, MatrixXd& scratch) {
    if (frame.identity())
        return V;
    scratch = frame.to_local(V);
    return scratch;
}

}  // namespace

struct Renderer::Impl {
    ShaderProgram mesh_program = make_mesh_program();
    ShaderProgram point_program = make_point_program();
    ShaderProgram overlay_program = make_overlay_program();
    MeshBuffers buffers;
    MatrixXi faces;
    GeometryFrame frame;  // of the mesh: the buffers hold its frame coordinates
    MatrixXd normals;     // scratch for update_positions(V)
    MatrixXd uv;          // host copy: point sets are drawn at their uvs in the uv view
    GLuint colormaps[4] = {};
    GLuint texture = 0;
    bool has_texture = false;
    GLuint point_vao = 0, point_vbo = 0;
    GLuint overlay_vao = 0, overlay_vbo = 0;
    std::unique_ptr<RenderTarget> screenshot_target;
    std::vector<float> stream;  // scratch for markers and overlay

    Impl() {
        for (Colormap map :
             {Colormap::Viridis, Colormap::Coolwarm, Colormap::Reds, Colormap::ThreeChannel}) {
            GLuint& tex = colormaps[static_cast<int>(map)];
            glGenTextures(1, &tex);
            glBindTexture(GL_TEXTURE_1D, tex);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, kColormapSize, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                         colormap_table(map).data());
            glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        }
        glBindTexture(GL_TEXTURE_1D, 0);
        glGenTextures(1, &texture);

        make_float_stream(point_vao, point_vbo, kPointStride, kPointAttributes);
        make_float_stream(overlay_vao, overlay_vbo, kOverlayStride, kOverlayAttributes);
        glBindVertexArray(0);
        glBindBuffer(GL_ARRAY_BUFFER, 0);
    }

    ~Impl() {
        screenshot_target.reset();
        glDeleteTextures(4, colormaps);
        glDeleteTextures(1, &texture);
        glDeleteBuffers(1, &point_vbo);
        glDeleteBuffers(1, &overlay_vbo);
        glDeleteVertexArrays(1, &point_vao);
        glDeleteVertexArrays(1, &overlay_vao);
    }

    void draw_mesh(const ViewState& view, const Eigen::Matrix4f& V, const Eigen::Matrix4f& P,
                   int width, int height);
    void draw_markers(const ViewState& view, const Camera& camera, const Eigen::Matrix4f& V,
                      const Eigen::Matrix4f& P);
    void draw_legend(const ViewState& view, int width, int height);
};

void Renderer::Impl::draw_mesh(const ViewState& view, const Eigen::Matrix4f& V,
                               const Eigen::Matrix4f& P, int width, int height) {
    if (buffers.num_faces() == 0 || !(view.show_surface || view.show_wireframe))
        return;
    if (view.uv_view && !buffers.has_uv())
        return;

    int source = 0;
    switch (view.color_source) {
        case SurfaceColor::Uniform:
            break;
        case SurfaceColor::ScalarField:
            source = buffers.has_scalar() ? 1 : 0;
            break;
        case SurfaceColor::VertexColors:
            source = buffers.has_colors() ? 2 : 0;
            break;
        case SurfaceColor::Texture:
            source = has_texture && buffers.has_uv() ? 3 : 0;
            break;
    }

    const ShaderProgram& p = mesh_program;
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, V.data());
    glUniformMatrix4fv(p.uniform("u_projection"), 1, GL_FALSE, P.data());
    glUniform2f(p.uniform("u_viewport"), static_cast<float>(width), static_cast<float>(height));
    glUniform1i(p.uniform("u_color_source"), source);
    set_color(p.uniform("u_base_color"), view.surface_color);
    glUniform1i(p.uniform("u_lighting"), view.lighting && !view.uv_view);
    glUniform1i(p.uniform("u_flat"), view.shading == Shading::Flat);
    glUniform1i(p.uniform("u_show_surface"), view.show_surface);
    glUniform1i(p.uniform("u_wireframe"), view.show_wireframe);
    glUniform1f(p.uniform("u_wire_width"), view.wireframe_width * view.pixel_scale);
    set_color(p.uniform("u_wire_color"), view.wireframe_color);
    glUniform2f(p.uniform("u_field_range"), static_cast<float>(view.field_min),
                static_cast<float>(view.field_max));
    set_color(p.uniform("u_missing_color"), view.missing_color);
    glUniform1i(p.uniform("u_roi"), view.show_roi && buffers.has_roi());
    set_color(p.uniform("u_roi_color"), view.roi_color);
    glUniform1i(p.uniform("u_colormap"), 0);
    glUniform1i(p.uniform("u_texture"), 1);
    // Unit 2 is the edge mask's alone (a sampler type per unit).
    glUniform1i(p.uniform("u_edge_mask"), 2);
    glUniform1i(p.uniform("u_use_edge_mask"), buffers.has_edge_mask() && !view.uv_view);

    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_1D, colormaps[static_cast<int>(view.colormap)]);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, texture);
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_BUFFER, buffers.ids().edge_mask_texture);
    glActiveTexture(GL_TEXTURE0);

    // Values of the attributes whose arrays are off (generic attribute state, not VAO state).
    glVertexAttrib3f(kAttribNormal, 0.0f, 0.0f, 1.0f);
    glVertexAttrib2f(kAttribScalar, 0.0f, 1.0f);
    glVertexAttrib3f(kAttribColor, 1.0f, 1.0f, 1.0f);
    glVertexAttrib2f(kAttribUv, 0.0f, 0.0f);
    glVertexAttrib1f(kAttribRoi, 0.0f);

    if (view.show_surface) {
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_TRUE);
        glDisable(GL_BLEND);
    } else {
        // Lines only: every edge shows, front or back (as in the seed's parameterization view).
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    }
    buffers.draw(view.uv_view);
    glDisable(GL_BLEND);
}

void Renderer::Impl::draw_markers(const ViewState& view, const Camera& camera,
                                  const Eigen::Matrix4f& V, const Eigen::Matrix4f& P) {
    stream.clear();
    const std::vector<float>& positions = buffers.host_positions();
    for (const VertexPointSet& set : view.point_sets)
        for (int v : set.vertices) {
            float x, y, z;
            if (view.uv_view) {
                x = static_cast<float>(uv(v, 0)), y = static_cast<float>(uv(v, 1)), z = 0.0f;
            } else {
                x = positions[3 * v], y = positions[3 * v + 1], z = positions[3 * v + 2];
            }
            stream.insert(stream.end(), {x, y, z, set.color.r, set.color.g, set.color.b,
                                         set.color.a, set.size * view.pixel_scale, 0.0f});
        }
    if (!view.uv_view)
        for (const AnchorMarker& a : view.anchors) {
            const Rgba& c =
                a.role == AnchorRole::Handle ? view.handle_color : view.fixed_anchor_color;
            const float size = view.anchor_size * view.pixel_scale * (a.selected ? 1.4f : 1.0f);
            // Anchors are world points; the buffers and the camera are in the mesh's frame.
            const Vector3d q = frame.identity()
                                   ? a.position
                                   : Vector3d((a.position - frame.centre) / frame.scale());
            stream.insert(stream.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()),
                                         static_cast<float>(q.z()), c.r, c.g, c.b, c.a, size,
                                         a.selected ? 1.0f : 0.0f});
        }
    if (stream.empty())
        return;

    const bool ortho = camera.pose().projection == Projection::Orthographic;
    const double per_pixel = ortho ? camera.pixel_size_at_target()
                                   : camera.pixel_size_at_target() / camera.pose().distance;
    const ShaderProgram& p = point_program;
    glUseProgram(p.id());
    glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, V.data());
    glUniformMatrix4fv(p.uniform("u_projection"), 1, GL_FALSE, P.data());
    glUniform1i(p.uniform("u_orthographic"), ortho);
    glUniform1f(p.uniform("u_world_per_pixel"), static_cast<float>(per_pixel));
    set_color(p.uniform("u_ring_color"), view.selected_color);

    glEnable(GL_PROGRAM_POINT_SIZE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(point_vao);
    glBindBuffer(GL_ARRAY_BUFFER, point_vbo);
    // Orphan and refill: a few hundred markers a frame, never worth keeping.
    glBufferData(GL_ARRAY_BUFFER, stream.size() * sizeof(float), stream.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(stream.size() / kPointStride));
    glBindVertexArray(0);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
}

void Renderer::Impl::draw_legend(const ViewState& view, int width, int height) {
    const float s = view.pixel_scale;
    const float font = std::max(1.0f, std::round(2.0f * s));
    const float bar_w = std::round(std::min(0.4f * width, 320.0f * s));
    const float bar_h = std::round(14.0f * s);
    const float margin = std::round(12.0f * s);
    const float gap = std::round(4.0f * s);
    const float label_h = kGlyphHeight * font;
    if (bar_w < 40.0f || height < bar_h + label_h + 2 * margin)
        return;
    const float bar_x = std::round(0.5f * (width - bar_w));
    const float bar_y = height - margin - label_h - gap - bar_h;
    const float frame = std::max(1.0f, std::round(s));

    stream.clear();
    const Rgba& ink = view.legend_text_color;
    // A backing panel in the background colour keeps the labels readable over the mesh.
    Rgba panel = view.background;
    panel.a = 0.85f;
    const float pad = gap + frame;
    push_rect(stream, {bar_x - pad, bar_y - pad, bar_w + 2 * pad, bar_h + gap + label_h + 2 * pad},
              panel);
    push_rect(stream, {bar_x - frame, bar_y - frame, bar_w + 2 * frame, bar_h + 2 * frame}, ink);
    push_rect(stream, {bar_x, bar_y, bar_w, bar_h}, ink, 0.0f, 1.0f);
    if (view.legend_unknown) {
        // The unknown values' colour, apart from the bar: it is not a value of the range.
        const float sx = bar_x - pad - 2 * gap - bar_h;
        push_rect(stream, {sx - pad, bar_y - pad, bar_h + 2 * pad, bar_h + 2 * pad}, panel);
        push_rect(stream, {sx - frame, bar_y - frame, bar_h + 2 * frame, bar_h + 2 * frame}, ink);
        push_rect(stream, {sx, bar_y, bar_h, bar_h}, view.missing_color);
    }
    const std::string lo = format_legend_value(view.field_min);
    const std::string hi = format_legend_value(view.field_max);
    const float label_y = bar_y + bar_h + gap;
    for (const PixelRect& r : layout_text(lo, bar_x, label_y, font))
        push_rect(stream, r, ink);
    for (const PixelRect& r : layout_text(hi, bar_x + bar_w - text_width(hi, font), label_y, font))
        push_rect(stream, r, ink);

    const ShaderProgram& p = overlay_program;
    glUseProgram(p.id());
    glUniform2f(p.uniform("u_viewport"), static_cast<float>(width), static_cast<float>(height));
    glUniform1i(p.uniform("u_colormap"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_1D, colormaps[static_cast<int>(view.colormap)]);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glBindVertexArray(overlay_vao);
    glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
    glBufferData(GL_ARRAY_BUFFER, stream.size() * sizeof(float), stream.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(stream.size() / kOverlayStride));
    glBindVertexArray(0);
    glDisable(GL_BLEND);
}

Renderer::Renderer() {
    const GLubyte* version = glGetString(GL_VERSION);
    if (!version)
        throw RenderException("Renderer: no current OpenGL context");
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    if (major < 3 || (major == 3 && minor < 3))
        throw RenderException(std::string("Renderer: OpenGL 3.3 core needed, the context has ") +
                              reinterpret_cast<const char*>(version));
    impl_ = std::make_unique<Impl>();
}

Renderer::~Renderer() = default;

namespace {

// Bit k of triangle f: its edge opposite corner k is a side of its polygon (not a fan
// diagonal). Empty for a triangle mesh: every edge is drawn.
std::vector<unsigned char> polygon_edge_mask(const Mesh& mesh) {
    std::vector<unsigned char> mask;
    if (!mesh.has_polygons())
        return mask;
    const MatrixXi& E = mesh.polygons().edges;
    const auto is_side = [&](int a, int b) {
        const int lo = std::min(a, b), hi = std::max(a, b);
        int first = 0, count = static_cast<int>(E.rows());
        while (count > 0) {  // lower bound on the sorted rows
            const int step = count / 2, mid = first + step;
            if (E(mid, 0) < lo || (E(mid, 0) == lo && E(mid, 1) < hi)) {
                first = mid + 1;
                count -= step + 1;
            } else {
                count = step;
            }
        }
        return first < E.rows() && E(first, 0) == lo && E(first, 1) == hi;
    };
    const MatrixXi& F = mesh.faces();
    mask.resize(static_cast<std::size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        unsigned char bits = 0;
        for (int k = 0; k < 3; ++k) {
            if (is_side(F(f, (k + 1) % 3), F(f, (k + 2) % 3)))
                bits |= static_cast<unsigned char>(1u << k);
        }
        mask[static_cast<std::size_t>(f)] = bits;
    }
    return mask;
}

}  // namespace

void Renderer::set_mesh(const Mesh& mesh) {
    // Far from the origin or of an extreme size, positions are uploaded in the mesh's frame
    // (32-bit floats hold them there) and draw() views them through Camera::in_frame.
    impl_->frame = frame_of(mesh);
    MatrixXd N, scratch;
    const MatrixXd& P = in_frame(impl_->frame, mesh.positions(), scratch);
    compute_vertex_normals(P, mesh.faces(), N);
    impl_->buffers.build(P, N, mesh.faces());
    impl_->buffers.set_edge_mask(polygon_edge_mask(mesh));
    impl_->faces = mesh.faces();
    impl_->uv.resize(0, 2);
}

void Renderer::update_positions(const MatrixXd& V, const MatrixXd& N) {
    const int n = impl_->buffers.num_vertices();
    if (V.rows() != n || V.cols() != 3 || N.rows() != n || N.cols() != 3)
        throw InvalidInputException("Renderer::update_positions: V and N must be " +
                                    std::to_string(n) + " by 3, got " + std::to_string(V.rows()) +
                                    " by " + std::to_string(V.cols()) + " and " +
                                    std::to_string(N.rows()) + " by " + std::to_string(N.cols()));
    if (!V.allFinite() || !N.allFinite())
        throw InvalidInputException(
            "Renderer::update_positions: a position or normal is not finite");
    MatrixXd scratch;
    impl_->buffers.update_positions(in_frame(impl_->frame, V, scratch), N);
}

void Renderer::update_positions(const MatrixXd& V) {
    if (V.rows() != impl_->buffers.num_vertices() || V.cols() != 3)
        throw InvalidInputException("Renderer::update_positions: V must be " +
                                    std::to_string(impl_->buffers.num_vertices()) + " by 3, got " +
                                    std::to_string(V.rows()) + " by " + std::to_string(V.cols()));
    // Unit normals are the same in the frame, where cross products cannot overflow.
    MatrixXd scratch;
    compute_vertex_normals(in_frame(impl_->frame, V, scratch), impl_->faces, impl_->normals);
    update_positions(V, impl_->normals);
}

namespace {

void check_rows(Eigen::Index rows, Eigen::Index cols, Eigen::Index want_cols, int n,
                const char* who) {
    if (rows != 0 && (rows != n || cols != want_cols))
        throw InvalidInputException(std::string(who) + ": expected " + std::to_string(n) + " by " +
                                    std::to_string(want_cols) + " (or empty), got " +
                                    std::to_string(rows) + " by " + std::to_string(cols));
}

}  // namespace

void Renderer::set_scalar_field(const VectorXd& values) {
    check_rows(values.size(), 1, 1, num_vertices(), "Renderer::set_scalar_field");
    impl_->buffers.set_scalar(values);
}

void Renderer::set_vertex_colors(const MatrixXd& colors) {
    check_rows(colors.rows(), colors.cols(), 3, num_vertices(), "Renderer::set_vertex_colors");
    impl_->buffers.set_colors(colors);
}

void Renderer::set_uv(const MatrixXd& uv) {
    check_rows(uv.rows(), uv.cols(), 2, num_vertices(), "Renderer::set_uv");
    if (uv.rows() > 0 && !uv.allFinite())
        throw InvalidInputException("Renderer::set_uv: a texture coordinate is not finite");
    impl_->buffers.set_uv(uv);
    impl_->uv = uv;
}

void Renderer::set_uv_faces(const MatrixXi& F) {
    if (F.rows() > 0 && (F.cols() != 3 || F.minCoeff() < 0 || F.maxCoeff() >= num_vertices()))
        throw InvalidInputException("Renderer::set_uv_faces: need #F by 3 ids in [0, #V)");
    impl_->buffers.set_uv_faces(F);
}

void Renderer::set_roi_mask(const VectorXd& mask) {
    check_rows(mask.size(), 1, 1, num_vertices(), "Renderer::set_roi_mask");
    impl_->buffers.set_roi(mask);
}

void Renderer::set_texture(const Texture& texture) {
    impl_->has_texture = !texture.empty();
    if (!impl_->has_texture)
        return;
    // GL's texture row 0 is v = 0, the bottom of the picture.
    const Texture flipped = flipped_vertically(texture);
    glBindTexture(GL_TEXTURE_2D, impl_->texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, flipped.width, flipped.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, flipped.rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glBindTexture(GL_TEXTURE_2D, 0);
}

void Renderer::draw(const ViewState& view, const Camera& camera, RenderTarget& target) {
    const int n = num_vertices();
    for (const VertexPointSet& set : view.point_sets)
        for (int v : set.vertices)
            if (v < 0 || v >= n)
                throw InvalidInputException("Renderer::draw: point set vertex " +
                                            std::to_string(v) + " is outside [0, " +
                                            std::to_string(n) + ")");
    const bool uv_points = view.uv_view && impl_->uv.rows() == n;

    // The uv view draws uvs, which are not in the mesh's frame.
    Camera cam = view.uv_view || impl_->frame.identity()
                     ? camera
                     : camera.in_frame(impl_->frame.centre, impl_->frame.scale());
    cam.set_viewport(target.width(), target.height());
    const Eigen::Matrix4f V = to_float(cam.view_matrix());
    const Eigen::Matrix4f P = to_float(cam.projection_matrix());

    target.bind_for_drawing();
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glClearColor(view.background.r, view.background.g, view.background.b, view.background.a);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    impl_->draw_mesh(view, V, P, target.width(), target.height());
    if (!view.uv_view || uv_points)
        impl_->draw_markers(view, cam, V, P);
    if (view.show_legend && view.color_source == SurfaceColor::ScalarField &&
        impl_->buffers.has_scalar())
        impl_->draw_legend(view, target.width(), target.height());

    glUseProgram(0);
    target.resolve();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image Renderer::render_image(const ViewState& view, const Camera& camera, int width, int height) {
    if (!impl_->screenshot_target)
        impl_->screenshot_target = std::make_unique<RenderTarget>(width, height);
    else
        impl_->screenshot_target->resize(width, height);
    draw(view, camera, *impl_->screenshot_target);
    return impl_->screenshot_target->read_pixels();
}

int Renderer::num_vertices() const {
    return impl_->buffers.num_vertices();
}

int Renderer::num_faces() const {
    return impl_->buffers.num_faces();
}

MeshBufferIds Renderer::buffer_ids() const {
    return impl_->buffers.ids();
}

}  // namespace lapedit
