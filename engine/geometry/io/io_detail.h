#pragma once

//! \file Internals shared by the mesh readers and writers (engine/geometry/io/io_*.cpp): line and
//! token splitting, strict number parsing, error formatting and mesh assembly. Not part of the
//! public API; include engine/geometry/io/io.h instead.

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit::io_detail {

//! Splits text into lines ended by "\n", "\r\n" or "\r"; numbers them from 1.
class LineReader {
public:
    explicit LineReader(std::string_view text) : text_(text) {}

    //! The next line without its terminator; false at the end of the text.
    bool next(std::string_view& line);
    //! Number of the line last returned by next() (0 before the first; the last line's number
    //! once next() has returned false).
    int line_number() const { return line_; }
    //! Byte offset of the first character not yet returned.
    std::size_t offset() const { return pos_; }
    //! Bytes not yet returned.
    std::size_t remaining() const { return text_.size() - pos_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    int line_ = 0;
};

//! True for the ASCII whitespace characters " \t\r\n\f\v".
inline bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

//! `s` without leading and trailing whitespace.
std::string_view trim(std::string_view s);

//! `line` up to (not including) the first `marker`, trimmed.
std::string_view strip_comment(std::string_view line, char marker = '#');

//! Pops the next whitespace-separated token off the front of `s`; false when none is left.
bool next_token(std::string_view& s, std::string_view& token);

//! All whitespace-separated tokens of `s`, appended to `tokens` after clearing it.
void split_tokens(std::string_view s, std::vector<std::string_view>& tokens);

//! Case-insensitive ASCII comparison.
bool iequals(std::string_view a, std::string_view b);

//! Parses the whole token as a double (std::from_chars; a leading '+' is accepted). Accepts
//! "nan" and "inf" too: check std::isfinite where they are not wanted.
bool parse_double(std::string_view token, double& value);

//! Parses the whole token as a decimal integer (a leading '+' is accepted).
bool parse_int(std::string_view token, std::int64_t& value);

//! `s` in double quotes for an error message, shortened to about `max_length` characters.
std::string quote(std::string_view s, std::size_t max_length = 60);

//! Formats "who: name: what".
std::string message(const char* who, const std::string& name, const std::string& what);
//! Formats "who: name:line: what" ("who: name: what" for line 0, before the first line).
std::string message(const char* who, const std::string& name, int line, const std::string& what);

//! Reads the whole stream.
//! \throw IOException naming `who` and `name` if the stream fails before its end.
std::string read_stream(std::istream& in, const char* who, const std::string& name);

//! Reads the whole file: read_input_file().
std::string read_file(const std::string& path, const char* who,
                      std::uint64_t max_bytes = kDefaultMaxMeshBytes);

//! At most `count`, and at most the number of `min_bytes` items that fit into `available_bytes`:
//! the size to reserve for a count read from a file, so that a lying header cannot make us
//! allocate more than the file could hold.
std::size_t bounded_count(std::uint64_t count, std::size_t available_bytes, std::size_t min_bytes);

//! Appends the fan triangulation (p0, p_k, p_k+1) of the polygon to `triangles`.
void fan_triangulate(const int* polygon, int n, std::vector<int>& triangles);

//! Index of the first vertex repeated by triangle (a, b, c), or -1 if there is none.
inline int repeated_vertex(int a, int b, int c) {
    if (a == b || a == c)
        return a;
    if (b == c)
        return b;
    return -1;
}

//! What is wrong with coordinate `x`, spelled `token` in the file (empty for binary formats):
//! "" when it is finite and within ±kMaxInputMagnitude, else "non-finite coordinate \"nan\""
//! or "coordinate \"1e301\" outside ±1e300".
std::string coordinate_problem(double x, std::string_view token = {});

//! "3 faces" / "1 face": a count and a noun, plural when the count is not 1.
std::string count_of(std::size_t count, const char* noun);

//! Builds a Mesh from row-major positions (3 per vertex) and triangles (3 per face). Triangles
//! repeating an earlier triangle's vertex set are removed, with a note; `notes` (what the reader
//! itself dropped or ignored) become the Mesh's read_notes() before it.
//! \throw IOException "who: name: <reason>" if the Mesh constructor rejects them.
Mesh make_mesh(const char* who, const std::string& name, const std::vector<double>& positions,
               const std::vector<int>& triangles, std::vector<std::string> notes = {});

//! Builds a Mesh from row-major positions and polygons (CSR: `offsets`, #P+1, into `corners`),
//! each checked by the reader (at least 3 corners, in range, no repeated_corner()). All
//! triangles: make_mesh(), bit for bit. Otherwise the mesh keeps its polygons: a polygon whose
//! vertex set repeats an earlier polygon's is removed, with a note; the others are
//! fan-triangulated (corner 0 with each pair of consecutive corners, a triangle that would
//! repeat a vertex at a bridge left out), and a fan triangle repeating an earlier triangle is
//! removed from the triangles (the polygon stays), with a note.
//! \throw IOException "who: name: <reason>" if the Mesh constructor rejects them.
Mesh make_polygon_mesh(const char* who, const std::string& name,
                       const std::vector<double>& positions, std::vector<int> offsets,
                       std::vector<int> corners, std::vector<std::string> notes = {});

//! Appends the shortest decimal text that reads back as exactly `value` (std::to_chars).
void append_number(std::string& out, double value);
//! Appends the decimal text of `value`.
void append_number(std::string& out, std::int64_t value);

//! Parsers over the whole file contents; `name` is used in error messages. The public readers
//! (engine/geometry/io/io.h) read the file or stream and call these.
Mesh parse_off(std::string_view text, const std::string& name);
Mesh parse_obj(std::string_view text, const std::string& name);
//! parse_ply: `colors`, if given, gets the vertex colours (#V by 3 in [0, 1]; 0 rows: none).
Mesh parse_ply(std::string_view data, const std::string& name, MatrixXd* colors = nullptr);
Mesh parse_stl(std::string_view data, const std::string& name);

//! The file contents the public writers produce.
std::string off_text(const Mesh& mesh);
std::string obj_text(const Mesh& mesh, const MeshAttributes& attributes);
std::string ply_text(const Mesh& mesh, const MeshAttributes& attributes);
//! Binary STL: an 80-byte header, the face count and one facet (unit normal, three corners as
//! little-endian float32) per face.
std::string stl_binary(const Mesh& mesh);

}  // namespace lapedit::io_detail
