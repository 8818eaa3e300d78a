#include "engine/geometry/deform/laplacian_editing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/checks.h"

namespace lapedit {
namespace {

void validate_anchors(const Mesh& mesh, const std::vector<int>& anchors, const char* who) {
    check_vertex_ids(mesh, anchors, who);
    check_distinct_ids(anchors, who, "anchored");
    if (anchors.empty()) {
        throw InvalidInputException(std::string(who) +
                                    ": at least one anchor is needed to fix the translation");
    }
    require_anchor_per_component(mesh, anchors, who);
}

void validate_targets(const MatrixXd& T, size_t count, const char* who) {
    check_targets(T, count, who, "anchor");
}

// Vertices without faces have no Laplacian row: the unanchored ones are pinned at their rest
// positions; an anchored one is held by its anchor alone (so it goes to its target, and a hard
// constraint does not fix it twice).
std::vector<int> unanchored_isolated(const Mesh& mesh, const std::vector<int>& anchors) {
    std::vector<int> sorted = anchors;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> out;
    for (const int v : mesh.topology().isolated_vertices) {
        if (!std::binary_search(sorted.begin(), sorted.end(), v))
            out.push_back(v);
    }
    return out;
}

}  // namespace

void require_anchor_per_component(const Mesh& mesh, const std::vector<int>& vertices,
                                  const char* who) {
    if (const std::optional<int> c = component_without(mesh, vertices)) {
        throw InvalidInputException(std::string(who) + ": " + describe_component(mesh, *c) +
                                    " has no anchor; the mesh has " +
                                    std::to_string(mesh.topology().num_components) +
                                    " components and each needs at least one");
    }
}

void least_squares_editing_precompute(const Mesh& rest, const std::vector<int>& anchors,
                                      const EditingOptions& options,
                                      LeastSquaresEditingData& data) {
    constexpr const char* who = "least_squares_editing_precompute";
    validate_anchors(rest, anchors, who);
    if (!(options.anchor_weight > 0) || !std::isfinite(options.anchor_weight)) {
        throw InvalidInputException(std::string(who) + ": anchor weight must be positive, got " +
                                    std::to_string(options.anchor_weight));
    }
    // Build into a fresh object, so a failure leaves `data` as it was.
    LeastSquaresEditingData next;
    next.anchors = anchors;
    next.options = options;
    next.rest = rest.positions();
    next.isolated = unanchored_isolated(rest, anchors);
    next.solver = Factorization(options.backend);
    const SparseMatrix L = normalized_laplacian(rest, options.weights);
    const SparseMatrix Lt = L.transpose();
    next.Lt_delta = Lt * (L * next.rest);
    SparseMatrix A = Lt * L;
    const double w2 = options.anchor_weight * options.anchor_weight;
    std::vector<Triplet> diagonal;
    for (const int a : anchors)
        diagonal.emplace_back(a, a, w2);
    // Vertices without faces have no Laplacian row: pin them where they are.
    for (const int v : next.isolated)
        diagonal.emplace_back(v, v, 1.0);
    SparseMatrix D(rest.num_vertices(), rest.num_vertices());
    D.setFromTriplets(diagonal.begin(), diagonal.end());
    next.A = A + D;
    next.solver.compute(next.A);
    next.factored_anchor.assign(rest.num_vertices(), 0);
    for (const int a : anchors)
        next.factored_anchor[a] = 1;
    data = std::move(next);
}

MatrixXd least_squares_editing_solve(const LeastSquaresEditingData& data, const MatrixXd& T) {
    validate_targets(T, data.anchors.size(), "least_squares_editing_solve");
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    MatrixXd B = data.Lt_delta;
    for (size_t i = 0; i < data.anchors.size(); ++i)
        B.row(data.anchors[i]) += w2 * T.row(i);
    // Isolated vertices: zero Laplacian row and column, a pin of weight 1.
    for (const int v : data.isolated)
        B.row(v) = data.rest.row(v);
    MatrixXd X = least_squares_editing_system_solve(data, B);
    if (data.options.restore_anchors) {
        for (size_t i = 0; i < data.anchors.size(); ++i)
            X.row(data.anchors[i]) = T.row(i);
    }
    return X;
}

MatrixXd least_squares_editing_system_solve(const LeastSquaresEditingData& data,
                                            const MatrixXd& B) {
    MatrixXd X = data.solver.solve(B);
    const SystemCorrection& c = data.correction;
    if (c.empty())
        return X;
    // The touched rows are all free: their condition is the row of the changed matrix.
    MatrixXd values(c.size(), B.cols());
    for (int i = 0; i < c.size(); ++i)
        values.row(i) = B.row(c.rows[i]);
    system_correction_apply(CorrectionBase{data.A, nullptr, data.solver}, c, values, X);
    return X;
}

bool least_squares_editing_change_anchors(const Mesh& rest, LeastSquaresEditingData& data,
                                          const std::vector<int>& anchors, int max_touched) {
    constexpr const char* who = "least_squares_editing_change_anchors";
    const int n = static_cast<int>(data.rest.rows());
    if (rest.num_vertices() != n || static_cast<int>(data.factored_anchor.size()) != n ||
        !data.solver.ready())
        return false;
    validate_anchors(rest, anchors, who);
    if (unanchored_isolated(rest, anchors) != data.isolated)
        return false;
    std::vector<char> anchored(n, 0);
    for (const int a : anchors)
        anchored[a] = 1;
    // Touched: every vertex touched before, and those whose anchor differs from the factor's.
    std::vector<int> rows = data.correction.rows;
    std::vector<char> touched(n, 0);
    for (const int r : rows)
        touched[r] = 1;
    for (int v = 0; v < n; ++v) {
        if (!touched[v] && anchored[v] != data.factored_anchor[v]) {
            rows.push_back(v);
            touched[v] = 1;
        }
    }
    if (static_cast<int>(rows.size()) > max_touched)
        return false;
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    std::vector<double> shift(rows.size());
    for (size_t i = 0; i < rows.size(); ++i)
        shift[i] = w2 * (double(anchored[rows[i]]) - double(data.factored_anchor[rows[i]]));
    // The kept columns move over (data.correction loses them only on success).
    SystemCorrection c =
        system_correction_extend(CorrectionBase{data.A, nullptr, data.solver}, rows,
                                 std::vector<char>(rows.size(), 0), shift, data.correction);
    data.anchors = anchors;
    data.correction = std::move(c);
    return true;
}

void least_squares_editing_add_anchor(LeastSquaresEditingData& data, int vertex) {
    const std::string who = "least_squares_editing_add_anchor";
    const int n = static_cast<int>(data.rest.rows());
    if (vertex < 0 || vertex >= n) {
        throw InvalidInputException(who + ": vertex " + std::to_string(vertex) +
                                    " is out of range [0, " + std::to_string(n) + ")");
    }
    if (std::find(data.anchors.begin(), data.anchors.end(), vertex) != data.anchors.end()) {
        throw InvalidInputException(who + ": vertex " + std::to_string(vertex) +
                                    " is already anchored");
    }
    if (data.solver.backend() != SolverBackend::Cholmod) {
        throw SolverException(who + ": the " + to_string(data.solver.backend()) +
                              " backend has no rank-1 update; precompute instead");
    }
    if (!data.correction.empty()) {
        throw SolverException(who + ": the anchors were changed by a correction " +
                              "(least_squares_editing_change_anchors); change them that way");
    }
    // An update (delta > 0) of a positive definite matrix cannot fail numerically.
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    data.solver.update_diagonal(vertex, w2);
    data.A.coeffRef(vertex, vertex) += w2;
    data.factored_anchor[vertex] = 1;
    data.anchors.push_back(vertex);
}

void least_squares_editing_remove_anchor(const Mesh& rest, LeastSquaresEditingData& data,
                                         int index) {
    const std::string who = "least_squares_editing_remove_anchor";
    if (index < 0 || index >= static_cast<int>(data.anchors.size())) {
        throw InvalidInputException(who + ": anchor " + std::to_string(index) +
                                    " is out of range [0, " + std::to_string(data.anchors.size()) +
                                    ")");
    }
    if (rest.num_vertices() != data.rest.rows()) {
        throw InvalidInputException(who + ": the mesh has " + std::to_string(rest.num_vertices()) +
                                    " vertices, the prepared system " +
                                    std::to_string(data.rest.rows()));
    }
    if (data.solver.backend() != SolverBackend::Cholmod) {
        throw SolverException(who + ": the " + to_string(data.solver.backend()) +
                              " backend has no rank-1 update; precompute instead");
    }
    std::vector<int> remaining = data.anchors;
    remaining.erase(remaining.begin() + index);
    if (remaining.empty()) {
        throw InvalidInputException(who + ": anchor " + std::to_string(index) +
                                    " is the last one; at least one is needed");
    }
    require_anchor_per_component(rest, remaining, who.c_str());
    if (!data.correction.empty()) {
        throw SolverException(who + ": the anchors were changed by a correction " +
                              "(least_squares_editing_change_anchors); change them that way");
    }
    // Every component keeps an anchor, so the downdated matrix stays positive definite.
    const double w2 = data.options.anchor_weight * data.options.anchor_weight;
    const int vertex = data.anchors[index];
    data.solver.update_diagonal(vertex, -w2);
    data.A.coeffRef(vertex, vertex) -= w2;
    data.factored_anchor[vertex] = 0;
    data.anchors = std::move(remaining);
}

MatrixXd least_squares_editing(const Mesh& rest, const std::vector<int>& anchors, const MatrixXd& T,
                               const EditingOptions& options) {
    LeastSquaresEditingData data;
    least_squares_editing_precompute(rest, anchors, options, data);
    return least_squares_editing_solve(data, T);
}

void hard_editing_precompute(const Mesh& rest, const std::vector<int>& anchors,
                             const EditingOptions& options, HardEditingData& data) {
    constexpr const char* who = "hard_editing_precompute";
    validate_anchors(rest, anchors, who);
    HardEditingData next;
    next.anchors = anchors;
    next.rest = rest.positions();
    next.isolated = unanchored_isolated(rest, anchors);
    const SparseMatrix L = normalized_laplacian(rest, options.weights);
    const SparseMatrix Lt = L.transpose();
    next.Lt_delta = Lt * (L * next.rest);
    std::vector<int> known = anchors;
    known.insert(known.end(), next.isolated.begin(), next.isolated.end());
    min_quad_with_fixed_precompute(Lt * L, known, next.system, options.backend);
    data = std::move(next);
}

bool hard_editing_change_anchors(const Mesh& rest, HardEditingData& data,
                                 const std::vector<int>& anchors, int max_touched) {
    constexpr const char* who = "hard_editing_change_anchors";
    if (rest.num_vertices() != data.rest.rows() || data.system.slot.empty())
        return false;
    validate_anchors(rest, anchors, who);
    if (unanchored_isolated(rest, anchors) != data.isolated)
        return false;
    std::vector<int> known = anchors;
    known.insert(known.end(), data.isolated.begin(), data.isolated.end());
    if (!min_quad_with_fixed_change_known(data.system, known, max_touched))
        return false;
    data.anchors = anchors;
    return true;
}

MatrixXd hard_editing_solve(const HardEditingData& data, const MatrixXd& T) {
    validate_targets(T, data.anchors.size(), "hard_editing_solve");
    MatrixXd Y(data.anchors.size() + data.isolated.size(), 3);
    Y.topRows(data.anchors.size()) = T;
    for (size_t i = 0; i < data.isolated.size(); ++i) {
        Y.row(data.anchors.size() + i) = data.rest.row(data.isolated[i]);
    }
    return min_quad_with_fixed_solve(data.system, data.Lt_delta, Y);
}

}  // namespace lapedit
