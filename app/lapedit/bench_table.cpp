#include <cmath>
#include <functional>

#include "app/lapedit/bench_methods.h"
#include "app/lapedit/bench_report.h"

namespace lapedit {

namespace {

using Cell = std::function<std::string(const SizeFigures&)>;

// Writes a row: its name, then a cell per size.
class Rows {
public:
    Rows(std::ostream& out, const std::vector<SizeFigures>& sizes) : out_(out), sizes_(sizes) {}
    void operator()(const std::string& name, const Cell& cell) const {
        out_ << "| " << name << " |";
        for (const SizeFigures& s : sizes_)
            out_ << " " << cell(s) << " |";
        out_ << "\n";
    }

private:
    std::ostream& out_;
    const std::vector<SizeFigures>& sizes_;
};

void linear_rows(const Rows& row, EditingMethod method) {
    const std::string n = method_label(method);
    auto of = [method](const SizeFigures& s) -> const LinearFigures& {
        return s.linear_of(method);
    };
    row(n + ": prepare assemble / analyze / factor / basis", [&](const SizeFigures& s) {
        const LinearFigures& f = of(s);
        return ms(f.assemble) + " / " + ms(f.analyze) + " / " + ms(f.factor) + " / " + ms(f.basis);
    });
    row(n + ": add / remove one anchor",
        [&](const SizeFigures& s) { return ms(of(s).add) + " / " + ms(of(s).remove); });
    row(n + ": drag frame basis product / normals / buffer", [&](const SizeFigures& s) {
        const LinearFigures& f = of(s);
        return ms(f.product) + " / " + ms(f.normals) + " / " + ms(f.buffer);
    });
    row(n + ": sweep solve (rhs + solve) of a frame",
        [&](const SizeFigures& s) { return ms(of(s).sweep_frame); });
    row(n + ": nnz(L) / 12-byte limit",
        [&](const SizeFigures& s) { return fixed(of(s).nnz / 1e6, 2) + "M / " + ms(of(s).limit); });
    row(n + ": Eigen SimplicialLLT analyze+factor / stock solve", [&](const SizeFigures& s) {
        return ms(of(s).eigen_factor) + " / " + ms(of(s).eigen_solve);
    });
}

void least_squares_rows(const Rows& row) {
    const std::pair<const char*, LayoutFigures CholmodFigures::*> layouts[] = {
        {"supernodal", &CholmodFigures::supernodal}, {"simplicial", &CholmodFigures::simplicial}};
    for (const auto& [name, member] : layouts) {
        row(std::string("LS matrix, CHOLMOD ") + name +
                ": analyze / factor / sweep solve / cholmod_solve2 (3 columns)",
            [&](const SizeFigures& s) {
                const LayoutFigures& f = s.cholmod.*member;
                return ms(f.analyze) + " / " + ms(f.factor) + " / " + ms(f.sweep) + " / " +
                       ms(f.backend_solve);
            });
    }
    row("LS matrix: CHOLMOD's automatic choice", [](const SizeFigures& s) {
        return std::string(s.cholmod.auto_supernodal ? "supernodal" : "simplicial");
    });
    row("LS region drag: vertices / 4-column basis / frame (per-vertex G would be)",
        [](const SizeFigures& s) {
            return std::to_string(s.region.vertices) + " / " + ms(s.region.basis) + " / " +
                   ms(s.region.frame) + " (" + fixed(s.region.per_vertex_bytes / 1e9, 2) + " GB)";
        });
}

void iterative_rows(const Rows& row, const EditingMethodDef& def) {
    const std::string n = method_label(def.method);
    const int iterations = frame_iterations(def);
    auto of = [m = def.method](const SizeFigures& s) -> const IterativeFigures& {
        return s.iterative_of(m);
    };
    row(n + ": prepare assemble / analyze / factor", [&](const SizeFigures& s) {
        return ms(of(s).assemble) + " / " + ms(of(s).analyze) + " / " + ms(of(s).factor);
    });
    row(n + ": add / remove one anchor",
        [&](const SizeFigures& s) { return ms(of(s).add) + " / " + ms(of(s).remove); });
    row(n + ": local / global step (normals)", [&](const SizeFigures& s) {
        return ms(of(s).local) + " / " + ms(of(s).global) + " (" + ms(of(s).normals) + ")";
    });
    row(n + ": drag frame, " + to_string(def.method) + "_solve of " + std::to_string(iterations) +
            (iterations == 1 ? " iteration" : " iterations"),
        [&](const SizeFigures& s) { return ms(of(s).frame); });
    row(n + ": global sweep / 12-byte limit (nnz(L))", [&](const SizeFigures& s) {
        return ms(of(s).sweep) + " / " + ms(of(s).limit) + " (" + fixed(of(s).nnz / 1e6, 2) + "M)";
    });
}

void session_rows(const Rows& row) {
    row("vertex normals: incidence (once) / serial pass / gather 1 thread / 2 threads",
        [](const SizeFigures& s) {
            const NormalsFigures& n = s.normals;
            return ms(n.precompute) + " / " + ms(n.serial) + " / " + ms(n.gather1) + " / " +
                   ms(n.gather2);
        });
    row("UI frame: idle / while preparing (frames; preparation s)", [](const SizeFigures& s) {
        if (!s.ui_measured)
            return std::string("–");
        return fixed(s.ui.idle_ms, 1) + " / " + fixed(s.ui.preparing_ms, 1) + " (" +
               std::to_string(s.ui.idle_frames) + " / " + std::to_string(s.ui.preparing_frames) +
               "; " + fixed(s.ui.prepare_s, 1) + ")";
    });
    row("peak memory of the session (GB)",
        [](const SizeFigures& s) { return fixed(s.session_peak_gb, 2); });
}

void method_rows(const Rows& row) {
    for (const EditingMethodDef* def : benchmarked_methods()) {
        if (!is_iterative(*def))
            linear_rows(row, def->method);
    }
    least_squares_rows(row);
    for (const EditingMethodDef* def : benchmarked_methods()) {
        if (is_iterative(*def))
            iterative_rows(row, *def);
    }
    row("CGAL ORIGINAL_ARAP: preprocess / deform(1) / assembly (weights + matrix)",
        [](const SizeFigures& s) {
            const IterativeFigures& f = s.iterative_of(EditingMethod::Arap);
            return ms(f.cgal_preprocess) + " / " + ms(f.cgal_deform) + " / " + ms(f.cgal_assembly);
        });
}

void target_rows(std::ostream& out, const std::vector<SizeFigures>& sizes,
                 const BenchContext& ctx) {
    out << "\n| target | size | value | target | met |\n|---|---|---|---|---|\n";
    for (const SizeFigures& s : sizes) {
        for (const Target& t : targets_of(s, ctx)) {
            const bool met = std::isfinite(t.value) && t.value <= t.target;
            out << "| " << t.name << " | " << t.size << " | " << fixed(t.value, 3) << " | ≤ "
                << fixed(t.target, 2) << (t.unit == "GB" ? " GB" : "×") << " | "
                << (met ? "yes" : "no") << " |\n";
        }
    }
    for (const SizeFigures& s : sizes) {
        for (const std::string& why : s.skipped)
            out << "\nnot measured at " << s.label << ": " << why << "\n";
    }
}

}  // namespace

void print_table(std::ostream& out, const std::vector<SizeFigures>& sizes,
                 const BenchContext& ctx) {
    out << "read bandwidth (2 threads, 512 MB): " << fixed(ctx.bandwidth_gbs, 1) << " GB/s; "
        << ctx.frames << " drag frames per method; times in ms\n\n| figure |";
    for (const SizeFigures& s : sizes)
        out << " " << s.label << " (" << s.vertices << ") |";
    out << "\n|---|";
    for (size_t i = 0; i < sizes.size(); ++i)
        out << "---|";
    out << "\n";
    const Rows row(out, sizes);
    method_rows(row);
    print_editor_path_rows(out, sizes, ctx);
    session_rows(row);
    target_rows(out, sizes, ctx);
}

}  // namespace lapedit
