// PLY reader: ascii, binary_little_endian and binary_big_endian. The header describes elements
// and their properties; the body holds them in header order. Only vertex x/y/z, the vertex
// colours (red/green/blue, when asked for) and the face index list are kept, everything else is
// read past.

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <istream>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace io_detail {
namespace {

constexpr const char* kReadPly = "read_ply";

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view word, PlyType& type) {
    struct Name {
        const char* name;
        PlyType type;
    };
    static constexpr Name names[] = {
        {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const Name& n : names) {
        if (word == n.name) {
            type = n.type;
            return true;
        }
    }
    return false;
}

std::size_t type_size(PlyType type) {
    switch (type) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 1;
}

bool is_integral(PlyType type) {
    return type != PlyType::Float32 && type != PlyType::Float64;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  // of the value, or of the list items
    bool is_list = false;
    PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
    std::string name;
    std::int64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    std::size_t body_offset = 0;  // first byte after end_header's line
    int body_line = 0;            // number of end_header's line
    std::vector<std::string> notes;
};

// Printable text (tabs and UTF-8 allowed): a header line without a keyword that some exporters
// write as a comment ("Created by Blender3D 247 ..."), as opposed to binary garbage.
bool is_text(std::string_view line) {
    for (const char c : line) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\t') || u == 0x7f)
            return false;
    }
    return true;
}

PlyHeader parse_header(std::string_view data, const std::string& name) {
    LineReader lines(data);
    const auto fail = [&](const std::string& what) {
        throw IOException(message(kReadPly, name, lines.line_number(), what));
    };
    std::string_view line;
    if (!lines.next(line) || trim(line) != "ply") {
        fail("expected \"ply\", got " + quote(trim(line)));
    }
    PlyHeader header;
    bool have_format = false;
    int unknown_lines = 0;
    std::string first_unknown;
    std::vector<std::string_view> tokens;
    for (;;) {
        if (!lines.next(line))
            fail("the header has no end_header line");
        split_tokens(line, tokens);
        if (tokens.empty())
            continue;
        const std::string_view keyword = tokens[0];
        if (keyword == "comment" || keyword == "obj_info")
            continue;
        if (keyword == "end_header")
            break;
        if (keyword == "format") {
            if (tokens.size() < 2)
                fail("expected a format after \"format\"");
            if (tokens[1] == "ascii") {
                header.format = PlyFormat::Ascii;
            } else if (tokens[1] == "binary_little_endian") {
                header.format = PlyFormat::BinaryLittleEndian;
            } else if (tokens[1] == "binary_big_endian") {
                header.format = PlyFormat::BinaryBigEndian;
            } else {
                fail("unknown format " + quote(tokens[1]));
            }
            have_format = true;
        } else if (keyword == "element") {
            PlyElement element;
            if (tokens.size() != 3 || !parse_int(tokens[2], element.count)) {
                fail("expected \"element <name> <count>\", got " + quote(trim(line)));
            }
            if (element.count < 0)
                fail("element " + std::string(tokens[1]) + " has a negative count");
            element.name = std::string(tokens[1]);
            header.elements.push_back(std::move(element));
        } else if (keyword == "property") {
            if (header.elements.empty())
                fail("property before the first element");
            PlyProperty property;
            bool ok = false;
            if (tokens.size() == 5 && tokens[1] == "list") {
                property.is_list = true;
                ok = parse_type(tokens[2], property.count_type) &&
                     parse_type(tokens[3], property.type);
                property.name = std::string(tokens[4]);
                if (ok && !is_integral(property.count_type)) {
                    fail("list " + property.name + " has a non-integer count type " +
                         quote(tokens[2]));
                }
            } else if (tokens.size() == 3) {
                ok = parse_type(tokens[1], property.type);
                property.name = std::string(tokens[2]);
            }
            if (!ok) {
                fail(
                    "expected \"property <type> <name>\" or \"property list <count type> "
                    "<index type> <name>\", got " +
                    quote(trim(line)));
            }
            header.elements.back().properties.push_back(std::move(property));
        } else if (is_text(line)) {
            if (unknown_lines++ == 0) {
                first_unknown =
                    "line " + std::to_string(lines.line_number()) + " " + quote(trim(line));
            }
        } else {
            fail("unexpected header line " + quote(trim(line)));
        }
    }
    if (!have_format)
        fail("the header has no format line");
    if (unknown_lines > 0) {
        header.notes.push_back(
            count_of(unknown_lines, "header line") + " without a PLY keyword read as " +
            (unknown_lines == 1 ? "a comment" : "comments") + " (first: " + first_unknown + ")");
    }
    header.body_offset = lines.offset();
    header.body_line = lines.line_number();
    return header;
}

// The body as a sequence of values. Binary: bytes in the file's byte order.
class BinarySource {
public:
    BinarySource(std::string_view data, bool big_endian, const std::string& name)
        : data_(data), big_endian_(big_endian), name_(name) {}

    void begin(const std::string& element, std::int64_t index) {
        element_ = &element;
        index_ = index;
    }
    void end() {}
    std::size_t remaining() const { return data_.size() - pos_; }
    std::size_t min_bytes(const PlyElement& e) const {
        std::size_t bytes = 0;
        for (const PlyProperty& p : e.properties)
            bytes += type_size(p.is_list ? p.count_type : p.type);
        return bytes;
    }

    double number(PlyType type) {
        const std::size_t size = type_size(type);
        if (remaining() < size)
            fail("unexpected end of file");
        unsigned char bytes[8];
        std::memcpy(bytes, data_.data() + pos_, size);
        pos_ += size;
        if (big_endian_) {
            for (std::size_t i = 0; i < size / 2; ++i)
                std::swap(bytes[i], bytes[size - 1 - i]);
        }
        return decode(type, bytes);
    }
    std::int64_t integer(PlyType type) { return static_cast<std::int64_t>(number(type)); }
    // Reads past n values of the given type (n is checked against the bytes left first).
    void skip(PlyType type, std::int64_t n) {
        const std::size_t size = type_size(type);
        if (static_cast<std::uint64_t>(n) > remaining() / size)
            fail("unexpected end of file");
        pos_ += static_cast<std::size_t>(n) * size;
    }
    // Whether n more values of this type can follow.
    bool can_hold(PlyType type, std::int64_t n) const {
        return static_cast<std::uint64_t>(n) <= remaining() / type_size(type);
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw IOException(
            message(kReadPly, name_, *element_ + " " + std::to_string(index_) + ": " + what));
    }

private:
    static double decode(PlyType type, const unsigned char* b) {
        switch (type) {
            case PlyType::Int8: {
                std::int8_t v;
                std::memcpy(&v, b, 1);
                return v;
            }
            case PlyType::UInt8:
                return b[0];
            case PlyType::Int16: {
                std::int16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case PlyType::UInt16: {
                std::uint16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case PlyType::Int32: {
                std::int32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::UInt32: {
                std::uint32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::Float32: {
                float v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::Float64: {
                double v;
                std::memcpy(&v, b, 8);
                return v;
            }
        }
        return 0;
    }

    std::string_view data_;
    std::size_t pos_ = 0;
    bool big_endian_;
    const std::string& name_;
    const std::string* element_ = nullptr;
    std::int64_t index_ = 0;
};

// Ascii: one element per line, whitespace-separated values.
class AsciiSource {
public:
    AsciiSource(std::string_view body, int first_line, const std::string& name)
        : lines_(body), line_offset_(first_line), name_(name) {}

    void begin(const std::string& element, std::int64_t index) {
        element_ = &element;
        index_ = index;
        std::string_view line;
        do {
            if (!lines_.next(line))
                fail("unexpected end of file");
            rest_ = trim(line);
        } while (rest_.empty());
        line_ = rest_;
    }
    void end() {
        std::string_view token;
        if (next_token(rest_, token))
            fail("unexpected extra values in " + quote(line_));
    }
    std::size_t remaining() const { return lines_.remaining(); }
    std::size_t min_bytes(const PlyElement&) const { return 2; }

    double number(PlyType) {
        const std::string_view token = next();
        double value = 0;
        if (!parse_double(token, value))
            fail("expected a number, got " + quote(token));
        return value;
    }
    std::int64_t integer(PlyType) {
        const std::string_view token = next();
        std::int64_t value = 0;
        if (!parse_int(token, value))
            fail("expected an integer, got " + quote(token));
        return value;
    }
    void skip(PlyType type, std::int64_t n) {
        if (!can_hold(type, n))
            fail("expected " + std::to_string(n) + " more values");
        for (std::int64_t k = 0; k < n; ++k)
            number(type);
    }
    // A value takes at least two characters of the line ("1 ").
    bool can_hold(PlyType, std::int64_t n) const {
        return static_cast<std::uint64_t>(n) <= (rest_.size() + 1) / 2;
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw IOException(message(kReadPly, name_, line_offset_ + lines_.line_number(),
                                  *element_ + " " + std::to_string(index_) + ": " + what));
    }

private:
    std::string_view next() {
        std::string_view token;
        if (!next_token(rest_, token))
            fail("too few values in " + quote(line_));
        return token;
    }

    LineReader lines_;
    int line_offset_;
    const std::string& name_;
    std::string_view line_, rest_;
    const std::string* element_ = nullptr;
    std::int64_t index_ = 0;
};

// Which properties of the vertex and face elements we keep.
struct PlyLayout {
    int vertex_element = -1, face_element = -1;
    int xyz[3] = {-1, -1, -1};
    int face_list = -1;
    int rgb[3] = {-1, -1, -1};  // vertex red, green, blue (all three or none)
    PlyType rgb_type[3] = {PlyType::UInt8, PlyType::UInt8, PlyType::UInt8};
    bool has_colors() const { return rgb[0] >= 0 && rgb[1] >= 0 && rgb[2] >= 0; }
};

// A colour channel in [0, 1]: integers over their type's range (uchar 255), floats as written.
double color_channel(double value, PlyType type) {
    double full = 1;
    switch (type) {
        case PlyType::Int8:
            full = 127;
            break;
        case PlyType::UInt8:
            full = 255;
            break;
        case PlyType::Int16:
            full = 32767;
            break;
        case PlyType::UInt16:
            full = 65535;
            break;
        case PlyType::Int32:
            full = 2147483647.0;
            break;
        case PlyType::UInt32:
            full = 4294967295.0;
            break;
        case PlyType::Float32:
        case PlyType::Float64:
            break;
    }
    return std::isfinite(value) ? std::clamp(value / full, 0.0, 1.0) : 0.0;
}

PlyLayout find_layout(const PlyHeader& header, const std::string& name) {
    PlyLayout layout;
    const auto fail = [&](const std::string& what) {
        throw IOException(message(kReadPly, name, what));
    };
    for (std::size_t e = 0; e < header.elements.size(); ++e) {
        const PlyElement& element = header.elements[e];
        if (element.name == "vertex" && layout.vertex_element < 0) {
            layout.vertex_element = static_cast<int>(e);
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                const int channel = property.name == "red"     ? 0
                                    : property.name == "green" ? 1
                                    : property.name == "blue"  ? 2
                                                               : -1;
                if (channel >= 0 && !property.is_list) {
                    layout.rgb[channel] = static_cast<int>(p);
                    layout.rgb_type[channel] = property.type;
                }
                const int axis = property.name == "x"   ? 0
                                 : property.name == "y" ? 1
                                 : property.name == "z" ? 2
                                                        : -1;
                if (axis < 0)
                    continue;
                if (property.is_list)
                    fail("vertex property " + property.name + " is a list");
                layout.xyz[axis] = static_cast<int>(p);
            }
            for (int k = 0; k < 3; ++k) {
                if (layout.xyz[k] < 0) {
                    fail(std::string("vertex element has no property ") + "xyz"[k]);
                }
            }
            if (element.count > INT_MAX)
                fail("too many vertices");
        } else if (element.name == "face" && layout.face_element < 0) {
            layout.face_element = static_cast<int>(e);
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (property.name != "vertex_indices" && property.name != "vertex_index")
                    continue;
                if (!property.is_list)
                    fail("face property " + property.name + " is not a list");
                if (!is_integral(property.type)) {
                    fail("face property " + property.name + " has non-integer indices");
                }
                layout.face_list = static_cast<int>(p);
                break;
            }
            if (layout.face_list < 0 && element.count > 0) {
                fail("face element has no vertex_indices list");
            }
        }
    }
    if (layout.vertex_element < 0)
        fail("no vertex element");
    return layout;
}

template <class Source>
Mesh read_body(Source& source, const PlyHeader& header, const PlyLayout& layout,
               const std::string& name, MatrixXd* colors) {
    const std::int64_t nv = header.elements[layout.vertex_element].count;
    const bool keep_colors = colors && layout.has_colors();
    std::vector<double> positions, rgb_values;
    std::vector<int> offsets{0}, corners;
    for (std::size_t e = 0; e < header.elements.size(); ++e) {
        const PlyElement& element = header.elements[e];
        // Nothing to read (and a huge count must not spin through empty instances).
        if (element.properties.empty())
            continue;
        const bool is_vertex = static_cast<int>(e) == layout.vertex_element;
        const bool is_face = static_cast<int>(e) == layout.face_element;
        const std::size_t fit =
            bounded_count(element.count, source.remaining(), source.min_bytes(element));
        if (is_vertex)
            positions.reserve(3 * fit);
        if (is_vertex && keep_colors)
            rgb_values.reserve(3 * fit);
        if (is_face) {
            offsets.reserve(fit + 1);
            corners.reserve(3 * fit);
        }
        for (std::int64_t i = 0; i < element.count; ++i) {
            source.begin(element.name, i);
            double xyz[3] = {0, 0, 0}, rgb[3] = {0, 0, 0};
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (!property.is_list) {
                    const double value = source.number(property.type);
                    if (!is_vertex)
                        continue;
                    for (int k = 0; keep_colors && k < 3; ++k) {
                        if (layout.rgb[k] == static_cast<int>(p))
                            rgb[k] = color_channel(value, property.type);
                    }
                    for (int k = 0; k < 3; ++k) {
                        if (layout.xyz[k] != static_cast<int>(p))
                            continue;
                        if (const std::string problem = coordinate_problem(value);
                            !problem.empty()) {
                            source.fail(problem);
                        }
                        xyz[k] = value;
                    }
                    continue;
                }
                const std::int64_t n = source.integer(property.count_type);
                if (n < 0)
                    source.fail("negative list length " + std::to_string(n));
                if (!is_face || layout.face_list != static_cast<int>(p)) {
                    source.skip(property.type, n);
                    continue;
                }
                if (n < 3) {
                    source.fail("has " + std::to_string(n) + " vertices, expected at least 3");
                }
                if (!source.can_hold(property.type, n)) {
                    source.fail("list of " + std::to_string(n) + " vertices: unexpected end of " +
                                "file");
                }
                for (std::int64_t k = 0; k < n; ++k) {
                    const std::int64_t index = source.integer(property.type);
                    if (index < 0 || index >= nv) {
                        source.fail("refers to vertex " + std::to_string(index) +
                                    " but the file has " + std::to_string(nv) + " vertices");
                    }
                    corners.push_back(static_cast<int>(index));
                }
                const std::span<const int> polygon(corners.data() + offsets.back(),
                                                   corners.size() - offsets.back());
                if (const int r = repeated_corner(polygon); r >= 0)
                    source.fail("is degenerate (repeats vertex " + std::to_string(r) + ")");
                offsets.push_back(static_cast<int>(corners.size()));
            }
            source.end();
            if (is_vertex)
                positions.insert(positions.end(), xyz, xyz + 3);
            if (is_vertex && keep_colors)
                rgb_values.insert(rgb_values.end(), rgb, rgb + 3);
        }
    }
    Mesh mesh = make_polygon_mesh(kReadPly, name, positions, std::move(offsets), std::move(corners),
                                  header.notes);
    if (colors) {
        // Vertex order and count are kept by make_polygon_mesh, so row i is vertex i's colour.
        colors->resize(keep_colors ? static_cast<Eigen::Index>(rgb_values.size() / 3) : 0, 3);
        for (Eigen::Index i = 0; i < colors->rows(); ++i) {
            for (int k = 0; k < 3; ++k)
                (*colors)(i, k) = rgb_values[3 * i + k];
        }
    }
    return mesh;
}

}  // namespace

Mesh parse_ply(std::string_view data, const std::string& name, MatrixXd* colors) {
    data = skip_byte_order_mark(data, kReadPly, name);
    const PlyHeader header = parse_header(data, name);
    try {
        const PlyLayout layout = find_layout(header, name);
        const std::string_view body = data.substr(header.body_offset);
        if (header.format == PlyFormat::Ascii) {
            AsciiSource source(body, header.body_line, name);
            return read_body(source, header, layout, name, colors);
        }
        BinarySource source(body, header.format == PlyFormat::BinaryBigEndian, name);
        return read_body(source, header, layout, name, colors);
    } catch (const IOException& e) {
        // A misspelt keyword read as a comment is the likely cause: say so.
        if (header.notes.empty())
            throw;
        throw IOException(std::string(e.what()) + "; note: " + header.notes.front());
    }
}

}  // namespace io_detail

Mesh read_ply(std::istream& in, const std::string& name) {
    return io_detail::parse_ply(io_detail::read_stream(in, "read_ply", name), name);
}

}  // namespace lapedit
