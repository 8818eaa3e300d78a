#include "ui/panels/info_stats.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <filesystem>

namespace lapedit::ui {

namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

std::string format(const char* fmt, ...) {
    char text[256];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    return text;
}

// The genus, or why there is none; before the orientation check it says what it assumes.
std::string genus_text(const MeshStatistics& s) {
    if (s.genus)
        return std::to_string(*s.genus) + (s.detailed ? "" : " (if orientable)");
    if (s.components == 0)
        return "-";
    if (s.non_manifold_edges > 0 || s.non_manifold_vertices > 0)
        return "- (non-manifold)";
    if (s.detailed && !s.orientable)
        return "- (non-orientable)";
    if (s.components > 1)
        return "- (" + std::to_string(s.components) + " components)";
    return "-";
}

}  // namespace

const char* phase_name(SolveStatus::Phase phase) {
    switch (phase) {
        case SolveStatus::Phase::Idle:
            return "idle";
        case SolveStatus::Phase::Preparing:
            return "preparing";
        case SolveStatus::Phase::Solving:
            return "solving";
    }
    return "?";
}

std::string progress_text(const SolveStatus& status, bool busy,
                          std::chrono::steady_clock::time_point now, double busy_seconds) {
    char text[64];
    if (status.phase != SolveStatus::Phase::Idle) {
        const double seconds =
            std::max(0.0, std::chrono::duration<double>(now - status.since).count());
        std::snprintf(text, sizeof text, "%s... %.1f s", phase_name(status.phase), seconds);
        return text;
    }
    if (!busy)
        return {};
    if (busy_seconds < 0)
        return "working...";
    std::snprintf(text, sizeof text, "working... %.1f s", busy_seconds);
    return text;
}

std::vector<InfoRow> mesh_rows(const MeshStatistics& s, const std::string& mesh_path) {
    std::vector<InfoRow> rows;
    if (!mesh_path.empty())
        rows.push_back({"Mesh", std::filesystem::path(mesh_path).filename().string()});
    rows.insert(rows.end(), {
                                {"Vertices", std::to_string(s.vertices)},
                                {"Faces", std::to_string(s.faces)},
                                {"Edges", std::to_string(s.edges)},
                                {"Components", std::to_string(s.components)},
                                {"Boundary loops", std::to_string(s.boundary_loops)},
                                {"Euler char. V-E+F", std::to_string(s.euler_characteristic)},
                                {"Genus", genus_text(s)},
                                {"Isolated vertices", std::to_string(s.isolated_vertices)},
                                {"Non-manifold edges", std::to_string(s.non_manifold_edges)},
                                {"Non-manifold vertices", std::to_string(s.non_manifold_vertices)},
                            });
    return rows;
}

std::vector<InfoRow> detail_rows(const MeshStatistics& s) {
    const char* orientation = !s.orientable             ? "non-orientable"
                              : s.consistently_oriented ? "consistent"
                                                        : "orientable, faces flipped";
    return {{"Orientation", orientation},
            {"Boundary loops", std::to_string(s.boundary_loops)},
            {"Genus", genus_text(s)},
            {"Duplicate faces", std::to_string(s.duplicate_faces)}};
}

std::vector<InfoRow> bounds_rows(const MatrixXd& V, double rest_diagonal) {
    Vector3d lo, hi;
    bounding_box(V, lo, hi);
    const Vector3d size = hi - lo;
    return {{"Bounds min", format("%.4g %.4g %.4g", lo.x(), lo.y(), lo.z())},
            {"Bounds max", format("%.4g %.4g %.4g", hi.x(), hi.y(), hi.z())},
            {"Size", format("%.4g x %.4g x %.4g", size.x(), size.y(), size.z())},
            {"Diagonal", format("%.4g (rest %.4g)", size.norm(), rest_diagonal)}};
}

