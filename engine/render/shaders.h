#pragma once

//! \file Internal: the renderer's GLSL 330 programs (sources embedded, so no asset path can go
//! missing) and a small RAII program wrapper. Requires a current context.

#include <string>

namespace lapedit {

//! A linked GL program; uniform lookups are cached by the caller once after construction.
class ShaderProgram {
public:
    ShaderProgram() = default;
    //! Compiles and links; `geometry` may be empty. `name` appears in error messages.
    //! \throw RenderException with the GLSL info log.
    ShaderProgram(const std::string& name, const char* vertex, const char* geometry,
                  const char* fragment);
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    unsigned int id() const { return id_; }
    int uniform(const char* name) const;

private:
    unsigned int id_ = 0;
};

//! Surface: positions, normals and per-vertex data -> a geometry shader that adds face normals
//! and screen-space distances to the triangle's edges -> shading, colormap, texture, ROI tint
//! and the wireframe.
ShaderProgram make_mesh_program();
//! Screen-space-sized round markers (anchors, vertex point sets).
ShaderProgram make_point_program();
//! 2D overlay in pixel coordinates: the legend's bar, frame and digits.
ShaderProgram make_overlay_program();

}  // namespace lapedit
