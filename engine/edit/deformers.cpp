#include "engine/edit/deformers.h"

#include <algorithm>
#include <limits>

#include "engine/geometry/laplacian.h"

namespace lapedit {
namespace {

// Every method's solution measured the same way: the relative residual of the Laplacian
// coordinates, ‖L·V′ − δ‖ / ‖δ‖ with δ = L·V of the rest pose (L normalized, the structure's
// weights). One sparse product per solve, on the worker thread.
struct WithResidual : PreparedSolver {
    std::unique_ptr<PreparedSolver> inner;
    SparseMatrix L;
    MatrixXd delta;
    double delta_norm = 1;
    double residual = std::numeric_limits<double>::quiet_NaN();
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial, const SolveValues& v) override {
        MatrixXd x = inner->solve(T, initial, v);
        residual = (L * x - delta).norm() / delta_norm;
        return x;
    }
    std::vector<double> last_energies() const override { return inner->last_energies(); }
    double last_residual() const override { return residual; }
};

std::unique_ptr<PreparedSolver> with_residual(std::unique_ptr<PreparedSolver> solver,
                                              const Mesh& mesh, Weights weights) {
    if (!solver)
        return solver;
    auto s = std::make_unique<WithResidual>();
    WeightOptions w;
    w.weights = weights;
    s->L = normalized_laplacian(mesh, w);
    s->delta = s->L * mesh.positions();
    s->delta_norm = std::max(s->delta.norm(), std::numeric_limits<double>::min());
    s->inner = std::move(solver);
    return s;
}

class DeformerFactory : public SolverFactory {
public:
    explicit DeformerFactory(std::shared_ptr<const Mesh> rest) : rest_(std::move(rest)) {}

    std::unique_ptr<PreparedSolver> prepare(const StructureKey& key,
                                            const std::atomic<bool>& cancelled) override {
        if (cancelled)
            return nullptr;
        return with_residual(prepare_editing(*rest_, key), *rest_, key.weights);
    }

private:
    std::shared_ptr<const Mesh> rest_;
};

}  // namespace

StructureKey structure_key(const Document& doc) {
    std::vector<int> ids;
    for (const Anchor& a : doc.anchors)
        ids.push_back(a.vertex);
    return make_structure_key(doc.deform, std::move(ids), doc.roi);
}

MatrixXd anchor_targets(const Document& doc) {
    MatrixXd T(doc.anchors.size(), 3);
    for (size_t i = 0; i < doc.anchors.size(); ++i)
        T.row(i) = doc.anchors[i].target.transpose();
    return T;
}

std::unique_ptr<SolverFactory> make_deformer_factory(std::shared_ptr<const Mesh> rest) {
    return std::make_unique<DeformerFactory>(std::move(rest));
}

}  // namespace lapedit
