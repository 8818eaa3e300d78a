#include "engine/edit/deformers.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "engine/edit/groups.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/factorization.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/operators/laplacian.h"

namespace lapedit {
namespace {

// Every method's solution measured the same way: the relative residual of the Laplacian
// coordinates, ‖L·V′ − δ‖ / ‖δ‖ with δ = L·V of the rest pose (L normalized, the structure's
// weights). One sparse product per solve, on the worker thread. In the rest mesh's frame
// (frame.h), where L·V has no cancellation.
struct ResidualOperator {
    GeometryFrame frame;
    SparseMatrix L;
    MatrixXd delta;
    double delta_norm = 1;
};

std::shared_ptr<const ResidualOperator> make_residual_operator(const Mesh& mesh, Weights weights,
                                                               PolygonOperator polygons) {
    auto op = std::make_shared<ResidualOperator>();
    WeightOptions w;
    w.weights = weights;
    w.polygons = polygons;
    op->frame = frame_of(mesh);
    op->L = normalized_laplacian(mesh, w);
    op->delta = op->frame.identity() ? MatrixXd(op->L * mesh.positions())
                                     : MatrixXd(op->L * op->frame.to_local(mesh.positions()));
    op->delta_norm = std::max(op->delta.norm(), std::numeric_limits<double>::min());
    return op;
}

struct WithResidual : PreparedSolver {
    std::unique_ptr<PreparedSolver> inner;
    std::shared_ptr<const ResidualOperator> op;  // shared by the structures of one rest shape
    double residual = std::numeric_limits<double>::quiet_NaN();
    void measure(const MatrixXd& x) {
        const ResidualOperator& r = *op;
        residual = r.frame.identity() ? (r.L * x - r.delta).norm() / r.delta_norm
                                      : (r.L * r.frame.to_local(x) - r.delta).norm() / r.delta_norm;
    }
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial, const SolveValues& v) override {
        MatrixXd x = inner->solve(T, initial, v);
        measure(x);
        return x;
    }
    // A preview's residual is not shown (the Editor keeps the commits'): no product per frame.
    MatrixXd solve_preview(const MatrixXd& T, const SolveValues& v) override {
        residual = std::numeric_limits<double>::quiet_NaN();
        return inner->solve_preview(T, v);
    }
    std::vector<double> last_energies() const override { return inner->last_energies(); }
    double last_residual() const override { return residual; }
    SolvePath last_path() const override { return inner->last_path(); }
    int changed_anchors() const override { return inner->changed_anchors(); }
    bool adopt(const StructureKey& key) override { return inner->adopt(key); }
    std::int64_t bytes() const override {
        return inner->bytes() + static_cast<std::int64_t>(op->L.nonZeros()) * 12 +
               static_cast<std::int64_t>(op->delta.size()) * 8;
    }
};

class DeformerFactory : public SolverFactory {
public:
    DeformerFactory(std::shared_ptr<const Mesh> rest, std::shared_ptr<const RestPoses> poses)
        : rest_(std::move(rest)), poses_(std::move(poses)) {}

    std::unique_ptr<PreparedSolver> prepare(const StructureKey& key,
                                            const std::atomic<bool>& cancelled) override {
        if (cancelled)
            return nullptr;
        std::optional<Mesh> posed;
        const Mesh& rest = rest_of(key, posed);
        std::unique_ptr<PreparedSolver> solver;
        {
            // Least squares' pattern is the same for every anchor set: its analysis serves
            // every later structure of the mesh. The other methods' patterns change with the
            // anchors.
            std::optional<KeepAnalysesScope> keep;
            if (key.method == EditingMethod::LeastSquares)
                keep.emplace();
            solver = prepare_editing(rest, key);
        }
        if (!solver)
            return solver;
        auto s = std::make_unique<WithResidual>();
        s->op = residual_operator(rest, key);
        s->inner = std::move(solver);
        return s;
    }

    // The preparation itself, stopped once its system's analysis is kept: the same matrix,
    // so the same pattern, as the preparations to come. Then the residual's operator, which
    // every structure of this rest shape and weights shares.
    void analyse(const StructureKey& key, const std::atomic<bool>& cancelled) override {
        {
            AnalysisOnlyScope only;
            try {
                prepare(key, cancelled);
            } catch (const AnalysisKept&) {
            }
        }
        if (cancelled)
            return;
        std::optional<Mesh> posed;
        residual_operator(rest_of(key, posed), key);
    }

