#pragma once

//! \file The Editor: the document, its undo history and its background work, behind one
//! object that the UI, `lapedit replay` and the tests drive the same way.
//!
//! execute() validates and applies a Command, records it (undo, session) and starts what it
//! implies in the background: deformation solves on the SolveService thread, membranes,
//! parameterizations and fields on a job thread. poll() (once per frame) takes finished
//! results into the document without waiting; finish() waits for all of them (replay).

#include <atomic>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/edit/commands.h"
#include "engine/edit/history_delta.h"
#include "engine/edit/persistence/packed_commands.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/solve_service.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/operators/spectral.h"

namespace lapedit {

class JobRunner;
class ProgressBoard;
class PoseFuture;
class RestPoses;
struct VertexNormalsData;
struct JobOutput;
struct PendingWork;
struct Pose;

//! The undo history's default byte budget (Blender's "undo memory limit" is the model): past
//! it the oldest steps are dropped; their commands stay in the session.
inline constexpr size_t kDefaultHistoryBudget = size_t(512) << 20;

//! The kinds of background work, each with its own problem (Editor::problem).
enum class ProblemKind { Deformation = 0, Membrane, Parameterization, Field };
inline constexpr int kProblemKinds = 4;

class Editor {
public:
    //! \param settings the deformation settings at the start (a session's "settings").
    //! \param camera the camera at the start (a session's "camera"); unset = frame the mesh.
    //! \param factory the solvers (tests); null = make_deformer_factory (engine/edit/deformers.h).
    Editor(Mesh rest, DeformSettings settings = {}, std::optional<CameraState> camera = {},
           std::unique_ptr<SolverFactory> factory = nullptr);
    ~Editor();
    Editor(const Editor&) = delete;
    Editor& operator=(const Editor&) = delete;

    const Mesh& rest() const { return *rest_; }
    const Document& document() const { return present_.doc; }

    //! \throw InvalidInputException (from apply_command); nothing changes then.
    //! A command may carry a recorded failure (its "failed" member): the same failure when
    //! its work runs again is then expected, not an error (docs/session-format.md).
    void execute(const Command& command);
    //! The same for a command in its session form (command_from_json's errors too).
    void execute(const nlohmann::json& command);

    bool can_undo() const { return !undo_.empty(); }
    bool can_redo() const { return !redo_.empty(); }
    bool undo();
    bool redo();
    //! The undo history in words (Edit -> Undo History), oldest first: each state named by
    //! the command that made it (describe_command), the first "Initial state" unless its steps
    //! were dropped for the budget; the present at history_position(), redo steps after it.
    std::vector<std::string> history() const;
    size_t history_position() const { return undo_.size(); }
    //! What undo() would undo and redo() would redo (describe_command); "" when nothing.
    std::string undo_name() const;
    std::string redo_name() const;

    //! Solves for `vertex`'s anchor at `target` without committing (a drag in progress).
    void preview_move(int vertex, const Vector3d& target);
    //! The same for several anchors at once (a drag of selected handles, `move_anchors`);
    //! vertices without an anchor are ignored.
    void preview_moves(const std::vector<int>& vertices, const std::vector<Vector3d>& targets);
    //! Solves with group `group` (its id) mapped by `affine` without committing (a gizmo drag).
    void preview_group(int group, const Affine34d& affine);
    //! Drops the drag preview (a cancelled gizmo transform): the document's positions show
    //! again and previews posted before are ignored when they arrive.
    void cancel_preview();

    //! Cancels the background work posted so far that has not finished (solves, membranes,
    //! parameterizations, fields): each stops at its next check (an ARAP iteration, a Lanczos
    //! step; a factorization only after it) and fails with "cancelled" (kCancelled), like any
    //! failed work: the document keeps what it had before, and the command is recorded with
    //! `failed: "cancelled"`. A command recorded so (a replayed session) has its work cancelled
    //! again before it starts, so the session reopens to the same state.
    void cancel_work();
    //! What the long work in flight last reported, e.g. "arap: iteration 120 of 10000"
    //! ("" when nothing reports). Any thread may read it.
    std::string work_progress() const;
    //! The budget of the eigenvector field's eigensolve (default: default_spectral_budget()).
    void set_spectral_budget(const SpectralBudget& budget) { spectral_budget_ = budget; }

