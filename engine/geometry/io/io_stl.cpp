// STL reader, ascii and binary. STL stores three corners per triangle and no shared vertices;
// corners at exactly the same position are welded into one vertex, in order of first appearance.

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <istream>
#include <map>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace io_detail {
namespace {

constexpr const char* kReadStl = "read_stl";
constexpr std::size_t kHeaderBytes = 84;  // 80-byte header and a uint32 triangle count
constexpr std::size_t kTriangleBytes = 50;

// Welds corners by exact position. -0.0 and 0.0 compare equal, and are stored as 0.0.
// An ordered map, not a hash table: a file can be crafted so that every corner has the same
// hash, which makes welding through a hash table quadratic; the tree is O(log n) per corner
// whatever the coordinates are (docs/robustness.md, "Cases tried").
class Welder {
public:
    explicit Welder(std::size_t expected_vertices) { positions_.reserve(3 * expected_vertices); }

    int add(double x, double y, double z) {
        const Key key{x + 0.0, y + 0.0, z + 0.0};
        const auto [it, inserted] = ids_.try_emplace(key, static_cast<int>(ids_.size()));
        if (inserted)
            positions_.insert(positions_.end(), {key[0], key[1], key[2]});
        return it->second;
    }
    const std::vector<double>& positions() const { return positions_; }

private:
    using Key = std::array<double, 3>;
    // Lexicographic on the values; the coordinates are finite (add_triangle checks first), so
    // this is a strict weak order, and -0.0 == 0.0 as welding wants.
    std::map<Key, int> ids_;
    std::vector<double> positions_;
};

// Facets dropped because two of their corners are at the same position.
struct Dropped {
    std::size_t count = 0;
    std::size_t first = 0;

    void add(std::size_t facet) {
        if (count++ == 0)
            first = facet;
    }
    // The note for Mesh::read_notes(), or none.
    std::vector<std::string> notes() const {
        if (count == 0)
            return {};
        return {count_of(count, "degenerate facet") +
                " dropped (two corners at the same position; first: facet " +
                std::to_string(first) + ")"};
    }
};

// Adds one triangle of welded corners; one whose corners weld into fewer than three vertices
// is counted in `dropped` instead (its corners are not added: they would be isolated vertices).
// Returns what is wrong with a coordinate, or "".
std::string add_triangle(const double corners[9], Welder& welder, std::vector<int>& triangles,
                         Dropped& dropped, std::size_t facet) {
    for (int k = 0; k < 9; ++k) {
        if (std::string problem = coordinate_problem(corners[k]); !problem.empty())
            return problem;
    }
    const auto same = [&](int a, int b) {
        return corners[3 * a] == corners[3 * b] && corners[3 * a + 1] == corners[3 * b + 1] &&
               corners[3 * a + 2] == corners[3 * b + 2];
    };
    if (same(0, 1) || same(0, 2) || same(1, 2)) {
        dropped.add(facet);
        return "";
    }
    int ids[3];
    for (int c = 0; c < 3; ++c) {
        ids[c] = welder.add(corners[3 * c], corners[3 * c + 1], corners[3 * c + 2]);
    }
    triangles.insert(triangles.end(), ids, ids + 3);
    return "";
}

// The mesh of the facets kept; refused when every facet was dropped (nothing is left to edit).
Mesh finish(const std::string& name, const Welder& welder, const std::vector<int>& triangles,
            const Dropped& dropped) {
    if (triangles.empty() && dropped.count > 0) {
        throw IOException(message(kReadStl, name,
                                  "every facet is degenerate (" + count_of(dropped.count, "facet") +
                                      ", each with two corners at the same position)"));
    }
    return make_mesh(kReadStl, name, welder.positions(), triangles, dropped.notes());
}

std::uint32_t little_endian_u32(const char* p) {
    const auto* b = reinterpret_cast<const unsigned char*>(p);
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 |
           std::uint32_t(b[3]) << 24;
}

Mesh parse_binary(std::string_view data, std::uint32_t count, const std::string& name) {
    Welder welder(count / 2 + 3);  // closed meshes have about half as many vertices as faces
    std::vector<int> triangles;
    triangles.reserve(3 * static_cast<std::size_t>(count));
    Dropped dropped;
    for (std::uint32_t t = 0; t < count; ++t) {
        const char* p = data.data() + kHeaderBytes + kTriangleBytes * std::size_t(t) + 12;
        double corners[9];
        for (int k = 0; k < 9; ++k) {
            corners[k] = std::bit_cast<float>(little_endian_u32(p + 4 * k));
        }
        if (const std::string error = add_triangle(corners, welder, triangles, dropped, t);
            !error.empty()) {
            throw IOException(
                message(kReadStl, name, "triangle " + std::to_string(t) + ": " + error));
        }
    }
    return finish(name, welder, triangles, dropped);
}

// Tokens of the ascii format with the line each is on.
class StlTokens {
public:
    StlTokens(std::string_view text, const std::string& name) : lines_(text), name_(name) {}

    bool next(std::string_view& token) {
        while (!next_token(rest_, token)) {
            std::string_view line;
            if (!lines_.next(line))
                return false;
            rest_ = line;
        }
        return true;
    }
    void skip_line() { rest_ = {}; }

