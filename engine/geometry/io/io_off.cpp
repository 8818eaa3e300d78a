// OFF reader (geomview's Object File Format, ascii): "[ST][C][N]OFF", the counts, one vertex
// per line, one polygon per line.

#include <climits>
#include <cmath>
#include <istream>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace io_detail {
namespace {

constexpr const char* kReadOff = "read_off";

// Non-blank lines with '#' comments removed, numbered as in the file.
class OffLines {
public:
    OffLines(std::string_view text, const std::string& name) : lines_(text), name_(name) {}

    bool next(std::string_view& line) {
        std::string_view raw;
        while (lines_.next(raw)) {
            line = strip_comment(raw);
            if (!line.empty())
                return true;
        }
        return false;
    }
    //! Line `k` of the `count` lines of `what` ("vertices"); a file that ends before it is
    //! refused.
    std::string_view record(std::int64_t k, std::int64_t count, const char* what) {
        std::string_view line;
        if (!next(line)) {
            fail("expected " + std::to_string(count) + " " + what + ", file ends after " +
                 std::to_string(k));
        }
        return line;
    }
    std::size_t remaining() const { return lines_.remaining(); }

    [[noreturn]] void fail(const std::string& what) const {
        throw IOException(message(kReadOff, name_, lines_.line_number(), what));
    }

private:
    LineReader lines_;
    const std::string& name_;
};

// The header keyword [ST][C][N][4][n]OFF. Per-vertex extras (colours, normals, texture
// coordinates) are skipped whatever the prefix says, so only the unsupported variants matter.
bool is_off_keyword(std::string_view word) {
    if (word.size() < 3 || word.substr(word.size() - 3) != "OFF")
        return false;
    std::string_view prefix = word.substr(0, word.size() - 3);
    for (std::string_view part : {"ST", "C", "N", "4", "n"}) {
        if (prefix.substr(0, part.size()) == part)
            prefix.remove_prefix(part.size());
    }
    return prefix.empty();
}

std::int64_t parse_count(std::string_view token, const char* what, OffLines& lines) {
    std::int64_t value = 0;
    if (!parse_int(token, value)) {
        lines.fail(std::string("expected the number of ") + what + ", got " + quote(token));
    }
    if (value < 0)
        lines.fail(std::string("negative number of ") + what + " " + quote(token));
    if (value > INT_MAX)
        lines.fail(std::string("too many ") + what + " " + quote(token));
    return value;
}

}  // namespace

Mesh parse_off(std::string_view text, const std::string& name) {
    OffLines lines(skip_byte_order_mark(text, kReadOff, name), name);
    std::vector<std::string_view> tokens;
    std::string_view line;

    // Header: keyword (optional in geomview's spec) and counts, on one line or two.
    if (!lines.next(line))
        lines.fail("expected an OFF header, the file is empty");
    split_tokens(line, tokens);
    std::size_t first_count = 0;
    if (is_off_keyword(tokens[0])) {
        const std::string_view keyword = tokens[0];
        if (keyword.find('4') != std::string_view::npos ||
            keyword.find('n') != std::string_view::npos) {
            lines.fail("only 3-dimensional OFF is supported, got " + quote(keyword));
        }
        if (tokens.size() > 1 && tokens[1] == "BINARY") {
            lines.fail("binary OFF is not supported");
        }
        first_count = 1;
        if (tokens.size() == 1) {
            if (!lines.next(line))
                lines.fail("expected the vertex and face counts after OFF");
            split_tokens(line, tokens);
            first_count = 0;
        }
    } else {
        std::int64_t ignored = 0;
        if (!parse_int(tokens[0], ignored)) {
            lines.fail("expected an OFF header, got " + quote(line));
        }
    }
    if (tokens.size() < first_count + 2) {
        lines.fail("expected the vertex, face and edge counts, got " + quote(line));
    }
    const std::int64_t nv = parse_count(tokens[first_count], "vertices", lines);
    const std::int64_t nf = parse_count(tokens[first_count + 1], "faces", lines);

    // Vertices: the first three values of each line; colours and normals after them ignored.
    std::vector<double> positions;
    positions.reserve(3 * bounded_count(nv, lines.remaining(), 6));
    for (std::int64_t v = 0; v < nv; ++v) {
        line = lines.record(v, nv, "vertices");
        std::string_view rest = line, token;
        for (int k = 0; k < 3; ++k) {
            double x = 0;
            if (!next_token(rest, token) || !parse_double(token, x)) {
                lines.fail("expected 3 vertex coordinates, got " + quote(line));
            }
            if (const std::string problem = coordinate_problem(x, token); !problem.empty())
                lines.fail("vertex " + std::to_string(v) + " has a " + problem);
            positions.push_back(x);
        }
    }

    // Faces: "n i_1 ... i_n", then optional colour values (ignored); kept as polygons.
    std::vector<int> offsets{0}, corners;
    offsets.reserve(bounded_count(nf, lines.remaining(), 8) + 1);
    corners.reserve(3 * bounded_count(nf, lines.remaining(), 8));
    for (std::int64_t f = 0; f < nf; ++f) {
        line = lines.record(f, nf, "faces");
        std::string_view rest = line, token;
        std::int64_t n = 0;
        if (!next_token(rest, token) || !parse_int(token, n)) {
            lines.fail("expected the number of vertices of face " + std::to_string(f) + ", got " +
                       quote(line));
        }
        if (n < 3) {
            lines.fail("face " + std::to_string(f) + " has " + std::to_string(n) +
                       " vertices, expected at least 3");
        }
        // A polygon cannot have more corners than the line has characters.
        if (n > static_cast<std::int64_t>(line.size())) {
            lines.fail("expected " + std::to_string(n) + " vertex indices, got " + quote(line));
        }
        for (std::int64_t k = 0; k < n; ++k) {
            std::int64_t index = 0;
            if (!next_token(rest, token) || !parse_int(token, index)) {
                lines.fail("expected " + std::to_string(n) + " vertex indices, got " + quote(line));
            }
            if (index < 0 || index >= nv) {
                lines.fail("face refers to vertex " + std::to_string(index) + " but the file has " +
                           std::to_string(nv) + " vertices");
            }
            corners.push_back(static_cast<int>(index));
        }
        const std::span<const int> polygon(corners.data() + offsets.back(),
                                           corners.size() - offsets.back());
        if (const int r = repeated_corner(polygon); r >= 0) {
            lines.fail("face " + std::to_string(f) + " is degenerate (repeats vertex " +
                       std::to_string(r) + ")");
        }
        offsets.push_back(static_cast<int>(corners.size()));
    }
    return make_polygon_mesh(kReadOff, name, positions, std::move(offsets), std::move(corners));
}

}  // namespace io_detail

Mesh read_off(std::istream& in, const std::string& name) {
    return io_detail::parse_off(io_detail::read_stream(in, "read_off", name), name);
}

}  // namespace lapedit
