#include "app/lapedit/bench_editor_path.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>
#include <utility>

#include "app/lapedit/bench_figures.h"
#include "app/lapedit/bench_report.h"
#include "app/lapedit/replay_report.h"
#include "engine/edit/deformers.h"
#include "engine/edit/editor.h"
#include "engine/edit/groups.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/linalg/factorization.h"

namespace lapedit {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// A preview that has not landed after this long has failed (previews carry no error).
constexpr double kPreviewTimeoutSeconds = 600;

// Runs `command` to its end as replay does; its seconds.
double run_command(Editor& editor, const Command& command) {
    const double t = time_once([&] {
        editor.execute(command);
        editor.finish();
    });
    if (const std::string error = editor.take_error(); !error.empty()) {
        throw SolverException("lapedit bench: editor path: " + command_type(command) + ": " +
                              error);
    }
    return t;
}

// Posts a preview by `post` and waits for it to land in the Editor; its seconds. The wait
// blocks (Editor::wait_preview): a loop polling every few microseconds would take a core from
// the solve it times.
template <class Post>
double preview_time(Editor& editor, Post&& post) {
    const auto before = editor.display_positions_shared();
    const auto start = Clock::now();
    post();
    for (;;) {
        editor.wait_preview();
        const auto shown = editor.display_positions_shared();
        if (editor.previewing() && shown && shown != before)
            break;
        if (std::chrono::duration<double>(Clock::now() - start).count() > kPreviewTimeoutSeconds)
            throw SolverException("lapedit bench: editor path: a preview did not land");
        std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
    return std::chrono::duration<double>(Clock::now() - start).count();
}

void drag_figures(const std::vector<double>& previews, double commit, EditorDragFigures& f) {
    f.moves = static_cast<int>(previews.size());
    f.preview = median(previews);
    f.preview_max = *std::max_element(previews.begin(), previews.end());
    f.commit = commit;
}

// The handle group: every vertex in the top 4 % along the longest axis that is not anchored.
std::vector<int> group_vertices(const Mesh& mesh, const Controls& c) {
    const MatrixXd& V = mesh.positions();
    const double lo = V.col(c.axis).minCoeff(), hi = V.col(c.axis).maxCoeff();
    const std::vector<int> anchors = c.anchors();
    std::vector<int> group;
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (V(v, c.axis) >= lo + 0.96 * (hi - lo) &&
            std::find(anchors.begin(), anchors.end(), v) == anchors.end())
            group.push_back(v);
    }
    return group;
}

// "prepared 1 + corrected 25": the nonzero counts of `counts` (indexed by E) by name.
template <class E>
std::string counted_names(const int* counts, int n) {
    std::string text;
    for (int i = 0; i < n; ++i) {
        if (counts[i] == 0)
            continue;
        text += (text.empty() ? "" : " + ") + std::string(to_string(static_cast<E>(i))) + " " +
                std::to_string(counts[i]);
    }
    return text.empty() ? "–" : text;
}

bool same_bits(const std::shared_ptr<const MatrixXd>& a, const std::shared_ptr<const MatrixXd>& b) {
    return a && b && a->rows() == b->rows() && a->cols() == b->cols() &&
           std::memcmp(a->data(), b->data(), sizeof(double) * a->size()) == 0;
}

// Replays the recorded `commands` (their session form) in a fresh Editor; true if the positions
// after command i equal `expected[i]` bitwise wherever `expected` has an entry.
bool replay_matches(
    const Mesh& mesh, const DeformSettings& settings, const std::vector<CommandJson>& commands,
    const std::vector<std::pair<size_t, std::shared_ptr<const MatrixXd>>>& expected) {
    Editor fresh(mesh, settings);
    fresh.set_history_budget(0);
    bool equal = true;
    for (size_t i = 0; i < commands.size(); ++i) {
        run_command(fresh, command_from_json(commands[i]));
        for (const auto& [index, positions] : expected) {
            if (index == i)
                equal = equal && same_bits(fresh.document().positions, positions);
        }
    }
    return equal;
}

// The first anchor's references (EditorPathFigures): its preparation and solve with nothing
// kept (the direct path) and with the analysis at open kept, alternated kReferenceRuns times
// (medians: the machine is shared); then a placeholder anchor's factorization with the first
// anchor as its correction.
constexpr int kReferenceRuns = 3;

void first_anchor_references(const EditingMethodDef& def, const Mesh& mesh,
                             const DeformSettings& settings, int first, EditorPathFigures& r) {
    if (def.method != EditingMethod::LeastSquares)
        return;
    MatrixXd T = mesh.positions().row(first);
    const StructureKey key = make_structure_key(settings, {first}, {}, {-1});  // a fixed anchor
    const int placeholder = first == 0 ? 1 : 0;
    const StructureKey at_open = make_structure_key(settings, {placeholder}, {}, {-1});
    const auto prepare_and_solve = [&] {
        auto solver = prepare_editing(mesh, key);
        solver->solve(T, nullptr, make_solve_values(settings));
    };
    std::vector<double> direct, kept;
    for (int k = 0; k < kReferenceRuns; ++k) {
        drop_kept_analyses();
        direct.push_back(time_once(prepare_and_solve));
        // The analysis at open: the factory's, with its placeholder anchor.
        make_deformer_factory(std::make_shared<const Mesh>(mesh))
            ->analyse(at_open, std::atomic<bool>(false));
        kept.push_back(time_once(prepare_and_solve));
    }
    r.first_anchor_direct = median(direct);
    r.first_anchor_kept_analysis = median(kept);
    std::unique_ptr<PreparedSolver> solver;
    drop_kept_analyses();
    r.placeholder_factorization = time_once([&] { solver = prepare_editing(mesh, at_open); });
    r.first_anchor_from_placeholder = time_once([&] {
        if (!solver->adopt(key))
            throw SolverException(
                "lapedit bench: editor path: the placeholder's correction failed");
        solver->solve(T, nullptr, make_solve_values(settings));
    });
    drop_kept_analyses();
}

}  // namespace

