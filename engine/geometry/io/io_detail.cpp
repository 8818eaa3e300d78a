#include "engine/geometry/io/io_detail.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <memory>
#include <numeric>

#include "engine/geometry/core/exceptions.h"

namespace lapedit::io_detail {

bool LineReader::next(std::string_view& line) {
    if (pos_ >= text_.size())
        return false;
    const std::size_t begin = pos_;
    std::size_t end = begin;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r')
        ++end;
    line = text_.substr(begin, end - begin);
    pos_ = end;
    if (pos_ < text_.size()) {
        if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n')
            ++pos_;
        ++pos_;
    }
    ++line_;
    return true;
}

std::string_view trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && is_space(s[b]))
        ++b;
    while (e > b && is_space(s[e - 1]))
        --e;
    return s.substr(b, e - b);
}

std::string_view strip_comment(std::string_view line, char marker) {
    const std::size_t hash = line.find(marker);
    return trim(hash == std::string_view::npos ? line : line.substr(0, hash));
}

bool next_token(std::string_view& s, std::string_view& token) {
    std::size_t b = 0;
    while (b < s.size() && is_space(s[b]))
        ++b;
    if (b == s.size()) {
        s = {};
        return false;
    }
    std::size_t e = b;
    while (e < s.size() && !is_space(s[e]))
        ++e;
    token = s.substr(b, e - b);
    s.remove_prefix(e);
    return true;
}

void split_tokens(std::string_view s, std::vector<std::string_view>& tokens) {
    tokens.clear();
    std::string_view token;
    while (next_token(s, token))
        tokens.push_back(token);
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
        if (lower(a[i]) != lower(b[i]))
            return false;
    }
    return true;
}

namespace {

// from_chars rejects a leading '+'; accept it when a digit or '.' follows.
std::string_view without_plus(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') {
        token.remove_prefix(1);
    }
    return token;
}

// The whole token as a number; out-of-range values (1e999) are errors rather than a silent
// infinity or a wrapped integer.
template <class Number>
bool parse_number(std::string_view token, Number& value) {
    token = without_plus(token);
    if (token.empty())
        return false;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    return ec == std::errc() && ptr == end;
}

}  // namespace

bool parse_double(std::string_view token, double& value) {
    return parse_number(token, value);
}

bool parse_int(std::string_view token, std::int64_t& value) {
    return parse_number(token, value);
}

std::string quote(std::string_view s, std::size_t max_length) {
    std::string out = "\"";
    for (std::size_t i = 0; i < s.size() && i < max_length; ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        out += (c < 0x20 || c == 0x7f) ? '?' : s[i];
    }
    if (s.size() > max_length)
        out += "...";
    return out + "\"";
}

std::string message(const char* who, const std::string& name, const std::string& what) {
    return std::string(who) + ": " + name + ": " + what;
}

std::string message(const char* who, const std::string& name, int line, const std::string& what) {
    if (line <= 0)
        return message(who, name, what);
    return std::string(who) + ": " + name + ":" + std::to_string(line) + ": " + what;
}

std::string read_stream(std::istream& in, const char* who, const std::string& name) {
    std::string data;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
        data.append(buffer, static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad())
        throw IOException(message(who, name, "read error"));
    return data;
}

std::string read_file(const std::string& path, const char* who, std::uint64_t max_bytes) {
    return read_input_file(path, who, max_bytes);
}

}  // namespace lapedit::io_detail

namespace lapedit {

std::string_view skip_byte_order_mark(std::string_view text, const char* who,
                                      const std::string& name) {
    if (text.starts_with("\xEF\xBB\xBF"))
        return text.substr(3);
    const char* encoding = nullptr;
    if (text.starts_with(std::string_view("\xFF\xFE\0\0", 4)) ||
        text.starts_with(std::string_view("\0\0\xFE\xFF", 4))) {
        encoding = "UTF-32";
    } else if (text.starts_with("\xFF\xFE") || text.starts_with("\xFE\xFF")) {
        encoding = "UTF-16";
    }
    if (encoding) {
        throw IOException(std::string(who) + ": " + name + " is " + encoding +
                          " encoded; save it as UTF-8 or ASCII");
    }
    return text;
}

}  // namespace lapedit

