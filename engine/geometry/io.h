#pragma once

//! \file Mesh file IO. Vertex order and count are preserved exactly (anchor ids are the user's
//! handles on a mesh), except for STL, which stores no shared vertices: coincident corners are
//! welded there, in order of first appearance.
//!
//! Every reader throws IOException whose message names the file, the line (text formats) or
//! element (binary formats), and what was expected. Writers write a temporary file beside the
//! target and rename it, so a failed write never leaves a truncated file behind.

#include <iosfwd>
#include <string>

#include "engine/geometry/mesh.h"

namespace lapedit {

//! Reads OFF, OBJ, PLY or STL, chosen by the file extension (case-insensitive).
//! \throw IOException if the file cannot be opened, its extension is unknown, or it is
//! malformed; InvalidInputException (rethrown as IOException naming the file) if the mesh is.
Mesh read_mesh(const std::string& path);

//! OFF with `#` comments, the `[ST][C][N]OFF` headers (extra per-vertex values and face colours
//! ignored), counts on the header line or the next, one vertex or polygon per line, polygons
//! fan-triangulated. `name` is used in error messages.
Mesh read_off(std::istream& in, const std::string& name);
//! OBJ through tinyobjloader (polygons fan-triangulated, texture coordinates, normals and
//! materials ignored). The `v` lines are also parsed and checked here: tinyobjloader reads
//! garbage as 0 and does not round decimals correctly, so positions come from std::from_chars.
//! \throw IOException also for a file with no vertices and no faces.
Mesh read_obj(const std::string& path);
//! PLY, ascii and binary (little- and big-endian); vertex x/y/z of any numeric type, face lists
//! of any integer type (`vertex_indices` or `vertex_index`), polygons fan-triangulated; other
//! properties and elements are read past. Ascii values keep the precision of their text.
//! Ascii PLY holds one element per line.
Mesh read_ply(std::istream& in, const std::string& name);
//! STL, ascii and binary (told apart by the size a binary file must have, not by "solid");
//! corners at exactly the same position welded, in order of first appearance. A triangle whose
//! corners weld together is degenerate and an error.
Mesh read_stl(std::istream& in, const std::string& name);

//! Per-vertex data a writer stores beside positions and faces; each is optional (null: not
//! written) and ignored by formats that cannot hold it.
struct MeshAttributes {
    const MatrixXd* uv = nullptr;       //!< #V by 2: OBJ `vt` lines
    const MatrixXd* normals = nullptr;  //!< #V by 3: OBJ `vn` lines, PLY nx ny nz
    //! #V by 3, channels in [0, 1] (clamped): PLY red green blue as uchar (what a field shows)
    const MatrixXd* colors = nullptr;
};

//! Writes OFF, OBJ, PLY (ascii) or STL (binary, float32 corners, facet normals from the
//! positions) by extension. When `uv` (#V by 2) is given and the format is OBJ, it is written
//! as `vt` lines and faces refer to it as `f v/vt`.
//! The file is written with write_file_atomically().
//! \throw IOException if the extension is unknown or the file cannot be written;
//! InvalidInputException if `uv` is given for OBJ but is not #V by 2 or not finite.
void write_mesh(const Mesh& mesh, const std::string& path, const MatrixXd* uv = nullptr);
//! The same with every attribute the format can hold: OBJ uv and normals (`f v/vt/vn`), PLY
//! normals and colours; OFF and STL store none.
//! \throw InvalidInputException if an attribute given is not #V rows of finite values.
void write_mesh(const Mesh& mesh, const std::string& path, const MeshAttributes& attributes);

//! Writes every double in the shortest form that reads back as exactly the same value
//! (std::to_chars; never more than max_digits10 digits), so a round trip is bit-exact.
//! \throw IOException if the stream fails; write_obj: InvalidInputException for a bad `uv`.
void write_off(const Mesh& mesh, std::ostream& out);
void write_obj(const Mesh& mesh, std::ostream& out, const MatrixXd* uv = nullptr);
void write_ply(const Mesh& mesh, std::ostream& out);
//! Binary STL (float32: positions round to single precision).
void write_stl(const Mesh& mesh, std::ostream& out);

//! Writes `contents` to `path` through a temporary file `path.tmp-XXXXXX` in the same
//! directory, flushed to disk and renamed over `path` (an existing file keeps its permissions).
//! On failure the temporary is removed and an existing `path` is left untouched.
//! \throw IOException naming the path if it cannot.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace lapedit