std::vector<InfoRow> editing_rows(const EditorView& view,
                                  std::chrono::steady_clock::time_point now) {
    const Document& doc = view.doc();
    const Editor& editor = view.editor;
    const auto handles = std::count_if(doc.anchors.begin(), doc.anchors.end(), [](const Anchor& a) {
        return a.kind == AnchorKind::Handle;
    });
    const auto fixed = static_cast<std::ptrdiff_t>(doc.anchors.size()) - handles;
    std::vector<InfoRow> rows;
    rows.push_back(
        {"Anchors", format("%zu (%td handles, %td fixed)", doc.anchors.size(), handles, fixed)});
    rows.push_back({"Region of interest", doc.roi.empty()
                                              ? std::string("whole mesh")
                                              : std::to_string(doc.roi.size()) + " vertices"});
    rows.push_back({"Method", std::string(to_string(doc.deform.method)) +
                                  (doc.deform.hard ? ", hard constraints" : "")});
    const SolveStatus status = editor.solve_status();
    if (status.phase == SolveStatus::Phase::Idle) {
        rows.push_back({"Solver", editor.busy() ? "idle, results pending" : "idle"});
    } else {
        const double seconds =
            std::max(0.0, std::chrono::duration<double>(now - status.since).count());
        rows.push_back({"Solver", format("%s %.1f s", phase_name(status.phase), seconds)});
    }
    // A structure found in the solver's cache is not prepared again: its prepare time is 0.
    const double prepare = editor.last_prepare_ms(), solve = editor.last_solve_ms();
    rows.push_back({"Last prepare", prepare > 0 ? format("%.1f ms", prepare)
                                                : std::string(solve > 0 ? "cached" : "-")});
    rows.push_back({"Last solve", solve > 0 ? format("%.2f ms", solve) : std::string("-")});
    // Always a row (the layout stays put): the current state's problem, or "none".
    const std::string problem = editor.problem();
    rows.push_back({"Problem", problem.empty() ? std::string("none") : problem});
    if (!editor.last_energies().empty()) {
        rows.push_back(
            {"ARAP energy", format("%.4g (%zu iterations)", editor.last_energies().back(),
                                   editor.last_energies().size())});
    }
    rows.push_back({"Frame", format("%.1f ms (%.0f fps)", view.frame_ms,
                                    view.frame_ms > 0 ? 1000.0 / view.frame_ms : 0.0)});
    return rows;
}

StatusLine status_line(const EditorView& view, const UiState& ui,
                       std::chrono::steady_clock::time_point now, double busy_seconds) {
    StatusLine line;
    line.progress =
        progress_text(view.editor.solve_status(), view.editor.busy(), now, busy_seconds);
    // What the long work last reported ("arap: iteration 120 of 10000"), while it runs.
    if (const std::string work = view.editor.work_progress();
        !work.empty() && !line.progress.empty())
        line.progress += " (" + work + ")";
    line.file = view.mesh_path.empty() ? std::string("(generated mesh)")
                                       : std::filesystem::path(view.mesh_path).filename().string();
    if (view.unsaved)
        line.file += "*";
    // The document's current problem first: it stays while it holds and clears with the next
    // command that succeeds; ui.status holds the app's own messages.
    line.problem = view.editor.problem();
    line.status = line.problem.empty() ? ui.status : line.problem;
    line.frame = format("%.1f ms", view.frame_ms);
    return line;
}

const MeshStatistics& MeshStatisticsCache::get(const Mesh& mesh) {
    const Topology* t = &mesh.topology();
    if (t != topology_ || mesh.num_vertices() != vertices_ || mesh.num_faces() != faces_ ||
        t->num_edges() != edges_) {
        stats_ = mesh_statistics(mesh);
        topology_ = t;
        vertices_ = mesh.num_vertices();
        faces_ = mesh.num_faces();
        edges_ = t->num_edges();
    }
    return stats_;
}

}  // namespace lapedit::ui
