#include "engine/render/shaders.h"

#include <algorithm>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "engine/render/gl.h"
#include "engine/render/render_error.h"

namespace lapedit {

namespace {

// What one stage passes to the next, declared once: `out` in the stage that writes it, `in` in
// the stage that reads it (the geometry stage reads one per corner of its triangle: arrays).
struct Varying {
    const char* interpolation;  // "" (smooth), "flat " or "noperspective "
    const char* type;
    const char* name;
};
using Interface = std::span<const Varying>;

// Mesh: vertex stage to geometry stage.
constexpr Varying kMeshCorner[] = {{"", "vec3", "v_view_pos"}, {"", "vec3", "v_normal"},
                                   {"", "vec2", "v_scalar"},   {"", "vec3", "v_color"},
                                   {"", "vec2", "v_uv"},       {"", "float", "v_roi"}};

// Mesh: geometry stage to fragment stage.
constexpr Varying kMeshSurface[] = {{"", "vec3", "f_normal"},
                                    {"flat ", "vec3", "f_face_normal"},
                                    {"noperspective ", "vec3", "f_edge"},
                                    {"", "vec2", "f_scalar"},
                                    {"", "vec3", "f_color"},
                                    {"", "vec2", "f_uv"},
                                    {"", "float", "f_roi"}};

constexpr Varying kPointVaryings[] = {
    {"", "vec4", "v_color"}, {"", "float", "v_size"}, {"", "float", "v_ring"}};

constexpr Varying kOverlayVaryings[] = {{"", "vec4", "v_color"}, {"", "float", "v_t"}};

// `vars` declared with `storage` ("in", "out"), each name followed by `suffix` ("[]").
std::string declare(Interface vars, const char* storage, const char* suffix = "") {
    std::string out;
    for (const Varying& v : vars)
        out +=
            std::string(v.interpolation) + storage + " " + v.type + " " + v.name + suffix + ";\n";
    return out;
}

// A stage's source: GLSL 330, the declarations of what it reads and writes, then its code.
std::string stage(const std::string& declarations, const char* code) {
    return "#version 330 core\n" + declarations + code;
}

// ---------------------------------------------------------------------------------------------
// Mesh. Wireframe choice: a geometry shader over the indexed triangles, not an unindexed draw
// with per-corner barycentrics. It keeps one vertex per mesh vertex, so update_positions uploads
// #V positions (not 3·#F) in place; it measures each fragment's distance to the triangle's edges
// in window pixels (Baerentzen et al., "Single-pass wireframe rendering"), so lines have the
// same width whatever the triangle's shape or slant; and the same stage gives exact flat-shading
// face normals.
// ---------------------------------------------------------------------------------------------
// Writes kMeshCorner.
constexpr const char* kMeshVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_scalar;  // value, 1 = known / 0 = missing
layout(location = 3) in vec3 a_color;
layout(location = 4) in vec2 a_uv;
layout(location = 5) in float a_roi;
uniform mat4 u_view;
uniform mat4 u_projection;
void main() {
    vec4 p = u_view * vec4(a_position, 1.0);
    v_view_pos = p.xyz;
    v_normal = mat3(u_view) * a_normal;
    v_scalar = a_scalar;
    v_color = a_color;
    v_uv = a_uv;
    v_roi = a_roi;
    gl_Position = u_projection * p;
}
)";

// Reads kMeshCorner (per corner), writes kMeshSurface.
constexpr const char* kMeshGeometry = R"(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
uniform vec2 u_viewport;
uniform bool u_use_edge_mask;
uniform usamplerBuffer u_edge_mask;
void main() {
    vec2 s[3];
    bool visible = true;
    for (int i = 0; i < 3; ++i) {
        vec4 c = gl_in[i].gl_Position;
        visible = visible && c.w > 0.0;
        s[i] = 0.5 * u_viewport * (c.xy / max(c.w, 1e-20));
    }
    vec2 e0 = s[2] - s[1], e1 = s[0] - s[2], e2 = s[1] - s[0];
    float area2 = abs(e2.x * (-e1.y) - e2.y * (-e1.x));
    // Altitude of each corner over its opposite edge, in pixels; a triangle crossing the eye
    // plane gets no lines rather than wrong ones.
    vec3 h = visible ? area2 / max(vec3(length(e0), length(e1), length(e2)), vec3(1e-12))
                     : vec3(1e9);
    vec3 fn = normalize(cross(v_view_pos[1] - v_view_pos[0], v_view_pos[2] - v_view_pos[0]));
    // A polygon's fan diagonal is no edge of the mesh: its distance is "far" at every corner.
    uint mask = u_use_edge_mask ? texelFetch(u_edge_mask, gl_PrimitiveIDIn).r : 7u;
    vec3 hidden = vec3((mask & 1u) == 0u ? 1e9 : 0.0, (mask & 2u) == 0u ? 1e9 : 0.0,
                       (mask & 4u) == 0u ? 1e9 : 0.0);
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        f_normal = v_normal[i];
        f_face_normal = fn;
        f_edge = vec3(i == 0 ? h.x : 0.0, i == 1 ? h.y : 0.0, i == 2 ? h.z : 0.0) + hidden;
        f_scalar = v_scalar[i];
        f_color = v_color[i];
        f_uv = v_uv[i];
        f_roi = v_roi[i];
        EmitVertex();
    }
    EndPrimitive();
}
)";

