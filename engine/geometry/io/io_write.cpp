// Mesh writers (OFF, OBJ, ascii PLY, binary STL). The atomic file write they go through is in
// io_file.cpp.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace io_detail {
namespace {

void append_vertices(std::string& out, const char* prefix, const MatrixXd& V) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        out += prefix;
        for (Eigen::Index k = 0; k < V.cols(); ++k) {
            if (k > 0 || *prefix)
                out += ' ';
            append_number(out, V(i, k));
        }
        out += '\n';
    }
}

// A per-vertex attribute must have one finite row of `cols` values per vertex.
void check_attribute(const Mesh& mesh, const MatrixXd& a, int cols, const char* who,
                     const char* what) {
    if (a.rows() != mesh.num_vertices() || a.cols() != cols) {
        throw InvalidInputException(
            std::string(who) + ": " + what + " must be #V by " + std::to_string(cols) + " (" +
            std::to_string(mesh.num_vertices()) + " by " + std::to_string(cols) + "), got " +
            std::to_string(a.rows()) + " by " + std::to_string(a.cols()));
    }
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
        if (!a.row(i).allFinite()) {
            throw InvalidInputException(std::string(who) + ": " + what + " of vertex " +
                                        std::to_string(i) + " is not finite");
        }
    }
}

void check_attributes(const Mesh& mesh, const MeshAttributes& a, const char* who) {
    if (a.uv)
        check_attribute(mesh, *a.uv, 2, who, "uv");
    if (a.normals)
        check_attribute(mesh, *a.normals, 3, who, "normals");
    if (a.colors)
        check_attribute(mesh, *a.colors, 3, who, "colors");
}

// A colour channel in [0, 1] as PLY's uchar (values outside are clamped).
std::int64_t color_byte(double c) {
    return std::lround(std::clamp(c, 0.0, 1.0) * 255.0);
}

void append_le32(std::string& out, std::uint32_t v) {
    for (int b = 0; b < 4; ++b)
        out += static_cast<char>((v >> (8 * b)) & 0xffu);
}

void append_float(std::string& out, double v) {
    append_le32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
}

void write_text(std::ostream& out, const std::string& text, const char* who) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out)
        throw IOException(std::string(who) + ": writing to the stream failed");
}

// "3 a b c" lines: the face format OFF and PLY share. A polygon mesh writes its polygons as
// they were read ("4 a b c d").
void append_counted_faces(std::string& out, const Mesh& mesh) {
    if (mesh.has_polygons()) {
        const PolygonFaces& polygons = mesh.polygons();
        for (int p = 0; p < polygons.num_polygons(); ++p) {
            append_number(out, std::int64_t{polygons.degree(p)});
            for (const int v : polygons.polygon(p)) {
                out += ' ';
                append_number(out, std::int64_t{v});
            }
            out += '\n';
        }
        return;
    }
    const MatrixXi& F = mesh.faces();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        out += '3';
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            append_number(out, std::int64_t{F(f, k)});
        }
        out += '\n';
    }
}

// The ASCII PLY header: the vertex element with the properties `attributes` has, the faces.
std::string ply_header(const Mesh& mesh, const MeshAttributes& attributes) {
    std::string out = "ply\nformat ascii 1.0\ncomment lapedit\nelement vertex ";
    append_number(out, std::int64_t{mesh.num_vertices()});
    out += "\nproperty double x\nproperty double y\nproperty double z\n";
    if (attributes.normals)
        out += "property double nx\nproperty double ny\nproperty double nz\n";
    if (attributes.colors)
        out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    out += "element face ";
    append_number(out, std::int64_t{mesh.num_polygons()});
    out += "\nproperty list uchar int vertex_indices\nend_header\n";
    return out;
}

}  // namespace

std::string off_text(const Mesh& mesh) {
    std::string out = "OFF\n";
    append_number(out, std::int64_t{mesh.num_vertices()});
    out += ' ';
    append_number(out, std::int64_t{mesh.num_polygons()});
    out += " 0\n";
    append_vertices(out, "", mesh.positions());
    append_counted_faces(out, mesh);
    return out;
}

