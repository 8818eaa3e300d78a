#include "engine/edit/editing_methods.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "engine/edit/basis_frames.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"
#include "engine/geometry/deform/bilaplacian_editing.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/deform/roi_editing.h"
#include "engine/geometry/mesh/checks.h"
#include "engine/geometry/mesh/frame.h"

namespace lapedit {
namespace {

// ---- the methods' adapters: a PreparedSolver over each algorithm's precompute/solve ----------

// The linear methods answer every solve from their handle basis (engine/edit/basis_frames.h):
// the key's anchor_blocks say which anchors a drag moves (a handle: 1 column, a handle group: 4)
// and which are fixed (in the offset), so a frame is X_0 + G·C, no triangular sweep; over the
// basis's byte cap they solve by the sweep. `anchor_rest` (#a by 3) is kept so that adopt()
// can rebuild the basis for other blocks over the same factorization.
template <class Data>
void build_frames(BasisFrames& frames, const Data& data, const MatrixXd& anchor_rest,
                  const std::vector<int>& anchor_blocks) {
    HandleBasis basis;
    const bool fits =
        handle_basis_precompute(data, basis_blocks(anchor_blocks, anchor_rest), basis);
    frames.basis = std::move(basis);
    frames.have_basis = fits;
    frames.forget();
}

std::int64_t sparse_bytes(const SparseMatrix& A) {
    return static_cast<std::int64_t>(A.nonZeros()) * 12 + (A.cols() + 1) * 4;
}

// The factor, the kept Q and the correction of a min_quad_with_fixed system.
std::int64_t system_bytes(const MinQuadWithFixedData& system) {
    return system.solver.memory_bytes() + sparse_bytes(system.Q) +
           system_correction_bytes(system.correction);
}

MatrixXd rest_rows(const Mesh& mesh, const std::vector<int>& ids) {
    MatrixXd R(ids.size(), 3);
    for (size_t i = 0; i < ids.size(); ++i)
        R.row(i) = mesh.positions().row(ids[i]);
    return R;
}

// Whether a PreparedSolver can serve a key with other anchors through its factorization:
// `change` turns the method's data into that of the new anchors (a low-rank correction, no
// factorization; false when the method needs a precompute). Any failure of a change leaves the
// data as it was and falls back to a precompute, which reports bad anchors in its own words.
template <class Data>
using ChangeAnchors = bool (*)(const Mesh&, Data&, const std::vector<int>&, int);

template <class Data>
using UpdateBasis = bool (*)(const Data&, const std::vector<int>&, const std::vector<BasisBlock>&,
                             HandleBasis&);

template <class Data>
bool try_change(ChangeAnchors<Data> change, const Mesh& mesh, Data& data,
                const std::vector<int>& anchors) {
    if (!change)
        return false;
    try {
        return change(mesh, data, anchors, kMaxChangedAnchors);
    } catch (const std::exception&) {
        return false;
    }
}

// What the linear solvers share: the frames, the anchors' rest rows, and adopt().
template <class Data>
struct LinearSolver : PreparedSolver {
    Data data;
    BasisFrames frames;
    Mesh mesh;  // the rest mesh, for a change of the anchors
    std::vector<int> anchors;
    MatrixXd anchor_rest;
    ChangeAnchors<Data> change = nullptr;
    UpdateBasis<Data> update = nullptr;  // the basis corrected after a change, no solve
    explicit LinearSolver(const Mesh& rest) : mesh(rest) {}
    MatrixXd solve(const MatrixXd& T, const MatrixXd*, const SolveValues&) override {
        return frames.frame(T);
    }
    // A drag moves few anchors: the last frame plus their columns; the commit is solve()'s
    // full product.
    MatrixXd solve_preview(const MatrixXd& T, const SolveValues&) override {
        return frames.preview(T);
    }
    SolvePath last_path() const override { return frames.last_path; }
    int changed_anchors() const override {
        if (!change)
            return -1;
        if constexpr (requires { data.correction; })
            return data.correction.size();
        else
            return data.system.correction.size();
    }
    bool adopt(const StructureKey& key) override {
        if (key.anchors != anchors) {
            if (!try_change(change, mesh, data, key.anchors))
                return false;
            const std::vector<int> old = std::exchange(anchors, key.anchors);
            anchor_rest = rest_rows(mesh, anchors);
            // The basis columns and offset corrected (dense products), else solved again.
            bool updated = false;
            try {
                updated =
                    update && frames.have_basis &&
                    update(data, old, basis_blocks(key.anchor_blocks, anchor_rest), frames.basis);
            } catch (const std::exception&) {
                updated = false;
            }
            if (updated) {
                frames.forget();
                return true;
            }
        }
        build_frames(frames, data, anchor_rest, key.anchor_blocks);
        return true;
    }
    void init(const StructureKey& key,
              std::function<MatrixXd(const Data&, const MatrixXd&)> method_solve) {
        frames.solve = [this, method_solve](const MatrixXd& T) { return method_solve(data, T); };
        anchors = key.anchors;
        anchor_rest = rest_rows(mesh, key.anchors);
        build_frames(frames, data, anchor_rest, key.anchor_blocks);
    }
};

struct LeastSquaresSolver : LinearSolver<LeastSquaresEditingData> {
    using LinearSolver::LinearSolver;
    std::int64_t bytes() const override {
        return data.solver.memory_bytes() + frames.bytes() + sparse_bytes(data.A) +
               system_correction_bytes(data.correction);
    }
};

// Hard, ROI and bi-Laplacian editing: a min_quad_with_fixed system and the frames.
template <class Data>
struct SystemSolver : LinearSolver<Data> {
    using LinearSolver<Data>::LinearSolver;
    std::int64_t bytes() const override {
        return system_bytes(this->data.system) + this->frames.bytes();
    }
};

// A method's options with the key's weights (the kind and the polygon operator); the rest are
// the method's defaults.
template <class Options>
Options options_of(const StructureKey& k) {
    Options o;
    o.weights.weights = k.weights;
    o.weights.polygons = k.polygons;
    return o;
}

// The linear methods' one skeleton: the solver with its change of anchors and basis update
// (null: none; a change of the anchors prepares anew), the method's precompute, its solve.
template <class Solver>
using DataOf = decltype(Solver::data);

template <class Solver>
std::unique_ptr<PreparedSolver> prepare_linear(
    const Mesh& mesh, const StructureKey& k, const std::function<void(DataOf<Solver>&)>& precompute,
    MatrixXd (*method_solve)(const DataOf<Solver>&, const MatrixXd&),
    ChangeAnchors<DataOf<Solver>> change, UpdateBasis<DataOf<Solver>> update) {
    auto s = std::make_unique<Solver>(mesh);
    s->change = change;
    s->update = update;
    precompute(s->data);
    s->init(k, method_solve);
    return s;
}

std::unique_ptr<PreparedSolver> prepare_least_squares(const Mesh& mesh, const StructureKey& k) {
    auto o = options_of<EditingOptions>(k);
    o.anchor_weight = k.anchor_weight;
    return prepare_linear<LeastSquaresSolver>(
        mesh, k,
        [&](LeastSquaresEditingData& d) {
            least_squares_editing_precompute(mesh, k.anchors, o, d);
        },
        least_squares_editing_solve, least_squares_editing_change_anchors, handle_basis_update);
}

std::unique_ptr<PreparedSolver> prepare_hard(const Mesh& mesh, const StructureKey& k) {
    const auto o = options_of<EditingOptions>(k);
    return prepare_linear<SystemSolver<HardEditingData>>(
        mesh, k, [&](HardEditingData& d) { hard_editing_precompute(mesh, k.anchors, o, d); },
        hard_editing_solve, hard_editing_change_anchors, handle_basis_update);
}

// Every anchor is a handle of the region (prepare_editing refused anchors outside it).
// No change of the anchors: ROI editing prepares anew when they change.
std::unique_ptr<PreparedSolver> prepare_roi(const Mesh& mesh, const StructureKey& k) {
    auto o = options_of<RoiEditingOptions>(k);
    o.handle_mode =
        k.handle_as_boundary ? RoiHandleMode::BoundaryCondition : RoiHandleMode::KeepLaplacianRow;
    o.handle_weight = k.anchor_weight;
    return prepare_linear<SystemSolver<RoiEditingData>>(
        mesh, k, [&](RoiEditingData& d) { roi_editing_precompute(mesh, k.roi, k.anchors, o, d); },
        roi_editing_solve, nullptr, nullptr);
}

std::unique_ptr<PreparedSolver> prepare_bilaplacian(const Mesh& mesh, const StructureKey& k) {
    const auto o = options_of<BilaplacianOptions>(k);
    return prepare_linear<SystemSolver<BilaplacianData>>(
        mesh, k, [&](BilaplacianData& d) { bilaplacian_precompute(mesh, k.anchors, k.roi, o, d); },
        bilaplacian_solve, bilaplacian_change_handles, handle_basis_update);
}

// A drag preview gets about one frame of iterations, from the previous preview (data.guess);
// the commit at the release runs them all from the document's positions and converges.
constexpr double kPreviewBudgetSeconds = 0.030;

struct ArapSolver : PreparedSolver {
    ArapData data;
    Mesh mesh;  // the rest mesh, for a change of the handles
    explicit ArapSolver(const Mesh& rest) : mesh(rest) {}
    // Other handles over the same factorization: the global step solves through a correction;
    // the warm start (the last shape) stays.
    bool adopt(const StructureKey& key) override {
        return key.anchors == data.handles ||
               try_change(arap_change_handles, mesh, data, key.anchors);
    }
    std::vector<double> energies;
    double seconds_per_iteration = 0;  // measured by the last solve (0 = unknown)
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial, const SolveValues& v) override {
        if (initial)
            data.guess = *initial;
        return run(T, v.iterations, v.tolerance, v.progress);
    }
    MatrixXd solve_preview(const MatrixXd& T, const SolveValues& v) override {
        int budget = v.iterations;
        if (seconds_per_iteration > 0) {
            const double fit = kPreviewBudgetSeconds / seconds_per_iteration;
            budget = static_cast<int>(std::clamp(fit, 1.0, double(budget)));
        }
        return run(T, budget, v.tolerance, v.progress);
    }
    MatrixXd run(const MatrixXd& T, int iterations, double tolerance, Progress* progress) {
        ArapResult r = arap_solve(data, T, iterations, tolerance, progress);
        path = SolvePath::Iterations;
        energies = std::move(r.energy);
        if (!r.iteration_seconds.empty()) {
            double total = 0;
            for (const double t : r.iteration_seconds)
                total += t;
            seconds_per_iteration = total / r.iteration_seconds.size();
        }
        return r.positions;
    }
    std::vector<double> last_energies() const override { return energies; }
    SolvePath last_path() const override { return path; }
    int changed_anchors() const override { return data.system.correction.size(); }
    std::int64_t bytes() const override { return system_bytes(data.system); }
    SolvePath path = SolvePath::None;
};

std::unique_ptr<PreparedSolver> prepare_arap(const Mesh& mesh, const StructureKey& k) {
    auto s = std::make_unique<ArapSolver>(mesh);
    // Cotangent weights clamped at 0 (arap.h), the kind from the key.
    const auto o = options_of<ArapOptions>(k);
    arap_precompute(mesh, k.anchors, k.roi, o, s->data);
    return s;
}

// A mesh far from the origin or of extreme scale is deformed in its frame (frame.h): the
// method prepares over the rest mesh in frame coordinates, targets and initial shapes go in by
// (p − c) / s, the positions come back by s·q + c (exact for every vertex the solve leaves at
// its rest position or puts on its target), the ARAP energies by s².
// An anchor the method put exactly on its (local) target gets the world target itself, also when
// the target is too far from the mesh for (t − c) / s to be exact.
struct FramedSolver : PreparedSolver {
    GeometryFrame frame;
    std::unique_ptr<PreparedSolver> inner;
    std::vector<int> anchors;
    MatrixXd back(const MatrixXd& Q, const MatrixXd& T, const MatrixXd& T_local) const {
        MatrixXd X = frame.to_world(Q);
        for (size_t i = 0; i < anchors.size() && i < size_t(T.rows()); ++i) {
            if (Q.row(anchors[i]) == T_local.row(i))
                X.row(anchors[i]) = T.row(i);
        }
        require_finite_result(X, "deformation", "a deformed position");
        return X;
    }
    MatrixXd solve(const MatrixXd& T, const MatrixXd* initial, const SolveValues& v) override {
        const MatrixXd T_local = frame.to_local(T);
        if (!initial)
            return back(inner->solve(T_local, nullptr, v), T, T_local);
        const MatrixXd local = frame.to_local(*initial);
        return back(inner->solve(T_local, &local, v), T, T_local);
    }
    MatrixXd solve_preview(const MatrixXd& T, const SolveValues& v) override {
        const MatrixXd T_local = frame.to_local(T);
        return back(inner->solve_preview(T_local, v), T, T_local);
    }
    std::vector<double> last_energies() const override {
        std::vector<double> e = inner->last_energies();
        for (double& x : e)
            x = frame.to_world_units(x, 2);
        return e;
    }
    double last_residual() const override { return inner->last_residual(); }
    SolvePath last_path() const override { return inner->last_path(); }
    int changed_anchors() const override { return inner->changed_anchors(); }
    std::int64_t bytes() const override { return inner->bytes(); }
    bool adopt(const StructureKey& key) override {
        if (!inner->adopt(key))
            return false;
        anchors = key.anchors;
        return true;
    }
};

// ---- options ----------------------------------------------------------------------------------

bool reads_roi(EditingMethod m) {
    const EditingMethodDef& def = editing_method(m);
    return def.family != DeformationMethod::Laplacian || m == EditingMethod::Roi;
}

}  // namespace

