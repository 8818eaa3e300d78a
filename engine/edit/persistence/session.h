#pragma once

//! \file Session files: the mesh reference, the settings and camera at the start, and the
//! ordered commands (docs/session-format.md). Saved atomically; loaded with every error named
//! (not JSON, wrong format, newer version, unknown command at index i, ...).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/edit/commands.h"
#include "engine/edit/persistence/packed_commands.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

inline constexpr const char* kSessionFormat = "lapedit-session";
inline constexpr int kSessionVersion = 1;

//! Which mesh file a session was recorded on.
struct MeshReference {
    std::string path;  //!< as written: relative paths are relative to the session file
    int vertices = 0;
    int faces = 0;
    std::string sha256;  //!< of the file's bytes; empty = not checked
};

struct Session {
    MeshReference mesh;
    DeformSettings settings;
    CameraState camera;
    bool has_camera = false;  //!< false: frame the mesh
    //! Packed: a session of millions of commands costs about its text, not a tree each.
    PackedCommands commands;
};

nlohmann::json session_to_json(const Session& session);

//! \throw InvalidInputException naming the field at fault: format, version (a newer one is
//! refused), settings, camera, commands[i] not an object or of unknown type.
Session session_from_json(const nlohmann::json& json);

class Editor;

//! The session an editor has recorded so far: its initial settings and camera and the
//! commands of its current timeline (what undo has not taken back), on the mesh `mesh`.
Session record_session(const Editor& editor, const MeshReference& mesh);

//! Writes the session through a temporary file and a rename.
void save_session(const Session& session, const std::string& path);

//! Reads the file with read_input_file() (a regular file of at most `max_bytes`) and
//! parse_json_bounded() (nesting at most kMaxJsonDepth deep); each command is packed as soon as
//! it is parsed, so no tree of the whole command list is ever built.
//! \throw IOException if the file cannot be read, is not a regular file, is too large, nests too
//! deep, is not JSON (with the parser's position) or holds a number beyond a double (1e999);
//! InvalidInputException as session_from_json (prefixed with the file name).
Session load_session(const std::string& path, std::uint64_t max_bytes = kDefaultMaxSessionBytes);

//! The mesh file a session refers to, resolved against the session file's directory.
std::string resolve_mesh_path(const Session& session, const std::string& session_path);

//! Checks that `mesh` (read from `mesh_path`) is the one the session was recorded on: vertex
//! and face counts, then the SHA-256 of the file unless `force`.
//! \throw InvalidInputException saying what differs (and that --force skips the hash check).
void check_session_mesh(const Session& session, const Mesh& mesh, const std::string& mesh_path,
                        bool force);

//! Applies every command to a scratch document without computing anything, so that a bad
//! command is found before anything changes.
//! \throw InvalidInputException "command i (type): ..." for the first bad one.
void validate_session_commands(const Session& session, const Mesh& mesh);

}  // namespace lapedit
