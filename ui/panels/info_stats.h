#pragma once

//! \file What the Info panel and the status bar show, as rows of text: the mesh statistics of
//! engine/geometry/mesh/mesh_statistics.h, bounds, the editing state and the solver's progress.
//! Pure functions (no ImGui).

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh/mesh.h"
#include "engine/geometry/mesh/mesh_statistics.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! "idle", "preparing", "solving".
const char* phase_name(SolveStatus::Phase phase);

//! The progress line while something runs in the background: the solver's phase with the
//! seconds since it began ("preparing... 1.2 s"), else "working... 3.0 s" for other work
//! (membrane, parameterization, field) with `busy_seconds` when known (negative: not shown);
//! "" when nothing runs.
std::string progress_text(const SolveStatus& status, bool busy,
                          std::chrono::steady_clock::time_point now, double busy_seconds = -1);

//! One name / value line of the Info panel.
struct InfoRow {
    std::string name, value;
    bool operator==(const InfoRow&) const = default;
};

//! Mesh file name (when `mesh_path` is set), counts, boundary loops, χ, genus (saying what
//! it assumes until `s.detailed`), isolated and non-manifold elements.
std::vector<InfoRow> mesh_rows(const MeshStatistics& s, const std::string& mesh_path);
//! From mesh_statistics: orientation, boundary loops counted by edges, the checked genus.
std::vector<InfoRow> detail_rows(const MeshStatistics& s);
//! The bounds of the displayed positions V (#V by 3) and the rest diagonal.
std::vector<InfoRow> bounds_rows(const MatrixXd& V, double rest_diagonal);
//! Anchors, region of interest, method, the solver's phase (with seconds since it began at
//! `now`), last prepare / solve times, the ARAP energy, the frame time.
std::vector<InfoRow> editing_rows(const EditorView& view,
                                  std::chrono::steady_clock::time_point now);

//! What the status bar shows, left to right.
struct StatusLine {
    std::string progress;  //!< progress_text(); "" when idle
    std::string file;      //!< mesh file name, "*" appended with unsaved edits
    //! ui.status while it shows (StatusClock), else the editor's problem ("" when neither)
    std::string status;
    std::string problem;  //!< the editor's current problem ("" when none)
    std::string frame;    //!< frame time
};
StatusLine status_line(const EditorView& view, UiState& ui,
                       std::chrono::steady_clock::time_point now, double busy_seconds = -1);

//! mesh_statistics computed once per mesh: recomputed only when the mesh passed differs from
//! the last one (by its topology object and counts). Lives in the panel state, not a static.
class MeshStatisticsCache {
public:
    const MeshStatistics& get(const Mesh& mesh);

private:
    const Topology* topology_ = nullptr;
    int vertices_ = -1, faces_ = -1, edges_ = -1;
    MeshStatistics stats_;
};

}  // namespace lapedit::ui