std::string obj_text(const Mesh& mesh, const MeshAttributes& attributes) {
    check_attributes(mesh, attributes, "write_obj");
    const MatrixXd* uv = attributes.uv;
    const MatrixXd* normals = attributes.normals;
    std::string out = "# lapedit\n";
    append_vertices(out, "v", mesh.positions());
    if (uv)
        append_vertices(out, "vt", *uv);
    if (normals)
        append_vertices(out, "vn", *normals);
    const auto write_corner = [&](int v) {
        out += ' ';
        // Per-vertex attributes share the vertex's index: f v, v/vt, v//vn or v/vt/vn.
        const std::int64_t index = std::int64_t{v} + 1;  // OBJ counts from 1
        append_number(out, index);
        if (uv || normals) {
            out += '/';
            if (uv)
                append_number(out, index);
        }
        if (normals) {
            out += '/';
            append_number(out, index);
        }
    };
    if (mesh.has_polygons()) {
        const PolygonFaces& polygons = mesh.polygons();
        for (int p = 0; p < polygons.num_polygons(); ++p) {
            out += 'f';
            for (const int v : polygons.polygon(p))
                write_corner(v);
            out += '\n';
        }
        return out;
    }
    const MatrixXi& F = mesh.faces();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        out += 'f';
        for (int k = 0; k < 3; ++k)
            write_corner(F(f, k));
        out += '\n';
    }
    return out;
}

std::string ply_text(const Mesh& mesh, const MeshAttributes& attributes) {
    check_attributes(mesh, attributes, "write_ply");
    std::string out = ply_header(mesh, attributes);
    const MatrixXd* normals = attributes.normals;
    const MatrixXd* colors = attributes.colors;
    const MatrixXd& V = mesh.positions();
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
        for (int k = 0; k < 3; ++k) {
            if (k > 0)
                out += ' ';
            append_number(out, V(i, k));
        }
        for (int k = 0; normals && k < 3; ++k) {
            out += ' ';
            append_number(out, (*normals)(i, k));
        }
        for (int k = 0; colors && k < 3; ++k) {
            out += ' ';
            append_number(out, color_byte((*colors)(i, k)));
        }
        out += '\n';
    }
    append_counted_faces(out, mesh);
    return out;
}

std::string stl_binary(const Mesh& mesh) {
    const MatrixXd& V = mesh.positions();
    const MatrixXi& F = mesh.faces();
    if (F.rows() > 0xffffffffLL)
        throw InvalidInputException("write_stl: more faces than binary STL can count");
    std::string out(80, ' ');
    // Never "solid": that marks ascii STL. STL holds triangles only: a polygon mesh is written
    // as the fan triangulation the operators use, and the header says so.
    const std::string header = mesh.has_polygons() ? "lapedit binary STL, polygons fan-triangulated"
                                                   : "lapedit binary STL";
    std::copy(header.begin(), header.end(), out.begin());
    out.reserve(84 + 50 * static_cast<std::size_t>(F.rows()));
    append_le32(out, static_cast<std::uint32_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
        Vector3d n = (b - a).cross(c - a);
        if (const double e = std::max((b - a).cwiseAbs().maxCoeff(), (c - a).cwiseAbs().maxCoeff());
            e > 0 && (e < 1e-100 || e > 1e100)) {
            n = ((b - a) / e).cross((c - a) / e);  // the direction without over- or underflow
        }
        const double len = n.norm();
        const Vector3d unit = len > 0 ? Vector3d(n / len) : Vector3d::Zero();
        for (int k = 0; k < 3; ++k)
            append_float(out, unit(k));
        for (int corner = 0; corner < 3; ++corner) {
            for (int k = 0; k < 3; ++k) {
                const double v = V(F(f, corner), k);
                const float x = static_cast<float>(v);
                if (!std::isfinite(x) || (v != 0.0 && x == 0.0f)) {
                    throw InvalidInputException(
                        "write_stl: vertex " + std::to_string(F(f, corner)) +
                        " has a coordinate beyond the range of binary STL's 32-bit floats; "
                        "write .off, .obj or .ply instead");
                }
                append_float(out, v);
            }
        }
        out += '\0';  // attribute byte count: 0
        out += '\0';
    }
    return out;
}

}  // namespace io_detail

void write_off(const Mesh& mesh, std::ostream& out) {
    io_detail::write_text(out, io_detail::off_text(mesh), "write_off");
}

void write_obj(const Mesh& mesh, std::ostream& out, const MatrixXd* uv) {
    io_detail::write_text(out, io_detail::obj_text(mesh, {.uv = uv}), "write_obj");
}

void write_ply(const Mesh& mesh, std::ostream& out) {
    io_detail::write_text(out, io_detail::ply_text(mesh, {}), "write_ply");
}

void write_stl(const Mesh& mesh, std::ostream& out) {
    io_detail::write_text(out, io_detail::stl_binary(mesh), "write_stl");
}

}  // namespace lapedit
