#include "engine/geometry/io/io_detail.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <istream>
#include <memory>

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