namespace lapedit::io_detail {

std::size_t bounded_count(std::uint64_t count, std::size_t available_bytes, std::size_t min_bytes) {
    const std::uint64_t fit = available_bytes / std::max<std::size_t>(min_bytes, 1);
    return static_cast<std::size_t>(std::min(count, fit));
}

void fan_triangulate(const int* polygon, int n, std::vector<int>& triangles) {
    for (int k = 1; k + 1 < n; ++k) {
        triangles.push_back(polygon[0]);
        triangles.push_back(polygon[k]);
        triangles.push_back(polygon[k + 1]);
    }
}

std::string coordinate_problem(double x, std::string_view token) {
    std::string spelled;
    if (token.empty()) {
        append_number(spelled, x);
    } else {
        spelled = quote(token);
    }
    if (!std::isfinite(x))
        return "non-finite coordinate " + spelled;
    if (std::abs(x) > kMaxInputMagnitude)
        return "coordinate " + spelled + " outside ±1e300";
    return "";
}

std::string count_of(std::size_t count, const char* noun) {
    return std::to_string(count) + " " + noun + (count == 1 ? "" : "s");
}

Mesh make_mesh(const char* who, const std::string& name, const std::vector<double>& positions,
               const std::vector<int>& triangles, std::vector<std::string> notes) {
    using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    using RowMajorXi = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
    const auto nv = static_cast<Eigen::Index>(positions.size() / 3);
    const auto nf = static_cast<Eigen::Index>(triangles.size() / 3);
    MatrixXd V = Eigen::Map<const RowMajorXd>(positions.data(), nv, 3);
    MatrixXi F = Eigen::Map<const RowMajorXi>(triangles.data(), nf, 3);
    // A face listed twice doubles the weights of its edges and makes them non-manifold: the
    // later copies are removed (vertex ids, the user's handles, are kept).
    if (const std::vector<int> duplicates = duplicate_faces(F); !duplicates.empty()) {
        MatrixXi kept(F.rows() - static_cast<Eigen::Index>(duplicates.size()), 3);
        Eigen::Index row = 0;
        std::size_t next = 0;
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            if (next < duplicates.size() && duplicates[next] == f) {
                ++next;
                continue;
            }
            kept.row(row++) = F.row(f);
        }
        notes.push_back(count_of(duplicates.size(), "duplicate face") +
                        " removed (the vertices of an earlier face, in either orientation; "
                        "first: face " +
                        std::to_string(duplicates.front()) + " of the triangulated file)");
        F = std::move(kept);
    }
    try {
        Mesh mesh(std::move(V), std::move(F));
        for (std::string& note : notes)
            mesh.add_read_note(std::move(note));
        return mesh;
    } catch (const InvalidInputException& e) {
        throw IOException(message(who, name, e.what()));
    }
}

