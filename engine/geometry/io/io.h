#pragma once

//! \file Mesh file IO. Vertex order and count are preserved exactly (anchor ids are the user's
//! handles on a mesh), except for STL, which stores no shared vertices: coincident corners are
//! welded there, in order of first appearance.
//!
//! Every reader throws IOException whose message names the file, the line (text formats) or
//! element (binary formats), and what was expected. Writers write a temporary file beside the
//! target and rename it, so a failed write never leaves a truncated file behind.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! The largest mesh file read_mesh() reads unless told otherwise (1 GiB: armadillo's 26K
//! vertices are 1.5 MB; a 20M-triangle binary STL is 1 GB).
inline constexpr std::uint64_t kDefaultMaxMeshBytes = std::uint64_t{1} << 30;
//! The largest session or other text input file read unless told otherwise (256 MiB: a
//! 100k-command session is about 10 MB).
inline constexpr std::uint64_t kDefaultMaxSessionBytes = std::uint64_t{256} << 20;

//! Reads a whole input file, which must be a regular file (or a symbolic link to one) of at most
//! `max_bytes` bytes. The file is opened with O_NONBLOCK and checked with fstat() before
//! anything is read, so a FIFO, a device (/dev/zero, /dev/urandom, a tty) or a directory is
//! refused at once instead of blocking or filling memory.
//! \throw IOException `who: cannot open "path": <reason>`, `who: "path" is a FIFO, not a
//! regular file`, `who: "path" is 3000000000 bytes, more than the limit of ...`.
std::string read_input_file(const std::string& path, const char* who,
                            std::uint64_t max_bytes = kDefaultMaxSessionBytes);

//! The largest magnitude of a value read from a file (mesh coordinates, vertex functions, uvs):
//! beyond it squares and sums of the operators overflow. Larger values are refused by name.
inline constexpr double kMaxInputMagnitude = 1e300;

//! `text` without a leading UTF-8 byte-order mark (which editors on Windows write).
//! \throw IOException "who: name is UTF-16 encoded; save it as UTF-8 or ASCII" (UTF-32 alike)
//! when `text` starts with a UTF-16 or UTF-32 byte-order mark.
std::string_view skip_byte_order_mark(std::string_view text, const char* who,
                                      const std::string& name);

//! Reads OFF, OBJ, PLY or STL, chosen by the file extension (case-insensitive), through
//! read_input_file() with the size limit `max_bytes`. Every reader accepts a UTF-8 byte-order
//! mark, refuses coordinates that are not finite or beyond ±kMaxInputMagnitude, and removes a
//! face whose vertex set repeats an earlier face's (either orientation), saying so in
//! Mesh::read_notes(), as it does for what else it dropped or ignored.
//! \throw IOException if the file cannot be opened, is not a regular file, is larger than
//! `max_bytes`, its extension is unknown, or it is malformed; InvalidInputException (rethrown
//! as IOException naming the file) if the mesh is.
Mesh read_mesh(const std::string& path, std::uint64_t max_bytes = kDefaultMaxMeshBytes);

//! What a file holds beside positions and faces, as read_mesh(path, attributes) finds it.
struct ReadAttributes {
    //! #V by 3 vertex colours in [0, 1] (PLY red green blue: integers over their type's range,
    //! uchar / 255; floats as written, clamped); 0 rows when the file has none.
    MatrixXd colors;
};
//! read_mesh, also reading the vertex colours of a PLY file into `attributes`.
Mesh read_mesh(const std::string& path, ReadAttributes& attributes,
               std::uint64_t max_bytes = kDefaultMaxMeshBytes);

//! OFF with `#` comments, the `[ST][C][N]OFF` headers (extra per-vertex values and face colours
//! ignored), counts on the header line or the next, one vertex or polygon per line, polygons
//! fan-triangulated. `name` is used in error messages.
Mesh read_off(std::istream& in, const std::string& name);
//! OBJ through tinyobjloader (polygons fan-triangulated, texture coordinates, normals and
//! materials ignored). The `v` lines are also parsed and checked here: tinyobjloader reads
//! garbage as 0 and does not round decimals correctly, so positions come from std::from_chars.
//! \throw IOException also for a file with no vertices and no faces.
Mesh read_obj(const std::string& path, std::uint64_t max_bytes = kDefaultMaxMeshBytes);
//! PLY, ascii and binary (little- and big-endian); vertex x/y/z of any numeric type, face lists
//! of any integer type (`vertex_indices` or `vertex_index`), polygons fan-triangulated; other
//! properties and elements are read past. Ascii values keep the precision of their text.
//! Ascii PLY holds one element per line.
Mesh read_ply(std::istream& in, const std::string& name);
//! STL, ascii and binary (told apart by the size a binary file must have, not by "solid");
//! corners at exactly the same position welded, in order of first appearance. A triangle whose
//! corners weld together (a zero-area facet exporters often write) is dropped, with a note.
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
//! positions) by extension. OFF, OBJ and PLY write a polygon mesh's polygons as they were
//! (same faces, order and corner order); STL writes the fan triangulation (write_mesh_note()). When
//! `uv` (#V by 2) is given and the format is OBJ, it is written as `vt` lines and faces refer to it
//! as `f v/vt`. The file is written with write_file_atomically(). \throw IOException if the
//! extension is unknown or the file cannot be written; InvalidInputException if `uv` is given for
//! OBJ but is not #V by 2 or not finite.
void write_mesh(const Mesh& mesh, const std::string& path, const MatrixXd* uv = nullptr);
//! The same with every attribute the format can hold: OBJ uv and normals (`f v/vt/vn`), PLY
//! normals and colours; OFF and STL store none.
//! \throw InvalidInputException if an attribute given is not #V rows of finite values.
void write_mesh(const Mesh& mesh, const std::string& path, const MeshAttributes& attributes);

