// Mesh writers (OFF, OBJ, ascii PLY). The atomic file write they go through is in io_file.cpp.

#include <cmath>
#include <ostream>

#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"
#include "engine/geometry/io_detail.h"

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

void check_uv(const Mesh& mesh, const MatrixXd& uv) {
    if (uv.rows() != mesh.num_vertices() || uv.cols() != 2) {
        throw InvalidInputException("write_obj: uv must be #V by 2 (" +
                                    std::to_string(mesh.num_vertices()) + " by 2), got " +
                                    std::to_string(uv.rows()) + " by " + std::to_string(uv.cols()));
    }
    for (Eigen::Index i = 0; i < uv.rows(); ++i) {
        if (!std::isfinite(uv(i, 0)) || !std::isfinite(uv(i, 1))) {
            throw InvalidInputException("write_obj: uv of vertex " + std::to_string(i) +
                                        " is not finite");
        }
    }
}

void write_text(std::ostream& out, const std::string& text, const char* who) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out)
        throw IOException(std::string(who) + ": writing to the stream failed");
}

// "3 a b c" lines: the face format OFF and PLY share.
void append_counted_faces(std::string& out, const MatrixXi& F) {
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        out += '3';
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            append_number(out, std::int64_t{F(f, k)});
        }
        out += '\n';
    }
}

}  // namespace

std::string off_text(const Mesh& mesh) {
    std::string out = "OFF\n";
    append_number(out, std::int64_t{mesh.num_vertices()});
    out += ' ';
    append_number(out, std::int64_t{mesh.num_faces()});
    out += " 0\n";
    append_vertices(out, "", mesh.positions());
    append_counted_faces(out, mesh.faces());
    return out;
}

std::string obj_text(const Mesh& mesh, const MatrixXd* uv) {
    if (uv)
        check_uv(mesh, *uv);
    std::string out = "# lapedit\n";
    append_vertices(out, "v", mesh.positions());
    if (uv)
        append_vertices(out, "vt", *uv);
    const MatrixXi& F = mesh.faces();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
        out += 'f';
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            const std::int64_t index = std::int64_t{F(f, k)} + 1;  // OBJ counts from 1
            append_number(out, index);
            if (uv) {
                out += '/';
                append_number(out, index);
            }
        }
        out += '\n';
    }
    return out;
}

std::string ply_text(const Mesh& mesh) {
    std::string out = "ply\nformat ascii 1.0\ncomment lapedit\nelement vertex ";
    append_number(out, std::int64_t{mesh.num_vertices()});
    out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
    append_number(out, std::int64_t{mesh.num_faces()});
    out += "\nproperty list uchar int vertex_indices\nend_header\n";
    append_vertices(out, "", mesh.positions());
    append_counted_faces(out, mesh.faces());
    return out;
}

}  // namespace io_detail

void write_off(const Mesh& mesh, std::ostream& out) {
    io_detail::write_text(out, io_detail::off_text(mesh), "write_off");
}

void write_obj(const Mesh& mesh, std::ostream& out, const MatrixXd* uv) {
    io_detail::write_text(out, io_detail::obj_text(mesh, uv), "write_obj");
}

void write_ply(const Mesh& mesh, std::ostream& out) {
    io_detail::write_text(out, io_detail::ply_text(mesh), "write_ply");
}

}  // namespace lapedit
