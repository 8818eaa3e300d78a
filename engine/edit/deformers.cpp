#include "engine/edit/deformers.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "engine/geometry/arap.h"
#include "engine/geometry/bilaplacian_editing.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/laplacian.h"
#include "engine/geometry/laplacian_editing.h"
#include "engine/geometry/roi_editing.h"

namespace lapedit {
namespace {

using nlohmann::json;

struct LeastSquaresSolver : PreparedSolver {
    LeastSquaresEditingData data;
    MatrixXd solve(const MatrixXd& T, const MatrixXd*) override {
        return least_squares_editing_solve(data, T);
    }
};

struct HardSolver : PreparedSolver {
    HardEditingData data;
    MatrixXd solve(const MatrixXd& T, const MatrixXd*) override {
        return hard_editing_solve(data, T);
    }
};

// ROI methods take the anchors inside the ROI as handles; the others are outside and fixed.
struct RoiSolver : PreparedSolver {
    RoiEditingData data;
    std::vector<int> rows;  // which anchor rows are handles
    MatrixXd solve(const MatrixXd& T, const MatrixXd*) override {
        MatrixXd H(rows.size(), 3);
        for (size_t i = 0; i < rows.size(); ++i)
            H.row(i) = T.row(rows[i]);
        return roi_editing_solve(data, H);
    }
};

struct BilaplacianSolver : PreparedSolver {
    BilaplacianData data;
    MatrixXd solve(const MatrixXd& T, const MatrixXd*) override {
        return bilaplacian_solve(data, T);
    }
};

// A drag preview gets about one frame of iterations, from the previous preview (data.guess);
// the commit at the release runs them all from the document's positions and converges.
constexpr double kPreviewBudgetSeconds = 0.030;

struct ArapSolver : PreparedSolver {
    ArapData data;
    std::vector<double> energies;
    double seconds_per_iteration = 0;  // measured by the last solve (0 = unknown)
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial) override {
        if (initial)
            data.guess = *initial;
        return run(T, data.options.iterations);
    }
    MatrixXd solve_preview(const MatrixXd& T) override {
        int budget = data.options.iterations;
        if (seconds_per_iteration > 0) {
            const double fit = kPreviewBudgetSeconds / seconds_per_iteration;
            budget = static_cast<int>(std::clamp(fit, 1.0, double(budget)));
        }
        return run(T, budget);
    }
    MatrixXd run(const MatrixXd& T, int iterations) {
        ArapResult r = arap_solve(data, T, iterations);
        energies = r.energy;
        if (!r.iteration_seconds.empty()) {
            double total = 0;
            for (const double t : r.iteration_seconds)
                total += t;
            seconds_per_iteration = total / r.iteration_seconds.size();
        }
        return r.positions;
    }
    std::vector<double> last_energies() const override { return energies; }
};

// Every method's solution measured the same way: the relative residual of the Laplacian
// coordinates, ‖L·V′ − δ‖ / ‖δ‖ with δ = L·V of the rest pose (L normalized, the structure's
// weights). One sparse product per solve, on the worker thread.
struct WithResidual : PreparedSolver {
    std::unique_ptr<PreparedSolver> inner;
    SparseMatrix L;
    MatrixXd delta;
    double delta_norm = 1;
    double residual = std::numeric_limits<double>::quiet_NaN();
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial) override {
        MatrixXd x = inner->solve(T, initial);
        residual = (L * x - delta).norm() / delta_norm;
        return x;
    }
    MatrixXd solve_preview(const MatrixXd& T) override {
        MatrixXd x = inner->solve_preview(T);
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
    DeformerFactory(std::shared_ptr<const Mesh> rest, std::shared_ptr<const RestPoses> poses)
        : rest_(std::move(rest)), poses_(std::move(poses)) {}

    std::unique_ptr<PreparedSolver> prepare(const std::string& key,
                                            const std::atomic<bool>& cancelled) override {
        const json k = json::parse(key);
        const Weights weights = k["weights"] == "uniform" ? Weights::Uniform : Weights::Cotangent;
        // A shape applied as the rest pose: the same topology with those positions.
        Mesh rest = *rest_;
        if (k.contains("rest")) {
            const auto positions = poses_ ? poses_->find(k["rest"].get<std::string>()) : nullptr;
            if (!positions)
                throw SolverException("DeformerFactory: unknown rest pose " + k["rest"].dump());
            rest.set_positions(*positions);
        }
        return with_residual(prepare_method(k, rest, cancelled), rest, weights);
    }

private:
    std::unique_ptr<PreparedSolver> prepare_method(const json& k, const Mesh& mesh,
                                                   const std::atomic<bool>& cancelled) {
        const std::vector<int> ids = k["anchors"].get<std::vector<int>>();
        const std::vector<int> roi = k["roi"].get<std::vector<int>>();
        const Weights weights = k["weights"] == "uniform" ? Weights::Uniform : Weights::Cotangent;
        const DeformationMethod method = parse_deformation_method(k["method"]);
        if (cancelled)
            return nullptr;
        if (method == DeformationMethod::Arap) {
            auto s = std::make_unique<ArapSolver>();
            ArapOptions o;
            o.weights.weights = weights;
            o.iterations = k["iterations"];
            arap_precompute(mesh, ids, roi, o, s->data);
            return s;
        }
        if (method == DeformationMethod::Bilaplacian) {
            auto s = std::make_unique<BilaplacianSolver>();
            BilaplacianOptions o;
            o.weights.weights = weights;
            bilaplacian_precompute(mesh, ids, roi, o, s->data);
            return s;
        }
        if (!roi.empty()) {
            auto s = std::make_unique<RoiSolver>();
            RoiEditingOptions o;
            o.weights.weights = weights;
            o.handle_mode = k["handle_as_boundary"] ? RoiHandleMode::BoundaryCondition
                                                    : RoiHandleMode::KeepLaplacianRow;
            std::vector<int> handles;
            for (size_t i = 0; i < ids.size(); ++i) {
                if (std::binary_search(roi.begin(), roi.end(), ids[i])) {
                    s->rows.push_back(static_cast<int>(i));
                    handles.push_back(ids[i]);
                }
            }
            if (handles.empty()) {
                throw InvalidInputException("ROI editing: no anchor lies inside the region");
            }
            roi_editing_precompute(mesh, roi, handles, o, s->data);
            return s;
        }
        EditingOptions o;
        o.weights.weights = weights;
        o.anchor_weight = k["anchor_weight"];
        if (k["hard"]) {
            auto s = std::make_unique<HardSolver>();
            hard_editing_precompute(mesh, ids, o, s->data);
            return s;
        }
        auto s = std::make_unique<LeastSquaresSolver>();
        least_squares_editing_precompute(mesh, ids, o, s->data);
        return s;
    }

    std::shared_ptr<const Mesh> rest_;
    std::shared_ptr<const RestPoses> poses_;
};

}  // namespace