    //! Takes finished background results; returns true if something visible changed.
    bool poll();
    //! Waits for every posted solve and job, then polls.
    void finish();
    //! Waits until the result of the last posted preview (or of a newer request) is published,
    //! then polls; at once if no preview was posted. Blocks without spinning, so a caller that
    //! times a preview (the bench) takes no core from the solve.
    void wait_preview();

    //! Positions to draw (the newest finished preview while dragging, else the document's).
    const MatrixXd& display_positions() const;
    //! The same as shared arrays with their normals (computed off the UI thread); null means
    //! the rest pose. A new result is a new pointer, so a renderer uploads on pointer change.
    std::shared_ptr<const MatrixXd> display_positions_shared() const;
    std::shared_ptr<const MatrixXd> display_normals_shared() const;
    //! Whether a drag preview is showing (positions differ from the document's).
    bool previewing() const { return preview_ != nullptr; }
    //! Background work still to arrive: solves, membranes, parameterizations, fields.
    bool busy() const { return outstanding_ > 0; }
    //! Counts every change of the timeline (execute, undo, redo): autosave and "unsaved" marks.
    uint64_t revision() const { return revision_; }

    //! The commands of the current timeline (what a saved session holds), each failed one
    //! with its "failed" reason; steps dropped from the undo history included.
    std::vector<CommandJson> commands() const;
    const DeformSettings& initial_settings() const { return initial_settings_; }
    const std::optional<CameraState>& initial_camera() const { return initial_camera_; }

    //! Failures of background work since the last call that were not recorded on their
    //! command beforehand ("" when none): what replay treats as an error.
    std::string take_error();
    //! The current state's problem of one kind of work ("" when none): the last failure of its
    //! kind that no later work of the same kind has replaced. Only that kind's next success
    //! clears it (a membrane that works leaves a failed deformation's problem standing);
    //! taking the document back to its rest pose clears the deformation's and the membrane's.
    std::string problem(ProblemKind kind) const;
    //! The first problem of the current state in ProblemKind order ("" when none): what the
    //! status bar, Info and Deformation panels show.
    std::string problem() const;
    //! Notices since the last call ("" when none): the oldest undo steps were dropped.
    std::string take_message();
    //! Screenshot commands executed since the last call, for the layer that owns GL.
    std::vector<ScreenshotCommand> take_screenshot_requests();

    //! Bytes the undo history holds (every state's own data, each shared array counted once).
    size_t history_bytes() const { return history_bytes_; }
    size_t history_budget() const { return history_budget_; }
    void set_history_budget(size_t bytes);
    //! Undo steps dropped so far for the budget.
    size_t dropped_steps() const { return dropped_commands_.size(); }

    SolveStatus solve_status() const { return solver_.status(); }
    //! Factorizations prepared so far (cache misses of the SolveService), for the Info panel.
    int prepare_count() const { return solver_.prepare_count(); }
    //! Fields computed so far (curvature, eigenvectors, ...), for the Info panel and tests.
    int field_computations() const { return field_computations_; }
    double last_prepare_ms() const { return last_prepare_ms_; }
    double last_solve_ms() const { return last_solve_ms_; }
    const std::vector<double>& last_energies() const { return last_energies_; }
    //! ‖L·V′ − δ‖ / ‖δ‖ of the last committed solve: how far the solution's Laplacian
    //! coordinates are from the rest pose's (the least-squares objective's data term).
    double last_residual() const { return last_residual_; }
    //! What answered the last committed solve, and how its structure was had.
    SolvePath last_path() const { return last_path_; }
    StructurePath last_structure() const { return last_structure_; }
    //! What answered every solve so far (SolveService::path_counts), previews and commits apart.
    SolvePathCounts solve_path_counts() const { return solver_.path_counts(); }
    //! Waits for the analysis the SolveService started when the mesh opened
    //! (SolveService::open); its seconds. For the bench and tests: nothing else waits for it.
    double wait_opened() { return solver_.wait_opened(); }

private:
    //! What background work fills: positions (solves, membranes), uvs, the field.
    enum Slot { kPose = 0, kUv = 1, kField = 2, kSlots = 3 };