double editor_frame_limit_seconds(int vertices, int moved_columns, const BenchContext& ctx) {
    return double(vertices) * (8.0 * moved_columns + 120.0) / (ctx.bandwidth_gbs * 1e9);
}

double EditorPathFigures::later_anchors_sum() const {
    double sum = 0;
    for (size_t k = 1; k < additions.size(); ++k)
        sum += additions[k];
    return additions.size() > 1 ? sum : kNotMeasured;
}

double EditorPathFigures::later_anchors_max() const {
    return additions.size() > 1 ? *std::max_element(additions.begin() + 1, additions.end())
                                : kNotMeasured;
}

DeformSettings editor_path_settings(const EditingMethodDef& def) {
    for (const bool hard : {false, true}) {
        DeformSettings settings;
        settings.method = def.family;
        settings.hard = hard;
        if (resolve_editing_method(settings, false) == def.method)
            return settings;
    }
    throw InvalidInputException("editor_path_settings: no settings select " +
                                std::string(to_string(def.method)) +
                                " without a region of interest");
}

EditorPathFigures measure_editor_path(const EditingMethodDef& def, const Mesh& mesh,
                                      const Controls& c, const EditorPathOptions& options) {
    if (options.moves < 1)
        throw InvalidInputException("measure_editor_path: moves must be positive");
    const DeformSettings settings = editor_path_settings(def);
    EditorPathFigures r;
    first_anchor_references(def, mesh, settings,
                            c.fixed.empty() ? c.handles.front() : c.fixed.front(), r);
    Editor editor(mesh, settings);
    editor.set_history_budget(0);  // as replay: the bench never undoes
    // The person's first click comes once the mesh has been open for the analysis' time.
    if (def.method == EditingMethod::LeastSquares)
        r.open_analysis = editor.wait_opened();
    r.vertices = mesh.num_vertices();
    r.handle.moved_columns = 1;
    r.group.moved_columns = 4;
    const MatrixXd& V = mesh.positions();

    // The anchors as the person clicks them.
    SolvePathCounts counted = editor.solve_path_counts();
    const auto since = [&] {
        const SolvePathCounts now = editor.solve_path_counts();
        return now - std::exchange(counted, now);
    };
    for (const int v : c.fixed)
        r.additions.push_back(
            run_command(editor, AddAnchorCommand{.vertex = v, .kind = AnchorKind::Fixed}));
    for (const int v : c.handles)
        r.additions.push_back(
            run_command(editor, AddAnchorCommand{.vertex = v, .kind = AnchorKind::Handle}));
    r.addition_paths = since();

    // The first handle dragged sideways, as the kernel rows' frames move it.
    Vector3d dir = Vector3d::Zero();
    dir[(c.axis + 1) % 3] = 1;
    const double reach = 0.05 * mesh.bounding_box_diagonal();
    const int handle = c.handles.front();
    const Vector3d start = V.row(handle).transpose();
    std::vector<double> previews;
    Vector3d target = start;
    for (int f = 0; f < options.moves; ++f) {
        target = start + (reach * (f + 1) / options.moves) * dir;
        previews.push_back(preview_time(editor, [&] { editor.preview_move(handle, target); }));
    }
    std::vector<std::pair<size_t, std::shared_ptr<const MatrixXd>>> commits;
    const double handle_commit =
        run_command(editor, MoveAnchorCommand{.vertex = handle, .position = to_point(target)});
    commits.emplace_back(editor.commands().size() - 1, editor.document().positions);
    drag_figures(previews, handle_commit, r.handle);
    r.handle.paths = since();

    // The handle group: added, then rotated about the axis and lifted.
    const std::vector<int> group = group_vertices(mesh, c);
    r.group_vertices = static_cast<int>(group.size());
    if (!group.empty()) {
        r.group_add =
            run_command(editor, AddGroupCommand{.vertices = group, .kind = AnchorKind::Handle});
        since();  // the group's addition is neither the anchors' nor the drag's
        const int id = editor.document().groups.back().id;
        const Vector3d pivot = group_rest_centroid(editor.document().groups.back(), V);
        Vector3d axis = Vector3d::Zero();
        axis[c.axis] = 1;
        previews.clear();
        Affine34d affine = Affine34d::Identity();
        for (int f = 0; f < options.moves; ++f) {
            const double s = double(f + 1) / options.moves;
            affine = compose_affine(reach * s * dir, axis, 20.0 * s, Vector3d::Ones(), pivot);
            previews.push_back(preview_time(editor, [&] { editor.preview_group(id, affine); }));
        }
        const double group_commit =
            run_command(editor, TransformGroupCommand{.group = id, .matrix = to_rows(affine)});
        commits.emplace_back(editor.commands().size() - 1, editor.document().positions);
        drag_figures(previews, group_commit, r.group);
        r.group.paths = since();
    }
    r.prepares = editor.prepare_count();
    if (options.check_replay)
        r.commits_equal_replay = replay_matches(mesh, settings, editor.commands(), commits) ? 1 : 0;
    return r;
}

