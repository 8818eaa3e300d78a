#pragma once

//! \file The Editor: the document, its undo history and its background work, behind one
//! object that the UI, `lapedit replay` and the tests drive the same way.
//!
//! execute() validates and applies a Command, records it (undo, session) and starts what it
//! implies in the background: deformation solves on the SolveService thread, membranes,
//! parameterizations and fields on a job thread. poll() (once per frame) takes finished
//! results into the document without waiting; finish() waits for all of them (replay).

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/edit/commands.h"
#include "engine/edit/session.h"
#include "engine/edit/solve_service.h"

namespace lapedit {

class JobRunner;

class Editor {
public:
    //! \param settings the deformation settings at the start (a session's "settings").
    //! \param camera the camera at the start (a session's "camera"); unset = frame the mesh.
    Editor(Mesh rest, DeformSettings settings = {}, std::optional<CameraState> camera = {});
    ~Editor();
    Editor(const Editor&) = delete;
    Editor& operator=(const Editor&) = delete;

    const Mesh& rest() const { return *rest_; }
    const Document& document() const { return present_.doc; }

    //! \throw InvalidInputException (from apply_command); nothing changes then.
    void execute(const Command& command);

    bool can_undo() const { return !undo_.empty(); }
    bool can_redo() const { return !redo_.empty(); }
    bool undo();
    bool redo();

    //! Solves for `vertex`'s anchor at `target` without committing (a drag in progress).
    void preview_move(int vertex, const Vector3d& target);

    //! Takes finished background results; returns true if something visible changed.
    bool poll();
    //! Waits for every posted solve and job, then polls.
    void finish();

    //! Positions to draw (the newest preview while dragging, else the document's).
    const MatrixXd& display_positions() const;
    //! The same as shared arrays with their normals (computed off the UI thread); null means
    //! the rest pose. A new result is a new pointer, so a renderer uploads on pointer change.
    std::shared_ptr<const MatrixXd> display_positions_shared() const;
    std::shared_ptr<const MatrixXd> display_normals_shared() const;
    //! Whether a drag preview is showing (positions differ from the document's).
    bool previewing() const { return preview_ != nullptr; }
    //! Background work still to arrive: solves, membranes, parameterizations, fields.
    bool busy() const;
    //! Counts every change of the timeline (execute, undo, redo): autosave and "unsaved" marks.
    uint64_t revision() const { return revision_; }

    //! The commands of the current timeline (what a saved session holds).
    std::vector<Command> commands() const;
    const DeformSettings& initial_settings() const { return initial_settings_; }
    const std::optional<CameraState>& initial_camera() const { return initial_camera_; }

    //! Errors of background work since the last call ("" when none).
    std::string take_error();
    //! Screenshot commands executed since the last call, for the layer that owns GL.
    std::vector<Command> take_screenshot_requests();

    SolveStatus solve_status() const { return solver_.status(); }
    //! Factorizations prepared so far (cache misses of the SolveService), for the Info panel.
    int prepare_count() const { return solver_.prepare_count(); }
    double last_prepare_ms() const { return last_prepare_ms_; }
    double last_solve_ms() const { return last_solve_ms_; }
    const std::vector<double>& last_energies() const { return last_energies_; }
    //! ‖L·V′ − δ‖ / ‖δ‖ of the last committed solve: how far the solution's Laplacian
    //! coordinates are from the rest pose's (the least-squares objective's data term).
    double last_residual() const { return last_residual_; }

private:
    struct Entry {
        Document doc;
        Command command;
        uint64_t solve_seq = 0;  // pending commit solve for this state
        uint64_t job_seq = 0;    // pending job (membrane, parameterization)
        uint64_t field_seq = 0;  // pending field computation
    };

    void start_work(const Command& command, const CommandEffects& effects);
    void post_field();
    std::vector<Entry*> pending_entries(uint64_t Entry::*member, uint64_t seq);

    std::shared_ptr<const Mesh> rest_;
    DeformSettings initial_settings_;
    std::optional<CameraState> initial_camera_;
    Entry present_;
    std::vector<Entry> undo_, redo_;
    SolveService solver_;
    std::unique_ptr<JobRunner> jobs_;
    std::shared_ptr<const MatrixXd> preview_, preview_normals_;
    uint64_t preview_seq_ = 0;
    uint64_t last_posted_ = 0;
    uint64_t revision_ = 0;
    std::string error_;
    std::vector<Command> screenshots_;
    double last_prepare_ms_ = 0, last_solve_ms_ = 0;
    std::vector<double> last_energies_;
    double last_residual_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace lapedit
