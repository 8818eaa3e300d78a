// read_mesh and write_mesh: choose the format by the file extension.

#include "engine/geometry/io/io.h"

#include <filesystem>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace {

enum class Format { Off, Obj, Ply, Stl, Unknown };

std::string lowercase_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
    }
    return ext;
}

Format format_of(const std::string& ext) {
    if (ext == ".off")
        return Format::Off;
    if (ext == ".obj")
        return Format::Obj;
    if (ext == ".ply")
        return Format::Ply;
    if (ext == ".stl")
        return Format::Stl;
    return Format::Unknown;
}

std::string unknown_extension(const char* who, const std::string& path, const std::string& ext,
                              const char* expected) {
    using io_detail::quote;
    const std::string what =
        ext.empty() ? "no file extension" : "unknown file extension " + quote(ext);
    return std::string(who) + ": " + what + " in " + quote(path, path.size()) + " (expected " +
           expected + ")";
}

// The one reader behind both read_mesh overloads; `colors` null: PLY colours are read past.
Mesh read_mesh_into(const std::string& path, MatrixXd* colors, std::uint64_t max_bytes) {
    const char* const who = "read_mesh";
    const std::string ext = lowercase_extension(path);
    const Format format = format_of(ext);
    if (format == Format::Unknown) {
        throw IOException(unknown_extension(who, path, ext, ".off, .obj, .ply or .stl"));
    }
    const std::string data = io_detail::read_file(path, who, max_bytes);
    try {
        switch (format) {
            case Format::Off:
                return io_detail::parse_off(data, path);
            case Format::Obj:
                return io_detail::parse_obj(data, path);
            case Format::Ply:
                return io_detail::parse_ply(data, path, colors);
            case Format::Stl:
            case Format::Unknown:
                break;
        }
        return io_detail::parse_stl(data, path);
    } catch (const InvalidInputException& e) {
        // The parsers already report these as IOException; this keeps the promise regardless.
        throw IOException(std::string(who) + ": " + path + ": " + e.what());
    }
}

}  // namespace

Mesh read_mesh(const std::string& path, std::uint64_t max_bytes) {
    return read_mesh_into(path, nullptr, max_bytes);
}

Mesh read_mesh(const std::string& path, ReadAttributes& attributes, std::uint64_t max_bytes) {
    attributes.colors.resize(0, 3);
    return read_mesh_into(path, &attributes.colors, max_bytes);
}

std::string write_mesh_note(const Mesh& mesh, const std::string& path) {
    if (!mesh.has_polygons() || format_of(lowercase_extension(path)) != Format::Stl)
        return "";
    return path + ": STL holds triangles only; the " +
           io_detail::count_of(static_cast<std::size_t>(mesh.num_polygons()), "polygon") +
           " are written as their " +
           io_detail::count_of(static_cast<std::size_t>(mesh.num_faces()), "fan triangle");
}

void write_mesh(const Mesh& mesh, const std::string& path, const MatrixXd* uv) {
    write_mesh(mesh, path, MeshAttributes{.uv = uv});
}

void write_mesh(const Mesh& mesh, const std::string& path, const MeshAttributes& attributes) {
    const std::string ext = lowercase_extension(path);
    switch (format_of(ext)) {
        case Format::Off:
            return write_file_atomically(path, io_detail::off_text(mesh));
        case Format::Obj:
            return write_file_atomically(path, io_detail::obj_text(mesh, attributes));
        case Format::Ply:
            return write_file_atomically(path, io_detail::ply_text(mesh, attributes));
        case Format::Stl:
            return write_file_atomically(path, io_detail::stl_binary(mesh));
        case Format::Unknown:
            break;
    }
    throw IOException(unknown_extension(__func__, path, ext, ".off, .obj, .ply or .stl"));
}

}  // namespace lapedit
