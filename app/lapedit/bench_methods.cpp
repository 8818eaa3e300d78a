#include "app/lapedit/bench_methods.h"

#include <algorithm>
#include <memory>

#include "app/lapedit/bench_arap.h"
#include "app/lapedit/bench_linear.h"
#include "app/lapedit/bench_timing.h"

namespace lapedit {

namespace {

// The key of the bench's controls for `def`: its anchors, every option at the method's default.
StructureKey bench_key(const EditingMethodDef& def, std::vector<int> anchors) {
    StructureKey key;
    key.method = def.method;
    if (const MethodOption* w = def.option(DeformOptionId::AnchorWeight))
        key.anchor_weight = w->default_value;
    key.anchors = std::move(anchors);
    return key;
}

// What the method table alone shows of a method: its full prepare of the 26 and of the 27
// anchors, the drag frames of its solve (with the normals and the buffer) and one anchor added
// and removed by adopt() (a full prepare where it cannot).
struct TableFigures {
    double prepare = kNotMeasured, prepare_added = kNotMeasured;
    double frame = kNotMeasured, normals = kNotMeasured, buffer = kNotMeasured;
    double add = kNotMeasured, remove = kNotMeasured;
};

double adopt_time(std::unique_ptr<PreparedSolver>& solver, const Mesh& mesh,
                  const StructureKey& key) {
    return time_once([&] {
        if (!solver->adopt(key))
            solver = prepare_editing(mesh, key);
    });
}

TableFigures measure_through_table(const EditingMethodDef& def, const Mesh& mesh, const Controls& c,
                                   VertexNormalsData& nd, const BenchContext& ctx) {
    TableFigures r;
    const StructureKey key = bench_key(def, c.anchors());
    std::vector<int> added = key.anchors;
    added.push_back(c.extra);
    const StructureKey added_key = bench_key(def, added);
    std::unique_ptr<PreparedSolver> solver;
    r.prepare_added = time_once([&] { solver = prepare_editing(mesh, added_key); });
    r.prepare = time_once([&] { solver = prepare_editing(mesh, key); });
    SolveValues values;
    values.iterations = frame_iterations(def);
    std::vector<double> frame, normals, buffer;
    MatrixXd X, N;
    std::vector<float> floats;
    for (int f = 0; f < ctx.frames; ++f) {
        const MatrixXd T = frame_targets(mesh, c, key.anchors, f, ctx.frames);
        frame.push_back(time_once([&] { X = solver->solve(T, nullptr, values); }));
        normals.push_back(normals_time(nd, X, N));
        buffer.push_back(buffer_time(X, N, floats));
    }
    r.frame = median(frame);
    r.normals = median(normals);
    r.buffer = median(buffer);
    r.add = adopt_time(solver, mesh, added_key);
    r.remove = adopt_time(solver, mesh, key);
    return r;
}

// The figures the table path measures that every method has.
void table_figures(const TableFigures& t, MethodFigures& r) {
    r.remove_full = t.prepare;
    r.add_full = t.prepare_added;
    r.normals = t.normals;
    r.add = t.add;
    r.remove = t.remove;
}

}  // namespace

std::vector<const EditingMethodDef*> benchmarked_methods() {
    // The methods the settings select without a region of interest, hard or soft.
    std::vector<EditingMethod> selected;
    for (const MethodFamily& family : method_families()) {
        for (const bool hard : {false, true}) {
            DeformSettings settings;
            settings.method = family.family;
            settings.hard = hard;
            selected.push_back(resolve_editing_method(settings, false));
        }
    }
    std::vector<const EditingMethodDef*> methods;
    for (const EditingMethodDef& def : editing_methods()) {
        if (std::find(selected.begin(), selected.end(), def.method) != selected.end())
            methods.push_back(&def);
    }
    return methods;
}

int frame_iterations(const EditingMethodDef& def) {
    const MethodOption* o = def.option(DeformOptionId::Iterations);
    return o ? static_cast<int>(o->min) : SolveValues{}.iterations;
}

bool is_iterative(const EditingMethodDef& def) {
    return def.option(DeformOptionId::Iterations) != nullptr;
}

LinearFigures measure_linear_method(const EditingMethodDef& def, const Mesh& mesh,
                                    const Controls& c, VertexNormalsData& nd,
                                    const BenchContext& ctx) {
    if (std::optional<LinearMethod> m = linear_algorithm(def.method, mesh))
        return measure_linear(mesh, c, *m, nd, ctx);
    const TableFigures t = measure_through_table(def, mesh, c, nd, ctx);
    LinearFigures r;
    table_figures(t, r);
    r.product = t.frame;
    r.buffer = t.buffer;
    return r;
}

IterativeFigures measure_iterative_method(const EditingMethodDef& def, const Mesh& mesh,
                                          const Controls& c, VertexNormalsData& nd,
                                          const BenchContext& ctx) {
    if (def.method == EditingMethod::Arap)
        return measure_arap(mesh, c, frame_iterations(def), nd, ctx);
    const TableFigures t = measure_through_table(def, mesh, c, nd, ctx);
    IterativeFigures r;
    table_figures(t, r);
    r.frame = t.frame;
    return r;
}

}  // namespace lapedit
