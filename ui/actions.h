#pragma once

//! \file What the UI asks for in one frame. Panels and tools only fill this; the app executes
//! it after the frame is built (commands through Editor::execute, files through the session
//! code), so no panel touches a solver, a file or GL.

#include <optional>
#include <string>
#include <vector>

#include "engine/edit/commands.h"

namespace lapedit::ui {

//! A drag in progress: solve for this anchor at this target without committing, and for the
//! selected anchors dragged with it (`others`, at `other_targets`; empty for a single anchor).
struct PreviewMove {
    int vertex = -1;
    Vector3d target = Vector3d::Zero();
    std::vector<int> others;
    std::vector<Vector3d> other_targets;
};

//! A gizmo transform in progress: solve with the group (its id) mapped by `affine`.
struct PreviewGroup {
    int group = -1;
    Affine34d affine = Affine34d::Identity();
};

struct UiActions {
    //! Executed in order; each becomes one undo step and one entry of the session.
    std::vector<Command> commands;
    std::optional<PreviewMove> preview;
    std::optional<PreviewGroup> preview_group;
    //! A gizmo transform was cancelled: show the document's positions again.
    bool cancel_preview = false;
    bool undo = false;
    bool redo = false;
    //! Steps to walk the undo history (the Undo History window): < 0 undo, > 0 redo.
    int history_steps = 0;
    //! Cancel the background work in flight (the progress line's Cancel button).
    bool cancel_work = false;

    //! Replace the mesh (a new, empty session). With unsaved edits the app opens it only as an
    //! answer to the replace question (discard_edits, or after save_session succeeded).
    std::optional<std::string> open_mesh;
    std::optional<std::string> save_mesh;  //!< write the displayed positions
    //! Load and replay a session (undo intact); with unsaved edits as open_mesh.
    std::optional<std::string> open_session;
    //! Write the session atomically (before any open or quit of the same frame).
    std::optional<std::string> save_session;
    //! Write a screenshot of the scene (no panels) to this PNG path, and mark it in the
    //! session with a `screenshot` command.
    std::optional<std::string> screenshot;
    bool restore_recovery = false;  //!< accept the offered recovery file
    bool discard_recovery = false;  //!< decline it (the file is removed)
    bool quit = false;
    //! With quit, open_mesh or open_session: the unsaved edits are thrown away (no recovery
    //! file is left for them).
    bool discard_edits = false;

    //! Shorthand for commands.push_back.
    void emit(Command command) { commands.push_back(std::move(command)); }
    //! Emits `command` when there is one (a helper that may find nothing to do).
    void emit_if(std::optional<Command> command) {
        if (command)
            commands.push_back(std::move(*command));
    }
};

}  // namespace lapedit::ui
