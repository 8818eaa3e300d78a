#include "engine/geometry/operators/interpolation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/checks.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/mesh/vertex_mask.h"

namespace lapedit {
namespace {

// Every connected component, isolated vertices included, needs a known vertex: an unknown vertex
// without any known one in reach has no value to average towards ((D − W)_uu is singular there).
void require_known_per_component(const Mesh& mesh, const std::vector<char>& is_known,
                                 const std::string& who) {
    std::vector<int> known;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (is_known[v])
            known.push_back(v);
    }
    if (const std::optional<int> c = component_without(mesh, known, true)) {
        throw InvalidInputException(who + ": " + describe_component(mesh, *c) +
                                    " has unknown values but no known value to interpolate from");
    }
}

// Known mask of one column; rejects infinities (NaN is the only "unknown").
std::vector<char> known_mask(const VectorXd& values, const std::string& who) {
    std::vector<char> known(values.size(), 0);
    for (Eigen::Index v = 0; v < values.size(); ++v) {
        if (std::isinf(values[v])) {
            throw InvalidInputException(who + ": the value at vertex " + std::to_string(v) +
                                        " is infinite (use NaN for unknown)");
        }
        known[v] = !std::isnan(values[v]);
    }
    return known;
}

// Values whose largest magnitude is within 2^±kValueScaleBits are solved as they are (0);
// others by the power of two that brings the largest near 1.
constexpr int kValueScaleBits = 256;

int value_exponent(const MatrixXd& Y) {
    const double m = Y.size() ? Y.cwiseAbs().maxCoeff() : 0.0;
    if (!(m > 0.0))
        return 0;
    int e = 0;
    std::frexp(m, &e);
    return std::abs(e) > kValueScaleBits ? e : 0;
}

MatrixXd ldexp_all(const MatrixXd& Y, int k) {
    MatrixXd X(Y.rows(), Y.cols());
    for (Eigen::Index i = 0; i < Y.size(); ++i)
        X.data()[i] = std::ldexp(Y.data()[i], k);
    return X;
}

}  // namespace

void harmonic_interpolation_precompute(const Mesh& mesh, const std::vector<int>& known,
                                       const WeightOptions& weights,
                                       HarmonicInterpolationData& data, SolverBackend backend) {
    const std::string who = "harmonic_interpolation_precompute";
    if (known.empty()) {
        throw InvalidInputException(who + ": no known vertex given");
    }
    check_vertex_ids(mesh, known, who.c_str());
    check_distinct_ids(known, who.c_str(), "given");
    std::vector<char> is_known(mesh.num_vertices(), 0);
    for (const int v : known)
        is_known[v] = 1;
    require_known_per_component(mesh, is_known, who);
    // Build into a fresh object, so a failure leaves `data` as it was.
    HarmonicInterpolationData next;
    next.num_vertices = mesh.num_vertices();
    next.known = known;
    if (known.size() < static_cast<size_t>(mesh.num_vertices())) {
        min_quad_with_fixed_precompute(symmetric_laplacian(mesh, weights), known, next.system,
                                       backend);
    }
    data = std::move(next);
}

MatrixXd harmonic_interpolation_solve(const HarmonicInterpolationData& data, const MatrixXd& Y) {
    const std::string who = "harmonic_interpolation_solve";
    if (Y.rows() != static_cast<Eigen::Index>(data.known.size())) {
        throw InvalidInputException(who + ": expected " + std::to_string(data.known.size()) +
                                    " rows of known values, got " + std::to_string(Y.rows()));
    }
    if (!Y.allFinite()) {
        throw InvalidInputException(who + ": a known value is not finite");
    }
    MatrixXd X;
    if (data.known.size() == static_cast<size_t>(data.num_vertices)) {
        X.resize(data.num_vertices, Y.cols());
    } else if (const int k = value_exponent(Y); k != 0) {
        // Interpolation is linear: solved for Y / 2^k (values near 1, no overflow in the
        // right-hand side or the sweeps) and scaled back exactly.
        X = min_quad_with_fixed_solve(data.system, MatrixXd(), ldexp_all(Y, -k));
        X = ldexp_all(X, k);
    } else {
        X = min_quad_with_fixed_solve(data.system, MatrixXd(), Y);
    }
    // The known rows are the given values exactly, whatever the solver wrote there.
    for (size_t i = 0; i < data.known.size(); ++i)
        X.row(data.known[i]) = Y.row(i);
    require_finite_result(X, who.c_str(), "an interpolated value");
    return X;
}

VectorXd interpolate_function(const Mesh& mesh, const VectorXd& values,
                              const WeightOptions& weights) {
    const std::string who = "interpolate_function";
    if (values.size() != mesh.num_vertices()) {
        throw InvalidInputException(who + ": expected " + std::to_string(mesh.num_vertices()) +
                                    " values (one per vertex), got " +
                                    std::to_string(values.size()));
    }
    const std::vector<char> mask = known_mask(values, who);
    const std::vector<int> known = ids_of(mask);
    if (known.empty()) {
        throw InvalidInputException(who + ": no vertex has a known value (all are NaN)");
    }
    require_known_per_component(mesh, mask, who);
    if (known.size() == static_cast<size_t>(mesh.num_vertices()))
        return values;
    HarmonicInterpolationData data;
    harmonic_interpolation_precompute(mesh, known, weights, data);
    VectorXd Y(known.size());
    for (size_t i = 0; i < known.size(); ++i)
        Y[i] = values[known[i]];
    return harmonic_interpolation_solve(data, Y);
}

MatrixXd interpolate_functions(const Mesh& mesh, const MatrixXd& values,
                               const WeightOptions& weights) {
    const std::string who = "interpolate_functions";
    if (values.rows() != mesh.num_vertices()) {
        throw InvalidInputException(who + ": expected " + std::to_string(mesh.num_vertices()) +
                                    " rows (one per vertex), got " + std::to_string(values.rows()));
    }
    // Group the columns by their unknown pattern: one factorization per distinct pattern.
    std::map<std::vector<char>, std::vector<Eigen::Index>> groups;
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
        const std::string column = who + ": column " + std::to_string(c);
        std::vector<char> mask = known_mask(values.col(c), column);
        if (std::find(mask.begin(), mask.end(), 1) == mask.end()) {
            throw InvalidInputException(column + ": no vertex has a known value (all are NaN)");
        }
        require_known_per_component(mesh, mask, column);
        groups[std::move(mask)].push_back(c);
    }
    MatrixXd X = values;
    for (const auto& [mask, columns] : groups) {
        const std::vector<int> known = ids_of(mask);
        if (known.size() == static_cast<size_t>(mesh.num_vertices()))
            continue;
        HarmonicInterpolationData data;
        harmonic_interpolation_precompute(mesh, known, weights, data);
        MatrixXd Y(known.size(), columns.size());
        for (size_t j = 0; j < columns.size(); ++j) {
            for (size_t i = 0; i < known.size(); ++i)
                Y(i, j) = values(known[i], columns[j]);
        }
        const MatrixXd solved = harmonic_interpolation_solve(data, Y);
        for (size_t j = 0; j < columns.size(); ++j)
            X.col(columns[j]) = solved.col(j);
    }
    return X;
}

}  // namespace lapedit
