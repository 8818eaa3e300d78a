#include "engine/geometry/laplacian_editing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/geometry/checks.h"
#include "engine/geometry/exceptions.h"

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
    if (T.rows() != static_cast<Eigen::Index>(count) || T.cols() != 3) {
        throw InvalidInputException(std::string(who) + ": expected " + std::to_string(count) +
                                    " by 3 anchor targets, got " + std::to_string(T.rows()) +
                                    " by " + std::to_string(T.cols()));
    }
    if (!T.allFinite()) {
        throw InvalidInputException(std::string(who) + ": an anchor target is not finite");
    }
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
    next.L = normalized_laplacian(rest, options.weights);
    const SparseMatrix Lt = next.L.transpose();
    next.Lt_delta = Lt * (next.L * next.rest);
    SparseMatrix A = Lt * next.L;
    const double w2 = options.anchor_weight * options.anchor_weight;
    std::vector<Triplet> diagonal;
    for (const int a : anchors)
        diagonal.emplace_back(a, a, w2);
    // Vertices without faces have no Laplacian row: pin them where they are.
    for (const int v : next.isolated)
        diagonal.emplace_back(v, v, 1.0);
    SparseMatrix D(rest.num_vertices(), rest.num_vertices());
    D.setFromTriplets(diagonal.begin(), diagonal.end());
    next.solver.compute(A + D);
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
    MatrixXd X = data.solver.solve(B);
    if (data.options.restore_anchors) {
        for (size_t i = 0; i < data.anchors.size(); ++i)
            X.row(data.anchors[i]) = T.row(i);
    }
    return X;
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
