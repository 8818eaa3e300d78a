// OBJ reader through tinyobjloader, with our own scan of the text for what tinyobjloader
// accepts silently: its number parser turns garbage into 0 and is not correctly rounded, so the
// `v` lines are parsed here (std::from_chars, exact) and tinyobjloader supplies the faces.

#include <climits>
#include <cmath>
#include <sstream>

#include <tiny_obj_loader.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace io_detail {
namespace {

constexpr const char* kReadObj = "read_obj";

// tinyobjloader's notion of a `v` or `f` line: the letter then a space or tab, after leading
// spaces and tabs.
bool starts_statement(std::string_view line, char letter, std::string_view& rest) {
    std::size_t b = 0;
    while (b < line.size() && (line[b] == ' ' || line[b] == '\t'))
        ++b;
    if (b + 1 >= line.size() || line[b] != letter || (line[b + 1] != ' ' && line[b + 1] != '\t')) {
        return false;
    }
    rest = line.substr(b + 2);
    return true;
}

// What the text scan finds: exact vertex positions and the line of each face.
struct ObjScan {
    std::vector<double> positions;
    std::vector<int> face_lines;
};

ObjScan scan_obj(std::string_view text, const std::string& name) {
    ObjScan scan;
    LineReader lines(text);
    std::string_view line, rest, token;
    while (lines.next(line)) {
        if (starts_statement(line, 'v', rest)) {
            // "v x y z [w]" or "v x y z r g b"; a trailing comment is allowed.
            const std::string_view values = strip_comment(rest);
            std::string_view it = values;
            int count = 0;
            while (next_token(it, token)) {
                double x = 0;
                if (!parse_double(token, x)) {
                    if (count < 3)
                        break;
                    throw IOException(message(kReadObj, name, lines.line_number(),
                                              "unexpected " + quote(token) +
                                                  " after the vertex coordinates in " +
                                                  quote(values)));
                }
                if (count < 3) {
                    if (const std::string problem = coordinate_problem(x, token);
                        !problem.empty()) {
                        throw IOException(message(kReadObj, name, lines.line_number(),
                                                  "vertex " +
                                                      std::to_string(scan.positions.size() / 3) +
                                                      " has a " + problem));
                    }
                    scan.positions.push_back(x);
                }
                ++count;
            }
            if (count < 3) {
                throw IOException(message(kReadObj, name, lines.line_number(),
                                          "expected 3 vertex coordinates, got " + quote(values)));
            }
        } else if (starts_statement(line, 'f', rest)) {
            std::string_view it = strip_comment(rest);
            int count = 0;
            while (next_token(it, token)) {
                // tinyobjloader's own integer parser wraps past 32 bits (4294967299 became
                // vertex 3): the vertex part of each corner is range-checked here first.
                const std::string_view vertex = token.substr(0, token.find('/'));
                std::int64_t index = 0;
                if (!parse_int(vertex, index) || index == 0 || index > INT_MAX ||
                    index < -std::int64_t{INT_MAX}) {
                    throw IOException(message(
                        kReadObj, name, lines.line_number(),
                        "face " + std::to_string(scan.face_lines.size()) + ": " + quote(token) +
                            " is not a vertex index (a non-zero integer of at most 2147483647)"));
                }
                ++count;
            }
            if (count < 3) {
                throw IOException(message(kReadObj, name, lines.line_number(),
                                          "face " + std::to_string(scan.face_lines.size()) +
                                              " has " + std::to_string(count) +
                                              " vertices, expected at least 3"));
            }
            scan.face_lines.push_back(lines.line_number());
        }
    }
    return scan;
}

// tinyobjloader's error text, one line per problem, joined into one message.
std::string one_line(const std::string& text) {
    std::string out;
    std::string_view rest = text, line;
    LineReader lines(rest);
    while (lines.next(line)) {
        line = trim(line);
        if (line.empty())
            continue;
        if (!out.empty())
            out += "; ";
        out += line;
    }
    return out;
}

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name) {
    text = skip_byte_order_mark(text, kReadObj, name);
    const ObjScan scan = scan_obj(text, name);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream stream{std::string(text)};
    // No material reader: mtllib lines are skipped. No triangulation: we fan-triangulate below,
    // as for the other formats, so that faces map back to their lines.
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream,
                                     /*readMatFn=*/nullptr, /*triangulate=*/false,
                                     /*default_vcols_fallback=*/false);
    if (!ok) {
        throw IOException(message(kReadObj, name, "tinyobjloader: " + one_line(err)));
    }

    const std::size_t nv = scan.positions.size() / 3;
    if (attrib.vertices.size() != scan.positions.size()) {
        throw IOException(message(kReadObj, name,
                                  "tinyobjloader read " +
                                      std::to_string(attrib.vertices.size() / 3) +
                                      " vertices where the text has " + std::to_string(nv)));
    }
    if (nv > static_cast<std::size_t>(INT_MAX)) {
        throw IOException(message(kReadObj, name, "too many vertices"));
    }

    std::size_t num_faces = 0;
    for (const tinyobj::shape_t& shape : shapes)
        num_faces += shape.mesh.num_face_vertices.size();
    // Faces come out in file order, none dropped (the scan rejected those with < 3 corners), so
    // face k is on line face_lines[k]. Should that ever not hold, errors name the face only.
    const bool lines_known = num_faces == scan.face_lines.size();
    std::size_t face = 0;
    const auto fail = [&](const std::string& what) {
        if (lines_known)
            throw IOException(message(kReadObj, name, scan.face_lines[face], what));
        throw IOException(message(kReadObj, name, "face " + std::to_string(face) + ": " + what));
    };

    std::vector<int> offsets{0}, corners;
    for (const tinyobj::shape_t& shape : shapes) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        std::size_t corner = 0;
        for (const unsigned int n : mesh.num_face_vertices) {
            if (corner + n > mesh.indices.size())
                fail("tinyobjloader returned a truncated face");
            if (n < 3) {
                fail("face " + std::to_string(face) + " has " + std::to_string(n) +
                     " vertices, expected at least 3");
            }
            for (unsigned int k = 0; k < n; ++k) {
                const int index = mesh.indices[corner + k].vertex_index;
                // tinyobjloader made the index 0-based and resolved relative (negative) ones.
                if (index < 0)
                    fail("face refers to a vertex before the first (relative index)");
                if (static_cast<std::size_t>(index) >= nv) {
                    fail("face refers to vertex " + std::to_string(index + 1) +
                         " but the file has " + std::to_string(nv) + " vertices");
                }
                corners.push_back(index);
            }
            const std::span<const int> polygon(corners.data() + offsets.back(),
                                               corners.size() - offsets.back());
            if (const int r = repeated_corner(polygon); r >= 0) {
                fail("face " + std::to_string(face) + " is degenerate (repeats vertex " +
                     std::to_string(r + 1) + ")");
            }
            offsets.push_back(static_cast<int>(corners.size()));
            corner += n;
            ++face;
        }
    }
    if (nv == 0 && corners.empty())
        throw IOException(message(kReadObj, name, "no vertices"));
    return make_polygon_mesh(kReadObj, name, scan.positions, std::move(offsets), std::move(corners));
}

}  // namespace io_detail

Mesh read_obj(const std::string& path, std::uint64_t max_bytes) {
    return io_detail::parse_obj(io_detail::read_file(path, "read_obj", max_bytes), path);
}

}  // namespace lapedit