    void expect(std::string_view keyword) {
        std::string_view token;
        if (!next(token))
            fail("expected \"" + std::string(keyword) + "\", the file ends");
        if (!iequals(token, keyword)) {
            fail("expected \"" + std::string(keyword) + "\", got " + quote(token));
        }
    }
    double number(const char* what) {
        std::string_view token;
        double value = 0;
        if (!next(token))
            fail(std::string("expected ") + what + ", the file ends");
        if (!parse_double(token, value)) {
            fail(std::string("expected ") + what + ", got " + quote(token));
        }
        return value;
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw IOException(message(kReadStl, name_, lines_.line_number(), what));
    }

private:
    LineReader lines_;
    std::string_view rest_;
    const std::string& name_;
};

Mesh parse_ascii(std::string_view text, const std::string& name) {
    StlTokens tokens(text, name);
    Welder welder(text.size() / 400);
    std::vector<int> triangles;
    std::vector<double> corners;
    std::string_view token;
    Dropped dropped;
    tokens.expect("solid");
    tokens.skip_line();  // the solid's name
    int facet = 0;
    for (;;) {
        if (!tokens.next(token))
            tokens.fail("expected \"facet\" or \"endsolid\", the file ends");
        if (iequals(token, "endsolid")) {
            tokens.skip_line();
            if (!tokens.next(token))
                break;
            if (!iequals(token, "solid"))
                tokens.fail("expected \"solid\", got " + quote(token));
            tokens.skip_line();
            continue;
        }
        if (!iequals(token, "facet")) {
            tokens.fail("expected \"facet\" or \"endsolid\", got " + quote(token));
        }
        tokens.expect("normal");
        for (int k = 0; k < 3; ++k)
            tokens.number("a normal coordinate");
        tokens.expect("outer");
        tokens.expect("loop");
        corners.clear();
        for (;;) {
            if (!tokens.next(token))
                tokens.fail("expected \"vertex\" or \"endloop\", the file ends");
            if (iequals(token, "endloop"))
                break;
            if (!iequals(token, "vertex")) {
                tokens.fail("expected \"vertex\" or \"endloop\", got " + quote(token));
            }
            for (int k = 0; k < 3; ++k)
                corners.push_back(tokens.number("a vertex coordinate"));
        }
        if (corners.size() < 9) {
            tokens.fail("facet " + std::to_string(facet) + " has " +
                        std::to_string(corners.size() / 3) + " vertices, expected at least 3");
        }
        // A loop of more than three corners (not in the standard) is fan-triangulated.
        for (std::size_t c = 3; c + 3 < corners.size(); c += 3) {
            const double triangle[9] = {corners[0],     corners[1],     corners[2],
                                        corners[c],     corners[c + 1], corners[c + 2],
                                        corners[c + 3], corners[c + 4], corners[c + 5]};
            if (const std::string error = add_triangle(triangle, welder, triangles, dropped,
                                                       static_cast<std::size_t>(facet));
                !error.empty()) {
                tokens.fail("facet " + std::to_string(facet) + ": " + error);
            }
        }
        tokens.expect("endfacet");
        ++facet;
    }
    return finish(name, welder, triangles, dropped);
}

// Ascii STL is printable text; binary triangles almost always contain control bytes.
bool looks_like_ascii_stl(std::string_view data) {
    for (const char c : data) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && !is_space(c)) || u == 0x7f)
            return false;
    }
    std::string_view rest = data, first;
    return next_token(rest, first) && iequals(first, "solid");
}

}  // namespace

Mesh parse_stl(std::string_view data, const std::string& name) {
    // Binary when the size is exactly what the triangle count says: binary files often start
    // with "solid" too, so the first word proves nothing.
    if (data.size() >= kHeaderBytes) {
        const std::uint32_t count = little_endian_u32(data.data() + 80);
        if (kHeaderBytes + kTriangleBytes * std::uint64_t(count) == data.size()) {
            return parse_binary(data, count, name);
        }
    }
    data = skip_byte_order_mark(data, kReadStl, name);
    if (looks_like_ascii_stl(data))
        return parse_ascii(data, name);
    if (data.size() >= kHeaderBytes) {
        const std::uint32_t count = little_endian_u32(data.data() + 80);
        throw IOException(message(
            kReadStl, name,
            "not ascii STL (which starts with \"solid\") and not binary STL: its header says " +
                std::to_string(count) + " triangles, which take " +
                std::to_string(kHeaderBytes + kTriangleBytes * std::uint64_t(count)) +
                " bytes, but the file has " + std::to_string(data.size()) + " bytes"));
    }
    throw IOException(message(kReadStl, name,
                              "not ascii STL (which starts with \"solid\") and too short for "
                              "binary STL (" +
                                  std::to_string(data.size()) + " bytes, at least 84 needed)"));
}

}  // namespace io_detail

Mesh read_stl(std::istream& in, const std::string& name) {
    return io_detail::parse_stl(io_detail::read_stream(in, "read_stl", name), name);
}

}  // namespace lapedit