// ---- the table ----------------------------------------------------------------------------------

const std::vector<EditingMethodDef>& editing_methods() {
    static const std::vector<EditingMethodDef> table = {
        {EditingMethod::LeastSquares,
         DeformationMethod::Laplacian,
         "Laplacian editing, soft anchors: min |L V' - delta|^2 + w^2 sum |v'_a - t_a|^2",
         {reads(DeformOptionId::Weights), reads(DeformOptionId::Polygons),
          reads(DeformOptionId::AnchorWeight, 1.0)},
         prepare_least_squares},
        {EditingMethod::Hard,
         DeformationMethod::Laplacian,
         "Laplacian editing, anchors exactly at their targets (-hard)",
         {reads(DeformOptionId::Weights), reads(DeformOptionId::Polygons)},
         prepare_hard},
        {EditingMethod::Roi,
         DeformationMethod::Laplacian,
         "Laplacian editing inside a region of interest, the outside held (-roi)",
         // w = 1000 for the handle rows, as the second write-up.
         {reads(DeformOptionId::Weights), reads(DeformOptionId::Polygons),
          reads(DeformOptionId::AnchorWeight, 1000.0), reads(DeformOptionId::HandleAsBoundary)},
         prepare_roi},
        {EditingMethod::Bilaplacian,
         DeformationMethod::Bilaplacian,
         "bi-Laplacian (thin plate) displacement, C1 at the region's boundary",
         {reads(DeformOptionId::Weights), reads(DeformOptionId::Polygons)},
         prepare_bilaplacian},
        {EditingMethod::Arap,
         DeformationMethod::Arap,
         "as-rigid-as-possible (local/global iterations from the current pose)",
         {reads(DeformOptionId::Weights), reads(DeformOptionId::Polygons),
          reads(DeformOptionId::Iterations), reads(DeformOptionId::Tolerance)},
         prepare_arap},
    };
    return table;
}

