#include <cmath>
#include <cstdio>

#include "app/lapedit/bench_editor_path.h"
#include "app/lapedit/bench_report.h"

namespace lapedit {

namespace {

double ratio(double a, double b) {
    return a / b;
}

// The targets of the frames and prepares, each against its reference.
void reference_targets(const SizeFigures& s, std::vector<Target>& t) {
    const std::string& z = s.label;
    const LinearFigures& ls = s.linear_of(EditingMethod::LeastSquares);
    const LinearFigures& hard = s.linear_of(EditingMethod::Hard);
    const LinearFigures& bilap = s.linear_of(EditingMethod::Bilaplacian);
    const IterativeFigures& arap = s.iterative_of(EditingMethod::Arap);
    t.push_back(
        {"least-squares drag frame (basis product + normals + buffer) vs the 12-byte "
         "limit of its factor",
         z, ratio(ls.frame(), ls.limit), 0.25, "ratio"});
    t.push_back({"hard-Laplacian drag frame vs Eigen's stock solve of the same system", z,
                 ratio(hard.frame(), hard.eigen_solve), 0.05, "ratio"});
    t.push_back({"bi-Laplacian drag frame vs Eigen's stock solve of the same system", z,
                 ratio(bilap.frame(), bilap.eigen_solve), 0.05, "ratio"});
    t.push_back({"one ARAP iteration (local + global) vs CGAL deform(1)", z,
                 ratio(arap.local + arap.global, arap.cgal_deform), 0.15, "ratio"});
    t.push_back({"ARAP preprocess vs CGAL preprocess", z,
                 ratio(arap.prepare(), arap.cgal_preprocess), 0.2, "ratio"});
    t.push_back({"ARAP assembly vs CGAL's (its weights + the same matrix, no factorization)", z,
                 ratio(arap.assemble, arap.cgal_assembly), 2.0, "ratio"});
    t.push_back(
        {"least-squares prepare (assemble + analyze + factor + basis) vs Eigen "
         "SimplicialLLT (AMD) analyze + factor",
         z, ratio(ls.prepare(), ls.eigen_factor), 0.3, "ratio"});
}

// Adding and removing one anchor against a full prepare, for every method measured.
template <class Figures>
void anchor_targets(const SizeFigures& s,
                    const std::vector<std::pair<EditingMethod, Figures>>& methods,
                    std::vector<Target>& t) {
    for (const auto& [method, f] : methods) {
        const std::string name = method_label(method);
        t.push_back({"adding one anchor vs a full prepare (" + name + ")", s.label,
                     ratio(f.add, f.add_full), 0.05, "ratio"});
        t.push_back({"removing one anchor vs a full prepare (" + name + ")", s.label,
                     ratio(f.remove, f.remove_full), 0.05, "ratio"});
    }
}

// The editor's path as the person drives it (bench_editor_path.h), each against the same run's
// kernel or reference: the drag previews against their byte limit, every anchor addition after
// the first against a full prepare, the first anchor after the analysis at open against the
// direct prepare, ARAP's move against the kernel iteration.
void editor_path_targets(const SizeFigures& s, const BenchContext& ctx, std::vector<Target>& t) {
    for (const auto& [method, f] : s.editor_path) {
        const std::string name = method_label(method);
        if (method != EditingMethod::Arap) {
            t.push_back({"handle drag preview through the editor vs its frame limit (" + name + ")",
                         s.label,
                         ratio(f.handle.preview,
                               editor_frame_limit_seconds(f.vertices, f.handle.moved_columns, ctx)),
                         4.0, "ratio"});
            t.push_back({"group drag preview through the editor vs its frame limit (" + name + ")",
                         s.label,
                         ratio(f.group.preview,
                               editor_frame_limit_seconds(f.vertices, f.group.moved_columns, ctx)),
                         4.0, "ratio"});
        }
        t.push_back(
            {"slowest anchor addition after the first, through the editor, vs a full "
             "prepare (" +
                 name + ")",
             s.label, ratio(f.later_anchors_max(), f.full_prepare()), 0.05, "ratio"});
        if (method == EditingMethod::LeastSquares) {
            t.push_back(
                {"first anchor through the editor, after the analysis at open, vs the "
                 "direct full prepare (least squares)",
                 s.label, ratio(f.first_anchor(), f.first_anchor_direct), 0.1, "ratio"});
        }
        if (method == EditingMethod::Arap) {
            const IterativeFigures& k = s.iterative_of(EditingMethod::Arap);
            t.push_back(
                {"ARAP handle drag preview through the editor vs the kernel iteration "
                 "(local + global + normals)",
                 s.label, ratio(f.handle.preview, k.local + k.global + k.normals), 1.3, "ratio"});
        }
    }
}

}  // namespace

std::vector<Target> targets_of(const SizeFigures& s, const BenchContext& ctx) {
    std::vector<Target> t;
    const std::string& z = s.label;
    reference_targets(s, t);
    anchor_targets(s, s.linear, t);
    anchor_targets(s, s.iterative, t);
    const IterativeFigures& arap = s.iterative_of(EditingMethod::Arap);
    t.push_back({"ARAP global-step sweep vs the 12-byte limit of its factor", z,
                 ratio(arap.sweep, arap.limit), 2.0, "ratio"});
    const double memory_target = s.vertices > 1000000 ? 8.0 : (s.vertices > 200000 ? 2.0 : 0.6);
    t.push_back(
        {"peak memory of the bench's editing session (26 anchors, least squares then "
         "ARAP)",
         z, s.session_peak_gb, memory_target, "GB"});
    editor_path_targets(s, ctx, t);
    if (s.ui_measured) {
        t.push_back({"UI frame (headless editor loop) while a factorization runs vs the idle frame",
                     z, ratio(s.ui.preparing_ms, s.ui.idle_ms), 1.5, "ratio"});
    }
    return t;
}

std::string fixed(double v, int digits) {
    if (!std::isfinite(v))
        return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string ms(double seconds) {
    return fixed(seconds * 1e3, seconds < 0.01 ? 2 : (seconds < 1 ? 1 : 0));
}

}  // namespace lapedit