Mesh make_polygon_mesh(const char* who, const std::string& name,
                       const std::vector<double>& positions, std::vector<int> offsets,
                       std::vector<int> corners, std::vector<std::string> notes) {
    const auto np = static_cast<int>(offsets.size()) - 1;
    bool all_triangles = true;
    for (int p = 0; p < np && all_triangles; ++p)
        all_triangles = offsets[p + 1] - offsets[p] == 3;
    if (all_triangles)
        return make_mesh(who, name, positions, corners, std::move(notes));

    // Polygons listed twice (the same vertex set, in any order) are removed, as triangles are.
    std::vector<std::pair<std::vector<int>, int>> keys(static_cast<std::size_t>(np));
    for (int p = 0; p < np; ++p) {
        keys[p].first.assign(corners.begin() + offsets[p], corners.begin() + offsets[p + 1]);
        std::sort(keys[p].first.begin(), keys[p].first.end());
        keys[p].second = p;
    }
    std::sort(keys.begin(), keys.end());
    std::vector<char> removed(static_cast<std::size_t>(np), 0);
    std::size_t duplicates = 0;
    int first_duplicate = np;
    for (std::size_t i = 1; i < keys.size(); ++i) {
        if (keys[i].first == keys[i - 1].first) {
            removed[keys[i].second] = 1;
            ++duplicates;
            first_duplicate = std::min(first_duplicate, keys[i].second);
        }
    }
    keys = {};
    if (duplicates > 0) {
        std::vector<int> kept_offsets{0}, kept_corners;
        for (int p = 0; p < np; ++p) {
            if (removed[p])
                continue;
            kept_corners.insert(kept_corners.end(), corners.begin() + offsets[p],
                                corners.begin() + offsets[p + 1]);
            kept_offsets.push_back(static_cast<int>(kept_corners.size()));
        }
        notes.push_back(count_of(duplicates, "duplicate face") +
                        " removed (the vertices of an earlier face, in any order; first: face " +
                        std::to_string(first_duplicate) + " of the file)");
        offsets = std::move(kept_offsets);
        corners = std::move(kept_corners);
    }

    PolygonFaces polygons;
    polygons.offsets = std::move(offsets);
    polygons.corners = std::move(corners);
    std::vector<int> triangles, owner;
    for (int p = 0; p < polygons.num_polygons(); ++p) {
        const auto c = polygons.polygon(p);
        for (std::size_t k = 1; k + 1 < c.size(); ++k) {
            if (repeated_vertex(c[0], c[k], c[k + 1]) >= 0)
                continue;  // a bridge's end meets corner 0 again: no area
            triangles.insert(triangles.end(), {c[0], c[k], c[k + 1]});
            owner.push_back(p);
        }
    }
    using RowMajorXd = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
    using RowMajorXi = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
    MatrixXd V = Eigen::Map<const RowMajorXd>(positions.data(),
                                              static_cast<Eigen::Index>(positions.size() / 3), 3);
    MatrixXi F = Eigen::Map<const RowMajorXi>(triangles.data(),
                                              static_cast<Eigen::Index>(triangles.size() / 3), 3);
    // A fan triangle on an earlier triangle (a triangle and a quad over it) would double the
    // weights of its edges: it leaves the triangles, its polygon stays.
    if (const std::vector<int> again = duplicate_faces(F); !again.empty()) {
        MatrixXi kept(F.rows() - static_cast<Eigen::Index>(again.size()), 3);
        std::vector<int> kept_owner;
        std::size_t next = 0;
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            if (next < again.size() && again[next] == f) {
                ++next;
                continue;
            }
            kept.row(static_cast<Eigen::Index>(kept_owner.size())) = F.row(f);
            kept_owner.push_back(owner[f]);
        }
        notes.push_back(count_of(again.size(), "fan triangle") +
                        " of the polygons left out of the triangles the operators use (the "
                        "vertices of an earlier triangle; first: triangle " +
                        std::to_string(again.front()) + " of the fan triangulation)");
        F = std::move(kept);
        owner = std::move(kept_owner);
    }
    polygons.triangle_offsets.assign(static_cast<std::size_t>(polygons.num_polygons()) + 1, 0);
    for (const int p : owner)
        ++polygons.triangle_offsets[p + 1];
    std::partial_sum(polygons.triangle_offsets.begin(), polygons.triangle_offsets.end(),
                     polygons.triangle_offsets.begin());
    polygons.triangle_polygon = std::move(owner);
    try {
        Mesh mesh(std::move(V), std::move(F), std::move(polygons));
        for (std::string& note : notes)
            mesh.add_read_note(std::move(note));
        return mesh;
    } catch (const InvalidInputException& e) {
        throw IOException(message(who, name, e.what()));
    }
}

void append_number(std::string& out, double value) {
    char buffer[64];
    const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, ptr);
}

void append_number(std::string& out, std::int64_t value) {
    char buffer[32];
    const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, ptr);
}

}  // namespace lapedit::io_detail