void RestPoses::add(const std::string& id, std::shared_ptr<const MatrixXd> positions) {
    std::lock_guard lock(mutex_);
    poses_.emplace(id, std::move(positions));
}

std::shared_ptr<const MatrixXd> RestPoses::find(const std::string& id) const {
    std::lock_guard lock(mutex_);
    const auto it = poses_.find(id);
    return it == poses_.end() ? nullptr : it->second;
}

std::string rest_pose_id(const MatrixXd& positions) {
    // FNV-1a over the bytes: equal shapes share an id (and a factorization), a different
    // shape gets another one.
    uint64_t h = 1469598103934665603ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(positions.data());
    const size_t n = sizeof(double) * static_cast<size_t>(positions.size());
    for (size_t i = 0; i < n; ++i) {
        h ^= bytes[i];
        h *= 1099511628211ull;
    }
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
    return text;
}

std::string structure_key(const Document& doc) {
    std::vector<int> ids;
    std::vector<std::string> kinds;
    for (const Anchor& a : doc.anchors) {
        ids.push_back(a.vertex);
        kinds.push_back(a.kind == AnchorKind::Fixed ? "fixed" : "handle");
    }
    const DeformSettings& d = doc.deform;
    json k = {{"method", to_string(d.method)},
              {"weights", d.weights == Weights::Uniform ? "uniform" : "cotangent"},
              {"anchor_weight", d.anchor_weight},
              {"hard", d.hard},
              {"handle_as_boundary", d.handle_as_boundary},
              {"iterations", d.iterations},
              {"anchors", ids},
              {"kinds", kinds},
              {"roi", doc.roi}};
    if (!doc.rest_id.empty())
        k["rest"] = doc.rest_id;
    return k.dump();
}

MatrixXd anchor_targets(const Document& doc) {
    MatrixXd T(doc.anchors.size(), 3);
    for (size_t i = 0; i < doc.anchors.size(); ++i)
        T.row(i) = doc.anchors[i].target.transpose();
    return T;
}

std::unique_ptr<SolverFactory> make_deformer_factory(std::shared_ptr<const Mesh> rest,
                                                     std::shared_ptr<const RestPoses> poses) {
    return std::make_unique<DeformerFactory>(std::move(rest), std::move(poses));
}

}  // namespace lapedit