void print_editor_path_rows(std::ostream& out, const std::vector<SizeFigures>& sizes,
                            const BenchContext& ctx) {
    std::vector<EditingMethod> methods;
    for (const SizeFigures& s : sizes) {
        for (const auto& [m, f] : s.editor_path) {
            if (std::find(methods.begin(), methods.end(), m) == methods.end())
                methods.push_back(m);
        }
    }
    for (const EditingMethod m : methods) {
        const std::string n = method_label(m) + ", editor path: ";
        auto row = [&](const std::string& name, auto&& cell) {
            out << "| " << n << name << " |";
            for (const SizeFigures& s : sizes) {
                const auto it = std::find_if(s.editor_path.begin(), s.editor_path.end(),
                                             [&](const auto& p) { return p.first == m; });
                out << " " << (it == s.editor_path.end() ? std::string("–") : cell(it->second))
                    << " |";
            }
            out << "\n";
        };
        row("first anchor / anchors 2 … 26 sum (slowest)", [](const EditorPathFigures& f) {
            return ms(f.first_anchor()) + " / " + ms(f.later_anchors_sum()) + " (" +
                   ms(f.later_anchors_max()) + ")";
        });
        if (m == EditingMethod::LeastSquares) {
            row("first anchor: direct, median / with the analysis kept, median (×) / in the "
                "editor after the analysis at open (its time) / a placeholder's "
                "factorization, then the first anchor by its correction (×)",
                [](const EditorPathFigures& f) {
                    return ms(f.first_anchor_direct) + " / " + ms(f.first_anchor_kept_analysis) +
                           " (" + fixed(f.first_anchor_kept_analysis / f.first_anchor_direct, 2) +
                           "×) / " + ms(f.first_anchor()) + " (" + ms(f.open_analysis) + ") / " +
                           ms(f.placeholder_factorization) + ", " +
                           ms(f.first_anchor_from_placeholder) + " (" +
                           fixed(f.first_anchor_from_placeholder / f.first_anchor_direct, 3) + "×)";
                });
        }
        row("slowest of anchors 2 … 26 against the direct first anchor (×)",
            [](const EditorPathFigures& f) {
                return fixed(f.later_anchors_max() / f.full_prepare(), 3) + "×";
            });
        row("handle drag preview median (slowest) / per second / commit",
            [](const EditorPathFigures& f) {
                return ms(f.handle.preview) + " (" + ms(f.handle.preview_max) + ") / " +
                       fixed(f.handle.previews_per_second(), 1) + " / " + ms(f.handle.commit);
            });
        if (m != EditingMethod::Arap) {
            row("handle / group preview against the frame limit (×) / the sweep limit",
                [&](const EditorPathFigures& f) {
                    const double hl = editor_frame_limit_seconds(f.vertices, 1, ctx);
                    const double gl = editor_frame_limit_seconds(f.vertices, 4, ctx);
                    const SizeFigures* s = nullptr;
                    for (const SizeFigures& x : sizes) {
                        if (x.vertices == f.vertices)
                            s = &x;
                    }
                    const double sweep = s ? s->linear_of(m).limit : kNotMeasured;
                    return ms(hl) + " (" + fixed(f.handle.preview / hl, 1) + "×) / " + ms(gl) +
                           " (" + fixed(f.group.preview / gl, 1) + "×) / " + ms(sweep);
                });
        }
        row("paths: additions' structures / handle previews / group previews",
            [](const EditorPathFigures& f) {
                return counted_names<StructurePath>(f.addition_paths.commit_structure,
                                                    kStructurePaths) +
                       " / " + counted_names<SolvePath>(f.handle.paths.preview, kSolvePaths) +
                       " / " + counted_names<SolvePath>(f.group.paths.preview, kSolvePaths);
            });
        row("group add (vertices) / drag preview median / per second / commit",
            [](const EditorPathFigures& f) {
                return ms(f.group_add) + " (" + std::to_string(f.group_vertices) + ") / " +
                       ms(f.group.preview) + " / " + fixed(f.group.previews_per_second(), 1) +
                       " / " + ms(f.group.commit);
            });
    }
}

