#pragma once

//! \file Commands: the only way the Document changes. A command is one of the structs of
//! engine/edit/command_types.h (docs/session-format.md lists every type); JSON is its form in a
//! session. apply_command checks a command against the mesh and the document and applies it to
//! a Document; the work it implies (a solve, a membrane, a parameterization, a field) is
//! returned as effects, for the Editor to run in the background.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/edit/command_types.h"
#include "engine/edit/deform_options.h"
#include "engine/edit/document.h"
#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! What applying a command asks the Editor to compute next.
struct CommandEffects {
    bool solve = false;  //!< positions must be solved for the current anchors
    bool reset_positions = false;
    bool membrane = false;      //!< run the membrane the command describes
    bool parameterize = false;  //!< run the parameterization the command describes
    bool field = false;         //!< the shown field must be recomputed
    bool screenshot = false;    //!< take the screenshot the command describes
    bool rest_changed = false;  //!< a new rest pose (the solver cache must see it)
    //! add_group without a matrix on a deformed shape: the map it fitted to the current
    //! positions (the Editor records it on the command, so a replay starts the same).
    std::optional<Affine34d> group_start;
};

//! The member a recorded command carries when its background work failed: the reason
//! (docs/session-format.md, "Failed commands").
inline constexpr const char* kFailedMember = "failed";

//! Validates `command` against `mesh` and `doc` (vertex ids in range, anchors and groups that
//! exist, the membrane's rule) and applies it to `doc`.
//! \throw InvalidInputException naming the command type and the argument at fault; `doc` is
//! then unchanged.
CommandEffects apply_command(const Mesh& mesh, const Command& command, Document& doc);
//! command_from_json, then the above: also refuses an unknown type, a missing, unknown or
//! mistyped argument, a NaN or a value out of range.
CommandEffects apply_command(const Mesh& mesh, const nlohmann::json& command, Document& doc);

//! What `doc` is set to show but has nothing for yet, one sentence each: the distortion field or
//! the uv view without uvs, the painted-function field with nothing painted. Valid states (a
//! later parameterize or paint_function fills them), so not errors: front ends say them as notes.
std::vector<std::string> unshown_requests(const Document& doc);

// settings_to_json / settings_from_json: engine/edit/deform_options.h.
nlohmann::json camera_to_json(const CameraState& camera);
CameraState camera_from_json(const nlohmann::json& json);

}  // namespace lapedit