    //! One state of the timeline. Only present_ holds its lists (anchors, groups, selection,
    //! ROI); a step of undo_ or redo_ holds `edge` instead, the delta to its neighbour towards
    //! the present (engine/edit/history_delta.h), so a step costs what its command changed.
    struct Entry {
        uint64_t id = 0;  // increases along the timeline (undo_, present_, redo_ reversed)
        Document doc;
        //! undo_: from this state to the next newer one; redo_: from the next older one to this.
        ListsDelta edge;
        std::optional<Command> command;  //!< none: the initial state
        size_t command_bytes = 0;
        //! Work this state waits for, per slot; shared with the states made while it ran.
        std::shared_ptr<PendingWork> work[kSlots];
        std::string problem[kProblemKinds];  //!< by ProblemKind
    };

    void start_work(const Command& command, const CommandEffects& effects);
    std::shared_ptr<PoseFuture> pose_now() const;
    void post_solve();
    void post_job(Slot slot, ProblemKind kind,
                  std::function<JobOutput(const Pose&, Progress*)> job);
    //! The progress of one piece of work of the present command: reports to the board, held
    //! for cancel_work(), cancelled at once when the command was recorded cancelled.
    std::shared_ptr<Progress> work_progress_for_present();
    void post_field();
    //! Hands a finished work's result to the states waiting for it; true if present_ changed.
    bool land(const PendingWork& work, const std::string& error,
              const std::function<void(Document&)>& apply);

    size_t timeline_size() const { return undo_.size() + 1 + redo_.size(); }
    Entry& at(size_t i);
    bool find_index(uint64_t id, size_t& index);
    void account(const Entry& e, int sign);
    //! Makes `next` (the newest undo or redo step) hold the document's lists and drops the
    //! preview; the caller then swaps it with the present.
    void step_to(Entry& next, bool forward);
    void enforce_budget();

    std::shared_ptr<ProgressBoard> board_;
    std::vector<std::weak_ptr<Progress>> cancellable_;
    SpectralBudget spectral_budget_ = default_spectral_budget();
    std::shared_ptr<const Mesh> rest_;
    std::shared_ptr<const MatrixXd> rest_positions_;  // rest_'s positions (aliasing)
    std::shared_ptr<RestPoses> rest_poses_;
    //! rest_'s face incidence for the normals of every solve result, built once here (the
    //! mesh's faces never change; another mesh is another Editor); used by the solve worker
    //! only, which its scratch requires.
    std::shared_ptr<VertexNormalsData> normals_data_;
    DeformSettings initial_settings_;
    std::optional<CameraState> initial_camera_;
    Entry present_;
    std::deque<Entry> undo_;
    std::vector<Entry> redo_;
    //! Commands of the steps dropped for the budget, packed: a long session stays small.
    PackedCommands dropped_commands_;
    uint64_t next_id_ = 0;
    std::unordered_map<uint64_t, std::shared_ptr<PendingWork>> commit_work_;
    size_t outstanding_ = 0;
    SolveService solver_;
    std::atomic<int> field_computations_{0};
    std::unique_ptr<JobRunner> jobs_;  // after what its jobs use: destroyed (joined) first
    std::shared_ptr<const MatrixXd> preview_, preview_normals_;
    uint64_t preview_seq_ = 0, shown_preview_seq_ = 0, preview_floor_ = 0;
    uint64_t last_posted_ = 0;
    uint64_t revision_ = 0;
    std::string error_, message_;
    std::vector<ScreenshotCommand> screenshots_;
    size_t history_bytes_ = 0, history_budget_ = kDefaultHistoryBudget;
    struct SharedArray {
        size_t bytes = 0;
        int refs = 0;
    };
    std::unordered_map<const void*, SharedArray> shared_;
    double last_prepare_ms_ = 0, last_solve_ms_ = 0;
    std::vector<double> last_energies_;
    double last_residual_ = std::numeric_limits<double>::quiet_NaN();
    SolvePath last_path_ = SolvePath::None;
    StructurePath last_structure_ = StructurePath::Cached;
};

}  // namespace lapedit
