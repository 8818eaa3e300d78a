#include "engine/geometry/io/field_io.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace {

// Lines of a text file with their 1-based numbers, comments and blanks dropped, each split
// into whitespace-separated tokens.
struct Line {
    int number;
    std::vector<std::string> tokens;
};

std::vector<Line> read_lines(const std::string& path, const char* who) {
    // A regular file of bounded size only (no FIFO, no /dev/zero).
    std::istringstream in(std::string(skip_byte_order_mark(read_input_file(path, who), who, path)));
    std::vector<Line> lines;
    std::string text;
    int number = 0;
    while (std::getline(in, text)) {
        ++number;
        const auto hash = text.find('#');
        if (hash != std::string::npos)
            text.resize(hash);
        std::istringstream words(text);
        Line line{number, {}};
        for (std::string w; words >> w;)
            line.tokens.push_back(w);
        if (!line.tokens.empty())
            lines.push_back(std::move(line));
    }
    return lines;
}

double parse_value(const std::string& token, const std::string& path, int line, const char* who) {
    if (token == "nan" || token == "NaN" || token == "NAN") {
        return std::numeric_limits<double>::quiet_NaN();
    }
    double value = 0;
    if (!io_detail::parse_double(token, value) || std::isinf(value)) {
        throw IOException(std::string(who) + ": " + path + ":" + std::to_string(line) +
                          ": expected a number, got \"" + token + "\"");
    }
    if (std::abs(value) > kMaxInputMagnitude) {
        throw IOException(std::string(who) + ": " + path + ":" + std::to_string(line) +
                          ": value \"" + token + "\" outside ±1e300");
    }
    return value;
}

void check_count(size_t got, int expected, const std::string& path, const char* who) {
    if (static_cast<int>(got) != expected) {
        throw IOException(std::string(who) + ": " + path + ": expected " +
                          std::to_string(expected) + " lines (one per vertex), got " +
                          std::to_string(got));
    }
}

template <class Write>
void write_text(const std::string& path, Write&& write) {
    std::ostringstream out;
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    write(out);
    write_file_atomically(path, out.str());
}

}  // namespace

VectorXd read_vertex_function(const std::string& path, int num_vertices,
                              std::optional<double> empty_value) {
    constexpr const char* who = "read_vertex_function";
    const auto lines = read_lines(path, who);
    check_count(lines.size(), num_vertices, path, who);
    VectorXd values(num_vertices);
    for (int i = 0; i < num_vertices; ++i) {
        const Line& line = lines[i];
        if (line.tokens.size() != 1) {
            throw IOException(std::string(who) + ": " + path + ":" + std::to_string(line.number) +
                              ": expected one value, got " + std::to_string(line.tokens.size()));
        }
        double v = parse_value(line.tokens[0], path, line.number, who);
        if (empty_value && v == *empty_value)
            v = std::numeric_limits<double>::quiet_NaN();
        values[i] = v;
    }
    return values;
}

void write_vertex_function(const std::string& path, const VectorXd& values, bool unknown_allowed) {
    for (Eigen::Index i = 0; i < values.size(); ++i) {
        if (std::isinf(values[i]) || (std::isnan(values[i]) && !unknown_allowed)) {
            throw InvalidInputException(
                "write_vertex_function: " + path + ": the value of vertex " + std::to_string(i) +
                " is not finite (" + std::to_string(values[i]) + "); nothing written");
        }
    }
    write_text(path, [&](std::ostream& out) {
        for (int i = 0; i < values.size(); ++i)
            out << values[i] << "\n";
    });
}

MatrixXd read_uv(const std::string& path, int num_vertices) {
    constexpr const char* who = "read_uv";
    const auto lines = read_lines(path, who);
    check_count(lines.size(), num_vertices, path, who);
    MatrixXd uv(num_vertices, 2);
    for (int i = 0; i < num_vertices; ++i) {
        const Line& line = lines[i];
        if (line.tokens.size() != 2) {
            throw IOException(std::string(who) + ": " + path + ":" + std::to_string(line.number) +
                              ": expected \"u v\", got " + std::to_string(line.tokens.size()) +
                              " values");
        }
        for (int k = 0; k < 2; ++k) {
            uv(i, k) = parse_value(line.tokens[k], path, line.number, who);
            if (std::isnan(uv(i, k))) {
                throw IOException(std::string(who) + ": " + path + ":" +
                                  std::to_string(line.number) + ": coordinate is nan");
            }
        }
    }
    return uv;
}

void write_uv(const std::string& path, const MatrixXd& uv) {
    for (Eigen::Index i = 0; i < uv.rows(); ++i) {
        if (!uv.row(i).allFinite()) {
            throw InvalidInputException("write_uv: " + path + ": the uv of vertex " +
                                        std::to_string(i) + " is not finite; nothing written");
        }
    }
    write_matrix(path, uv);
}

void write_matrix(const std::string& path, const MatrixXd& M) {
    write_text(path, [&](std::ostream& out) {
        for (int i = 0; i < M.rows(); ++i) {
            for (int j = 0; j < M.cols(); ++j)
                out << (j ? " " : "") << M(i, j);
            out << "\n";
        }
    });
}

void write_matrix_market(const std::string& path, const SparseMatrix& A) {
    write_text(path, [&](std::ostream& out) {
        out << "%%MatrixMarket matrix coordinate real general\n";
        out << A.rows() << " " << A.cols() << " " << A.nonZeros() << "\n";
        for (int k = 0; k < A.outerSize(); ++k) {
            for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
                out << it.row() + 1 << " " << it.col() + 1 << " " << it.value() << "\n";
            }
        }
    });
}

void write_matrix_market(const std::string& path, const MatrixXd& A) {
    write_text(path, [&](std::ostream& out) {
        out << "%%MatrixMarket matrix array real general\n";
        out << A.rows() << " " << A.cols() << "\n";
        for (int j = 0; j < A.cols(); ++j) {
            for (int i = 0; i < A.rows(); ++i)
                out << A(i, j) << "\n";
        }
    });
}

}  // namespace lapedit