MethodOption reads(DeformOptionId id, double method_default) {
    const DeformOption& row = deform_option(id);
    MethodOption o{id, row.name, row.effect == OptionEffect::Structure};
    o.min = row.min;
    o.max = row.max;
    o.above_min = row.above_min;
    o.default_value = method_default;
    if (std::isnan(method_default)) {
        const OptionValue v = row.default_value();
        if (const int* i = std::get_if<int>(&v))
            o.default_value = *i;
        else if (const double* d = std::get_if<double>(&v))
            o.default_value = *d;
    }
    return o;
}

const MethodOption* EditingMethodDef::option(DeformOptionId id) const {
    for (const MethodOption& o : options) {
        if (o.id == id)
            return &o;
    }
    return nullptr;
}

const EditingMethodDef& editing_method(EditingMethod method) {
    for (const EditingMethodDef& def : editing_methods()) {
        if (def.method == method)
            return def;
    }
    throw InvalidInputException("editing_method: no definition for method " +
                                std::to_string(static_cast<int>(method)));
}

const NameTable<EditingMethod>& editing_method_names() {
    static const NameTable<EditingMethod> table = {{EditingMethod::LeastSquares, "least_squares"},
                                                   {EditingMethod::Hard, "hard"},
                                                   {EditingMethod::Roi, "roi"},
                                                   {EditingMethod::Bilaplacian, "bilaplacian"},
                                                   {EditingMethod::Arap, "arap"}};
    return table;
}