//! What writing `mesh` to `path` changes about its faces, for front ends to show as a note:
//! "out.stl: STL holds triangles only; the 6 polygons are written as their 12 fan triangles"
//! for a polygon mesh written as STL, else "" (OFF, OBJ and PLY keep the polygons as read).
std::string write_mesh_note(const Mesh& mesh, const std::string& path);

//! Writes every double in the shortest form that reads back as exactly the same value
//! (std::to_chars; never more than max_digits10 digits), so a round trip is bit-exact.
//! \throw IOException if the stream fails; write_obj: InvalidInputException for a bad `uv`.
void write_off(const Mesh& mesh, std::ostream& out);
void write_obj(const Mesh& mesh, std::ostream& out, const MatrixXd* uv = nullptr);
void write_ply(const Mesh& mesh, std::ostream& out);
//! Binary STL (float32: positions round to single precision).
void write_stl(const Mesh& mesh, std::ostream& out);

//! Writes `contents` to `path` through a temporary file `path.tmp-XXXXXX` in the same
//! directory, flushed to disk (fsync) and renamed over `path` (an existing file keeps its
//! permissions), then the directory is flushed too, so the new name survives a power cut.
//! On failure the temporary is removed and an existing `path` is left untouched.
//! Outputs are regular files only: a `path` that is a directory, a device (/dev/null), a FIFO
//! or a socket is refused, so that no special file is ever replaced by a regular one. A symbolic
//! link is written through: the file it points to is replaced and the link stays (a dangling
//! link, or one to a special file, is refused).
//! While a StagedWrites is active on the calling thread, the rename waits for its commit().
//! \param permissions -1: an existing file's, else 0666 less the umask; otherwise exactly
//! these (0600 for private files), set before the contents are written.
//! \throw IOException naming the path if it cannot.
void write_file_atomically(const std::string& path, const std::string& contents,
                           int permissions = -1);

//! Makes the folder `path` (and its parents) for outputs, if it is not a folder already.
//! \throw IOException "<who>: <path> is a file, not a folder" or naming why it cannot be made
//! (permission, read-only file system, a parent that is a file).
void make_output_folder(const std::string& path, const std::string& who);

//! Makes several outputs appear all together or not at all (`lap`'s outputs of one run).
//! While it is alive, write_file_atomically() calls on the constructing thread write and flush
//! their temporaries but do not rename them; commit() renames them all, and if one rename
//! fails puts back the files already replaced. Destroyed without commit(), it removes the
//! temporaries: the targets stay as they were.
//! \code
//!   StagedWrites staged;
//!   write_mesh(mesh, "out.off");          // out.off.tmp-XXXXXX, out.off untouched
//!   write_vertex_function("h.txt", H);    // may throw: nothing was replaced
//!   staged.commit();                      // both appear
//! \endcode
class StagedWrites {
public:
    //! \throw InvalidInputException if another StagedWrites is active on this thread.
    StagedWrites();
    ~StagedWrites();
    StagedWrites(const StagedWrites&) = delete;
    StagedWrites& operator=(const StagedWrites&) = delete;

    //! Renames every staged temporary over its target (in the order written).
    //! \throw IOException naming the target if a rename fails; the targets replaced before it
    //! get their previous contents back, and the rest keep theirs.
    void commit();

    //! Called by write_file_atomically(): `temporary` is ready to replace `target`.
    void add(std::string temporary, std::string target);
    //! The StagedWrites active on this thread, or nullptr.
    static StagedWrites* active();

private:
    struct Entry {
        std::string temporary, target;
    };
    std::vector<Entry> entries_;
    bool committed_ = false;
};

}  // namespace lapedit