json editor_path_json(const SizeFigures& s, const BenchContext& ctx) {
    auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    auto drag = [&](const EditorDragFigures& d) {
        return json{
            {"moves", d.moves},
            {"moved_columns", d.moved_columns},
            {"frame_limit_s", number(editor_frame_limit_seconds(s.vertices, d.moved_columns, ctx))},
            {"preview_median_s", number(d.preview)},
            {"preview_max_s", number(d.preview_max)},
            {"previews_per_second", number(d.previews_per_second())},
            {"commit_s", number(d.commit)},
            {"paths", solve_path_json(d.paths)}};
    };
    json j = json::object();
    for (const auto& [m, f] : s.editor_path) {
        j[to_string(m)] = {
            {"anchor_additions_s", f.additions},
            {"anchor_addition_paths", solve_path_json(f.addition_paths)},
            {"first_anchor_s", number(f.first_anchor())},
            {"later_anchors_sum_s", number(f.later_anchors_sum())},
            {"later_anchors_max_s", number(f.later_anchors_max())},
            {"handle_drag", drag(f.handle)},
            {"group_add_s", number(f.group_add)},
            {"group_vertices", f.group_vertices},
            {"group_drag", drag(f.group)},
            {"prepares", f.prepares},
            {"open_analysis_s", number(f.open_analysis)},
            {"first_anchor_direct_s", number(f.first_anchor_direct)},
            {"first_anchor_kept_analysis_s", number(f.first_anchor_kept_analysis)},
            {"placeholder_factorization_s", number(f.placeholder_factorization)},
            {"first_anchor_from_placeholder_s", number(f.first_anchor_from_placeholder)},
            {"commits_equal_replay",
             f.commits_equal_replay < 0 ? json(nullptr) : json(f.commits_equal_replay == 1)}};
    }
    return j;
}

}  // namespace lapedit