const char* to_string(EditingMethod method) {
    return name_in(editing_method_names(), method);
}

const std::vector<MethodFamily>& method_families() {
    static const std::vector<MethodFamily> table = {
        {DeformationMethod::Laplacian, "laplacian", "Laplacian"},
        {DeformationMethod::Bilaplacian, "bilaplacian", "Bi-Laplacian"},
        {DeformationMethod::Arap, "arap", "ARAP"},
    };
    return table;
}

const NameTable<DeformationMethod>& deformation_method_names() {
    static const NameTable<DeformationMethod> table = [] {
        NameTable<DeformationMethod> t;
        for (const MethodFamily& f : method_families())
            t.emplace_back(f.family, f.name);
        return t;
    }();
    return table;
}

const char* to_string(DeformationMethod method) {
    return name_in(deformation_method_names(), method);
}

DeformationMethod parse_deformation_method(const std::string& name) {
    return parse_name(deformation_method_names(), name, __func__, "method");
}

EditingMethod resolve_editing_method(const DeformSettings& s, bool has_roi) {
    // No default: a family without a case is a compiler warning here and an error below,
    // never another method.
    switch (s.method) {
        case DeformationMethod::Laplacian:
            return has_roi  ? EditingMethod::Roi
                   : s.hard ? EditingMethod::Hard
                            : EditingMethod::LeastSquares;
        case DeformationMethod::Bilaplacian:
            return EditingMethod::Bilaplacian;
        case DeformationMethod::Arap:
            return EditingMethod::Arap;
    }
    throw InvalidInputException("resolve_editing_method: no editing method for method " +
                                std::to_string(static_cast<int>(s.method)));
}