    int residual_operator_builds() const { return builds_; }

private:
    // The rest mesh of `key`: the mesh itself, or a shape applied as the rest pose (the same
    // topology with those positions), made in `posed`.
    const Mesh& rest_of(const StructureKey& key, std::optional<Mesh>& posed) const {
        if (key.rest.empty())
            return *rest_;
        const auto positions = poses_ ? poses_->find(key.rest) : nullptr;
        if (!positions)
            throw SolverException("DeformerFactory: unknown rest pose " + key.rest);
        posed.emplace(*rest_);
        posed->set_positions(*positions);
        return *posed;
    }

    // The residual's operator of `key`'s rest shape and weights, built once: the analysis at
    // open, the worker and the background factorization may ask at the same time.
    std::shared_ptr<const ResidualOperator> residual_operator(const Mesh& rest,
                                                              const StructureKey& key) {
        const auto find = [&]() -> std::shared_ptr<const ResidualOperator> {
            for (const Kept& e : kept_) {
                if (e.rest == key.rest && e.weights == key.weights && e.polygons == key.polygons)
                    return e.op;
            }
            return nullptr;
        };
        {
            std::lock_guard lock(mutex_);
            if (auto op = find())
                return op;
        }
        auto op = make_residual_operator(rest, key.weights, key.polygons);
        ++builds_;
        std::lock_guard lock(mutex_);
        if (auto other = find())
            return other;  // made meanwhile on another thread: the same values
        kept_.insert(kept_.begin(), Kept{key.rest, key.weights, key.polygons, op});
        if (kept_.size() > kKeptOperators)
            kept_.pop_back();
        return op;
    }

    // A few rest shapes' operators (the latest first): a rest pose applied and undone comes
    // back to the first.
    static constexpr size_t kKeptOperators = 2;
    struct Kept {
        std::string rest;
        Weights weights;
        PolygonOperator polygons;
        std::shared_ptr<const ResidualOperator> op;
    };

    std::shared_ptr<const Mesh> rest_;
    std::shared_ptr<const RestPoses> poses_;
    std::mutex mutex_;
    std::vector<Kept> kept_;
    std::atomic<int> builds_{0};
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

StructureKey structure_key(const Document& doc) {
    std::vector<int> ids, blocks;
    // Groups are expanded into their vertices after the single anchors (constraint_anchors).
    // The basis blocks: a fixed anchor or group folds into the offset; a handle is a column
    // of its own; a handle group moves by one affine map, 4 columns (a group of at most 4
    // vertices takes no more as single handles, whose frame needs no fit).
    int next_block = 0;
    for (const Anchor& a : doc.anchors) {
        ids.push_back(a.vertex);
        blocks.push_back(a.kind == AnchorKind::Fixed ? -1 : next_block++);
    }
    for (const Group& g : doc.groups) {
        ids.insert(ids.end(), g.vertices.begin(), g.vertices.end());
        const bool region = g.kind == AnchorKind::Handle && g.vertices.size() > 4;
        for (size_t j = 0; j < g.vertices.size(); ++j)
            blocks.push_back(g.kind == AnchorKind::Fixed ? -1 : region ? next_block : next_block++);
        next_block += region ? 1 : 0;
    }
    StructureKey key = make_structure_key(doc.deform, std::move(ids), doc.roi, std::move(blocks));
    key.rest = doc.rest_id;
    return key;
}

AnchorsOutsideRoi anchors_outside_roi(const Document& doc) {
    std::vector<int> ids;
    for (const Anchor& a : doc.anchors)
        ids.push_back(a.vertex);
    for (const Group& g : doc.groups)
        ids.insert(ids.end(), g.vertices.begin(), g.vertices.end());
    return anchors_outside_roi(ids, doc.roi);
}

MatrixXd anchor_targets(const Document& doc, const MatrixXd& rest) {
    const std::vector<Anchor> all = constraint_anchors(doc, rest);
    MatrixXd T(all.size(), 3);
    for (size_t i = 0; i < all.size(); ++i)
        T.row(i) = all[i].target.transpose();
    return T;
}

int residual_operator_builds(const SolverFactory& factory) {
    const auto* f = dynamic_cast<const DeformerFactory*>(&factory);
    return f ? f->residual_operator_builds() : -1;
}

std::unique_ptr<SolverFactory> make_deformer_factory(std::shared_ptr<const Mesh> rest,
                                                     std::shared_ptr<const RestPoses> poses) {
    return std::make_unique<DeformerFactory>(std::move(rest), std::move(poses));
}

}  // namespace lapedit