// Reads kMeshSurface.
constexpr const char* kMeshFragment = R"(
uniform int u_color_source;  // 0 uniform, 1 scalar field, 2 vertex colours, 3 texture
uniform vec4 u_base_color;
uniform bool u_lighting;
uniform bool u_flat;
uniform bool u_show_surface;
uniform bool u_wireframe;
uniform float u_wire_width;
uniform vec4 u_wire_color;
uniform vec2 u_field_range;
uniform vec4 u_missing_color;
uniform sampler1D u_colormap;
uniform sampler2D u_texture;
uniform bool u_roi;
uniform vec4 u_roi_color;
out vec4 frag_color;

vec3 colormap(float value) {
    float span = u_field_range.y - u_field_range.x;
    float t = span > 0.0 ? clamp((value - u_field_range.x) / span, 0.0, 1.0) : 0.5;
    return texture(u_colormap, (t * 255.0 + 0.5) / 256.0).rgb;  // texel centres
}

void main() {
    vec3 base = u_base_color.rgb;
    if (u_color_source == 1)
        base = f_scalar.y < 0.5 ? u_missing_color.rgb : colormap(f_scalar.x);
    else if (u_color_source == 2)
        base = f_color;
    else if (u_color_source == 3)
        base = texture(u_texture, f_uv).rgb;
    if (u_roi)
        base = mix(base, u_roi_color.rgb, u_roi_color.a * clamp(f_roi, 0.0, 1.0));

    vec3 color = base;
    if (u_lighting) {
        // Directional headlight along the view axis, two-sided. A constant light and view
        // direction keeps each face of flat shading one colour.
        vec3 n = normalize(u_flat ? f_face_normal : f_normal);
        if (!gl_FrontFacing)
            n = -n;
        float diffuse = max(n.z, 0.0);
        float specular = 0.18 * pow(diffuse, 48.0);
        color = base * (0.25 + 0.75 * diffuse) + vec3(specular);
    }

    float alpha = 1.0;
    if (u_wireframe) {
        float d = min(min(f_edge.x, f_edge.y), f_edge.z);
        float half_width = 0.5 * u_wire_width;
        float line = 1.0 - smoothstep(half_width - 0.5, half_width + 0.5, d);
        if (u_show_surface) {
            color = mix(color, u_wire_color.rgb, line * u_wire_color.a);
        } else {
            if (line < 0.004)
                discard;
            color = u_wire_color.rgb;
            alpha = line * u_wire_color.a;
        }
    }
    frag_color = vec4(color, alpha);
}
)";

// ---------------------------------------------------------------------------------------------
// Writes kPointVaryings.
constexpr const char* kPointVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in float a_size;
layout(location = 3) in float a_ring;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform bool u_orthographic;
uniform float u_world_per_pixel;  // at unit depth (perspective) or everywhere (orthographic)
void main() {
    vec4 p = u_view * vec4(a_position, 1.0);
    // Pull the dot towards the eye by its radius, so it sits on the surface instead of being
    // cut by it, and a dot behind the surface stays hidden.
    float radius = 0.5 * a_size * u_world_per_pixel * (u_orthographic ? 1.0 : -p.z);
    p.xyz += radius * (u_orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-p.xyz));
    gl_Position = u_projection * p;
    gl_PointSize = a_size;
    v_color = a_color;
    v_size = a_size;
    v_ring = a_ring;
}
)";

// Reads kPointVaryings.
constexpr const char* kPointFragment = R"(
uniform vec4 u_ring_color;
out vec4 frag_color;
void main() {
    vec2 p = 2.0 * gl_PointCoord - 1.0;
    float r = length(p);
    float pixel = 2.0 / v_size;
    float coverage = 1.0 - smoothstep(1.0 - pixel, 1.0, r);
    if (coverage <= 0.0)
        discard;
    vec3 color = v_color.rgb;
    if (v_ring > 0.5 && r > 0.62)
        color = u_ring_color.rgb;
    // A dark outline of about a pixel keeps the dot readable on any surface colour; small dots
    // keep at least three quarters of their radius in colour.
    float outline = min(1.2 * pixel, 0.25);
    color = mix(color, vec3(0.05), smoothstep(1.0 - outline - 0.5 * pixel, 1.0 - outline, r));
    frag_color = vec4(color, coverage * v_color.a);
}
)";