// same_factorization() is defined in solve_service.cpp, its one user.

StructureKey make_structure_key(const DeformSettings& s, std::vector<int> anchors,
                                std::vector<int> roi, std::vector<int> anchor_blocks) {
    if (!anchor_blocks.empty() && anchor_blocks.size() != anchors.size()) {
        throw InvalidInputException("make_structure_key: " + std::to_string(anchor_blocks.size()) +
                                    " block ids for " + std::to_string(anchors.size()) +
                                    " anchors");
    }
    std::sort(roi.begin(), roi.end());
    roi.erase(std::unique(roi.begin(), roi.end()), roi.end());
    StructureKey key;
    key.method = resolve_editing_method(s, !roi.empty());
    const EditingMethodDef& def = editing_method(key.method);
    // Only what the method reads: the rest keeps the defaults of StructureOptions.
    for (const MethodOption& o : def.options) {
        const DeformOption& row = deform_option(o.id);
        if (row.to_key)
            row.to_key(s, o.default_value, key);
    }
    key.anchors = std::move(anchors);
    if (reads_roi(key.method))
        key.roi = std::move(roi);
    // The basis blocks, for the methods with a basis; canonical, so equal structures compare
    // equal: ids in order of appearance, and all-single-handles as no list at all.
    if (key.method != EditingMethod::Arap && !anchor_blocks.empty()) {
        std::map<int, int> renumber;
        std::map<int, int> count;
        for (const int b : anchor_blocks) {
            if (b >= 0)
                count[b] += 1;
        }
        bool all_single = true;
        for (int& b : anchor_blocks) {
            if (b < 0) {
                b = -1;
                all_single = false;
                continue;
            }
            all_single = all_single && count[b] == 1;
            b = renumber.emplace(b, static_cast<int>(renumber.size())).first->second;
        }
        if (!all_single)
            key.anchor_blocks = std::move(anchor_blocks);
    }
    return key;
}

