#include "engine/edit/deformers.h"

#include <nlohmann/json.hpp>

#include "engine/geometry/arap.h"
#include "engine/geometry/bilaplacian_editing.h"
#include "engine/geometry/exceptions.h"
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

struct ArapSolver : PreparedSolver {
    ArapData data;
    std::vector<double> energies;
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial) override {
        if (initial)
            data.guess = *initial;
        ArapResult r = arap_solve(data, T);
        energies = r.energy;
        return r.positions;
    }
    std::vector<double> last_energies() const override { return energies; }
};

class DeformerFactory : public SolverFactory {
public:
    explicit DeformerFactory(std::shared_ptr<const Mesh> rest) : rest_(std::move(rest)) {}

    std::unique_ptr<PreparedSolver> prepare(const std::string& key,
                                            const std::atomic<bool>& cancelled) override {
        const json k = json::parse(key);
        const std::vector<int> ids = k["anchors"].get<std::vector<int>>();
        const std::vector<int> roi = k["roi"].get<std::vector<int>>();
        const Weights weights = k["weights"] == "uniform" ? Weights::Uniform : Weights::Cotangent;
        const DeformationMethod method = parse_deformation_method(k["method"]);
        if (cancelled)
            return nullptr;
        const Mesh& mesh = *rest_;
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

private:
    std::shared_ptr<const Mesh> rest_;
};

}  // namespace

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
    return k.dump();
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
