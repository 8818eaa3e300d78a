#include "app/lapedit/bench_figures.h"

namespace lapedit {

namespace {

template <class Figures>
const Figures& figures_of(const std::vector<std::pair<EditingMethod, Figures>>& all,
                          EditingMethod method) {
    for (const auto& [m, f] : all) {
        if (m == method)
            return f;
    }
    static const Figures unmeasured;
    return unmeasured;
}

}  // namespace

const LinearFigures& SizeFigures::linear_of(EditingMethod method) const {
    return figures_of(linear, method);
}

const IterativeFigures& SizeFigures::iterative_of(EditingMethod method) const {
    return figures_of(iterative, method);
}

void factor_figures(double total_s, const Factorization& F, const BenchContext& ctx,
                    MethodFigures& r) {
    r.analyze = F.analyze_seconds();
    r.factor = F.factor_seconds();
    r.assemble = total_s - r.analyze - r.factor;
    r.nnz = static_cast<double>(F.factor_nonzeros());
    r.limit = limit_seconds(r.nnz, ctx);
}

std::string method_label(EditingMethod method) {
    // Where the docs' row names differ from the table's names.
    static const std::pair<EditingMethod, const char*> labels[] = {
        {EditingMethod::LeastSquares, "least squares"},
        {EditingMethod::Bilaplacian, "bi-Laplacian"},
        {EditingMethod::Arap, "ARAP"}};
    for (const auto& [m, label] : labels) {
        if (m == method)
            return label;
    }
    return to_string(method);
}

}  // namespace lapedit