// ---------------------------------------------------------------------------------------------
// Writes kOverlayVaryings.
constexpr const char* kOverlayVertex = R"(
layout(location = 0) in vec2 a_pixel;  // framebuffer pixels, top-left origin
layout(location = 1) in vec4 a_color;
layout(location = 2) in float a_t;     // >= 0: colormap coordinate; < 0: use a_color
uniform vec2 u_viewport;
void main() {
    gl_Position = vec4(2.0 * a_pixel.x / u_viewport.x - 1.0, 1.0 - 2.0 * a_pixel.y / u_viewport.y,
                       0.0, 1.0);
    v_color = a_color;
    v_t = a_t;
}
)";

// Reads kOverlayVaryings.
constexpr const char* kOverlayFragment = R"(
uniform sampler1D u_colormap;
out vec4 frag_color;
void main() {
    if (v_t >= 0.0)
        frag_color = vec4(texture(u_colormap, (clamp(v_t, 0.0, 1.0) * 255.0 + 0.5) / 256.0).rgb,
                          1.0);
    else
        frag_color = v_color;
}
)";

// The info log of a shader or a program: `get` is glGetShaderiv or glGetProgramiv, `get_log`
// the matching glGet*InfoLog.
template <class Get, class GetLog>
std::string info_log(GLuint id, Get get, GetLog get_log) {
    GLint length = 0;
    get(id, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(std::max(length, 1));
    get_log(id, length, nullptr, log.data());
    return log.data();
}

GLuint compile(const std::string& name, GLenum stage, const char* source) {
    const GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        const std::string log = info_log(shader, glGetShaderiv, glGetShaderInfoLog);
        glDeleteShader(shader);
        const char* what = stage == GL_VERTEX_SHADER     ? "vertex"
                           : stage == GL_GEOMETRY_SHADER ? "geometry"
                                                         : "fragment";
        throw RenderException("ShaderProgram: " + name + " " + what +
                              " shader does not compile: " + log);
    }
    return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::string& name, const char* vertex, const char* geometry,
                             const char* fragment) {
    std::vector<GLuint> shaders;
    try {
        shaders.push_back(compile(name, GL_VERTEX_SHADER, vertex));
        if (geometry && *geometry)
            shaders.push_back(compile(name, GL_GEOMETRY_SHADER, geometry));
        shaders.push_back(compile(name, GL_FRAGMENT_SHADER, fragment));
    } catch (...) {
        for (GLuint s : shaders)
            glDeleteShader(s);
        throw;
    }
    id_ = glCreateProgram();
    for (GLuint s : shaders)
        glAttachShader(id_, s);
    glLinkProgram(id_);
    for (GLuint s : shaders)
        glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
        const std::string log = info_log(id_, glGetProgramiv, glGetProgramInfoLog);
        glDeleteProgram(id_);
        id_ = 0;
        throw RenderException("ShaderProgram: " + name + " does not link: " + log);
    }
}

ShaderProgram::~ShaderProgram() {
    if (id_)
        glDeleteProgram(id_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept : id_(std::exchange(other.id_, 0)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (id_)
            glDeleteProgram(id_);
        id_ = std::exchange(other.id_, 0);
    }
    return *this;
}

int ShaderProgram::uniform(const char* name) const {
    return glGetUniformLocation(id_, name);
}

ShaderProgram make_mesh_program() {
    const std::string vertex = stage(declare(kMeshCorner, "out"), kMeshVertex);
    const std::string geometry =
        stage(declare(kMeshCorner, "in", "[]") + declare(kMeshSurface, "out"), kMeshGeometry);
    const std::string fragment = stage(declare(kMeshSurface, "in"), kMeshFragment);
    return ShaderProgram("mesh", vertex.c_str(), geometry.c_str(), fragment.c_str());
}

ShaderProgram make_point_program() {
    const std::string vertex = stage(declare(kPointVaryings, "out"), kPointVertex);
    const std::string fragment = stage(declare(kPointVaryings, "in"), kPointFragment);
    return ShaderProgram("points", vertex.c_str(), nullptr, fragment.c_str());
}

ShaderProgram make_overlay_program() {
    const std::string vertex = stage(declare(kOverlayVaryings, "out"), kOverlayVertex);
    const std::string fragment = stage(declare(kOverlayVaryings, "in"), kOverlayFragment);
    return ShaderProgram("overlay", vertex.c_str(), nullptr, fragment.c_str());
}

}  // namespace lapedit