double anchor_weight_in_effect(const DeformSettings& s, bool has_roi) {
    const MethodOption* o =
        editing_method(resolve_editing_method(s, has_roi)).option(DeformOptionId::AnchorWeight);
    if (!o)
        o = editing_method(EditingMethod::LeastSquares).option(DeformOptionId::AnchorWeight);
    return s.anchor_weight.value_or(o->default_value);
}

SolveValues make_solve_values(const DeformSettings& s) {
    SolveValues v;
    v.iterations = s.iterations;
    v.tolerance = s.tolerance;
    return v;
}

void check_setting(const char* name, double value, const std::string& who) {
    check_option_range(name, value, who);
}

AnchorsOutsideRoi anchors_outside_roi(const std::vector<int>& anchors,
                                      const std::vector<int>& roi) {
    AnchorsOutsideRoi out;
    out.total = static_cast<int>(anchors.size());
    if (roi.empty())
        return out;
    for (const int v : anchors) {
        if (!std::binary_search(roi.begin(), roi.end(), v)) {
            out.outside += 1;
            out.first = out.first < 0 ? v : out.first;
        }
    }
    return out;
}

std::unique_ptr<PreparedSolver> prepare_editing(const Mesh& rest, const StructureKey& key) {
    const std::string who = std::string("prepare_editing (") + to_string(key.method) + ")";
    check_vertex_ids(rest, key.anchors, who.c_str());
    check_distinct_ids(key.anchors, who.c_str(), "anchored");
    check_vertex_ids(rest, key.roi, who.c_str());
    if (key.anchors.empty())
        throw InvalidInputException(who + ": at least one anchor is needed");
    // The rule for anchors outside the region of interest, the same in `lap`, the editor and
    // replay: an error naming the first of them (not dropped, not held silently).
    if (const AnchorsOutsideRoi out = anchors_outside_roi(key.anchors, key.roi); out.outside > 0) {
        throw InvalidInputException(
            who + ": the anchor on vertex " + std::to_string(out.first) + " is outside the " +
            "region of interest (" + std::to_string(out.outside) + " of " +
            std::to_string(out.total) + " anchors are); every anchor must lie inside it");
    }
    const GeometryFrame frame = frame_of(rest);
    if (frame.identity())
        return editing_method(key.method).prepare(rest, key);
    auto framed = std::make_unique<FramedSolver>();
    framed->frame = frame;
    framed->anchors = key.anchors;
    framed->inner = editing_method(key.method).prepare(frame.local(rest), key);
    return framed;
}

MatrixXd run_editing(const Mesh& rest, const StructureKey& key, const MatrixXd& targets,
                     const SolveValues& values, std::vector<double>* energies) {
    const std::unique_ptr<PreparedSolver> solver = prepare_editing(rest, key);
    const MatrixXd& initial = rest.positions();
    MatrixXd X = solver->solve(targets, &initial, values);
    if (energies)
        *energies = solver->last_energies();
    return X;
}

size_t StructureKeyHash::operator()(const StructureKey& k) const {
    size_t h = std::hash<int>()(static_cast<int>(k.method));
    const auto mix = [&h](size_t v) { h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2); };
    for (const DeformOption& o : deform_options()) {
        if (o.key_hash)
            mix(o.key_hash(k));
    }
    for (const int v : k.anchors)
        mix(std::hash<int>()(v));
    mix(0x51ed);  // separates the anchors from the ROI
    for (const int v : k.roi)
        mix(std::hash<int>()(v));
    mix(std::hash<std::string>()(k.rest));
    mix(0xb10c);
    for (const int b : k.anchor_blocks)
        mix(std::hash<int>()(b));
    return h;
}

}  // namespace lapedit
