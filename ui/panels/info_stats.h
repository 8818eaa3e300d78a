#pragma once

//! \file Mesh statistics for the Info panel: counts, Euler characteristic and genus per
//! connected component, boundary loops, manifoldness and orientability. Pure functions of the
//! Mesh (no ImGui). quick_statistics reads the Mesh's cached Topology in constant time (every
//! frame is fine); mesh_statistics is linear in the mesh (a few ms at 100k faces), for once per
//! mesh (MeshStatisticsCache: the topology never changes in a session) or on demand.

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "engine/edit/solve_service.h"
#include "engine/geometry/mesh.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! One connected component that has faces (isolated vertices are counted apart).
struct ComponentStatistics {
    int vertices = 0, edges = 0, faces = 0;
    int boundary_loops = 0;
    int euler_characteristic = 0;       //!< V - E + F of the component
    bool manifold = true;               //!< no non-manifold edge or vertex in it
    bool orientable = true;             //!< its faces can be oriented consistently
    bool consistently_oriented = true;  //!< and they already are
    //! (2 - χ - b) / 2 for a manifold orientable component; unset otherwise.
    std::optional<int> genus;
};

struct MeshStatistics {
    int vertices = 0, faces = 0, edges = 0;
    int components = 0;  //!< components with faces (isolated vertices not included)
    int isolated_vertices = 0;
    //! Connected pieces of the boundary edges (one-face edges), orientation not needed.
    //! quick_statistics: Topology::boundary_loops (a closed walk through a bow-tie vertex
    //! counts once there).
    int boundary_loops = 0;
    int non_manifold_edges = 0, non_manifold_vertices = 0;
    int euler_characteristic = 0;  //!< V - E + F over referenced vertices (sum over components)
    //! Whether orientation, per-component figures and the bounds below were computed
    //! (mesh_statistics); quick_statistics leaves them at their defaults.
    bool detailed = false;
    bool orientable = true;  //!< every component is
    bool consistently_oriented = true;
    //! The genus when the mesh is one manifold component: (2 - χ - b) / 2, which assumes it
    //! orientable (checked when `detailed`); unset otherwise: then read the components.
    std::optional<int> genus;
    std::vector<ComponentStatistics> per_component;  //!< largest (by faces) first
    Vector3d bbox_min = Vector3d::Zero(), bbox_max = Vector3d::Zero();  //!< rest positions
};

//! The counts the Topology already holds, in constant time: vertices, faces, edges,
//! components, isolated and non-manifold elements, χ, boundary loops as traced by the
//! Topology, and the genus of a single manifold component assuming it is orientable.
MeshStatistics quick_statistics(const Mesh& mesh);

//! Statistics of `mesh`. Orientability is decided by propagating face orientations across
//! manifold edges (a component is non-orientable when the propagation contradicts itself, as
//! on a Möbius strip); faces across a non-manifold edge are not linked.
MeshStatistics mesh_statistics(const Mesh& mesh);

//! Axis-aligned bounds of V (#V by 3); zeros for an empty matrix.
void bounding_box(const MatrixXd& V, Vector3d& lo, Vector3d& hi);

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
    std::string status;    //!< the editor's problem if any, else ui.status (messages, errors)
    std::string problem;   //!< the editor's current problem ("" when none)
    std::string frame;     //!< frame time
};
StatusLine status_line(const EditorView& view, const UiState& ui,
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
