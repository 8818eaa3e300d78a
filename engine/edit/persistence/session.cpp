#include "engine/edit/persistence/session.h"

#include <climits>
#include <filesystem>
#include <initializer_list>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

using nlohmann::json;

namespace {

//! Calls `fail` naming the first key of `object` that is not in `known`.
template <class Fail>
void refuse_unknown_keys(const json& object, std::initializer_list<const char*> known,
                         const char* what, const Fail& fail) {
    for (const auto& item : object.items()) {
        bool found = false;
        for (const char* k : known)
            found = found || item.key() == k;
        if (!found) {
            std::string list;
            for (const char* k : known)
                list += std::string(list.empty() ? "" : ", ") + k;
            fail(std::string("unknown ") + what + " \"" + item.key() + "\" (known: " + list + ")");
        }
    }
}

}  // namespace

json session_to_json(const Session& s) {
    json j;
    j["format"] = kSessionFormat;
    j["version"] = kSessionVersion;
    j["mesh"] = {{"path", s.mesh.path},
                 {"vertices", s.mesh.vertices},
                 {"faces", s.mesh.faces},
                 {"sha256", s.mesh.sha256}};
    j["settings"] = settings_to_json(s.settings);
    if (s.has_camera)
        j["camera"] = camera_to_json(s.camera);
    j["commands"] = to_json_array(s.commands);
    return j;
}

namespace {

//! The session in `j`; its commands are `j["commands"]`, or `packed` when the loader took them
//! out while parsing (then `j["commands"]` is an empty array).
Session session_from_parts(const json& j, PackedCommands* packed) {
    auto fail = [](const std::string& what) { throw InvalidInputException("session: " + what); };
    if (!j.is_object())
        fail("the top level must be a JSON object");
    if (!j.contains("format") || j["format"] != kSessionFormat) {
        fail(std::string("\"format\" must be \"") + kSessionFormat + "\"");
    }
    if (!j.contains("version"))
        fail("\"version\" must be an integer");
    int version = 0;
    try {
        version = json_int(j["version"], "version", INT_MIN, INT_MAX);
    } catch (const InvalidInputException& e) {
        fail(e.what());
    }
    if (version > kSessionVersion) {
        fail("version " + std::to_string(version) + " is newer than this lapedit reads (" +
             std::to_string(kSessionVersion) + "); update lapedit");
    }
    if (version < 1)
        fail("version " + std::to_string(version) + " is not a valid version");
    // A misspelt key ("setings") would otherwise be ignored and the session run with defaults.
    refuse_unknown_keys(
        j, {"format", "version", "mesh", "settings", "camera", "commands", "description"},
        "top-level key", fail);
    Session s;
    if (!j.contains("mesh") || !j["mesh"].is_object())
        fail("\"mesh\" must be an object");
    const json& m = j["mesh"];
    refuse_unknown_keys(m, {"path", "vertices", "faces", "sha256"}, "key of \"mesh\"", fail);
    if (!m.contains("path") || !m["path"].is_string() || m["path"].get<std::string>().empty()) {
        fail("\"mesh.path\" must be a non-empty string");
    }
    s.mesh.path = m["path"].get<std::string>();
    // 0 (or absent) = not checked; a mesh has at most INT_MAX vertices and faces.
    try {
        if (m.contains("vertices"))
            s.mesh.vertices = json_int(m["vertices"], "mesh.vertices", 0, INT_MAX);
        if (m.contains("faces"))
            s.mesh.faces = json_int(m["faces"], "mesh.faces", 0, INT_MAX);
    } catch (const InvalidInputException& e) {
        fail(e.what());
    }
    if (m.contains("sha256") && !m["sha256"].is_string())
        fail("\"mesh.sha256\" must be a string");
    s.mesh.sha256 = m.value("sha256", std::string());
    try {
        if (j.contains("settings"))
            s.settings = settings_from_json(j["settings"]);
        if (j.contains("camera")) {
            s.camera = camera_from_json(j["camera"]);
            s.has_camera = true;
        }
    } catch (const InvalidInputException& e) {
        fail(e.what());
    }
    if (!j.contains("commands") || !j["commands"].is_array())
        fail("\"commands\" must be an array");
    const auto& types = command_types();
    const auto check = [&](size_t i, const json& c) {
        if (!c.is_object() || !c.contains("type") || !c["type"].is_string()) {
            fail("command " + std::to_string(i) + " must be an object with a \"type\"");
        }
        const std::string& type = c["type"].get_ref<const std::string&>();
        if (std::find(types.begin(), types.end(), type) == types.end()) {
            fail("command " + std::to_string(i) + " has unknown type \"" + type + "\"");
        }
    };
    if (packed) {
        for (size_t i = 0; i < packed->size(); ++i)
            check(i, (*packed)[i]);
        s.commands = std::move(*packed);
    } else {
        for (size_t i = 0; i < j["commands"].size(); ++i) {
            check(i, j["commands"][i]);
            s.commands.push_back(j["commands"][i]);
        }
    }
    return s;
}

}  // namespace

Session session_from_json(const json& j) {
    return session_from_parts(j, nullptr);
}

void save_session(const Session& session, const std::string& path) {
    write_file_atomically(path, session_to_json(session).dump(2) + "\n");
}

Session load_session(const std::string& path, std::uint64_t max_bytes) {
    // Each element of the top-level "commands" array is packed when its parse ends and dropped
    // from the tree: parsing costs one command's tree at a time, not one per command.
    PackedCommands packed;
    bool in_commands = false, commands_seen = false;
    std::string key;  // the last top-level key
    const json::parser_callback_t pack = [&](int depth, json::parse_event_t event, json& parsed) {
        using E = json::parse_event_t;
        if (depth == 1 && event == E::key) {
            key = parsed.get<std::string>();
            if (key == "commands" && commands_seen) {
                throw InvalidInputException(path + ": session: \"commands\" appears twice");
            }
            commands_seen = commands_seen || key == "commands";
        } else if (depth == 1 && event == E::array_start) {
            in_commands = key == "commands";
        } else if (depth == 1 && event == E::array_end) {
            in_commands = false;
        } else if (in_commands && depth == 2 &&
                   (event == E::object_end || event == E::array_end || event == E::value)) {
            packed.push_back(parsed);
            return false;
        }
        return true;
    };
    // Regular files of a bounded size and depth only: nothing recursive sees a deeper tree.
    json j;
    {
        const std::string text = read_input_file(path, "load_session", max_bytes);
        j = parse_json_bounded(text, "load_session", path, kMaxJsonDepth, pack);
    }
    try {
        return session_from_parts(j, j.is_object() ? &packed : nullptr);
    } catch (const InvalidInputException& e) {
        throw InvalidInputException(path + ": " + e.what());
    }
}

std::string resolve_mesh_path(const Session& session, const std::string& session_path) {
    const std::filesystem::path mesh(session.mesh.path);
    if (mesh.is_absolute())
        return mesh.string();
    return (std::filesystem::path(session_path).parent_path() / mesh).lexically_normal().string();
}

void check_session_mesh(const Session& session, const Mesh& mesh, const std::string& mesh_path,
                        bool force) {
    const MeshReference& ref = session.mesh;
    if ((ref.vertices && ref.vertices != mesh.num_vertices()) ||
        (ref.faces && ref.faces != mesh.num_faces())) {
        throw InvalidInputException(
            "session: the session was recorded on a mesh of " + std::to_string(ref.vertices) +
            " vertices and " + std::to_string(ref.faces) + " faces, but " + mesh_path + " has " +
            std::to_string(mesh.num_vertices()) + " and " + std::to_string(mesh.num_faces()));
    }
    if (!force && !ref.sha256.empty()) {
        const std::string actual = sha256_file(mesh_path);
        if (actual != ref.sha256) {
            throw InvalidInputException("session: " + mesh_path +
                                        " differs from the mesh the session was recorded on "
                                        "(SHA-256 " +
                                        actual + ", expected " + ref.sha256 +
                                        "); use --force to replay anyway");
        }
    }
}

void validate_session_commands(const Session& session, const Mesh& mesh) {
    Document doc;
    doc.deform = session.settings;
    for (size_t i = 0; i < session.commands.size(); ++i) {
        try {
            apply_command(mesh, session.commands[i], doc);
        } catch (const InvalidInputException& e) {
            throw InvalidInputException("command " + std::to_string(i) + ": " + e.what());
        }
    }
}

Session record_session(const Editor& editor, const MeshReference& mesh) {
    Session s;
    s.mesh = mesh;
    s.settings = editor.initial_settings();
    if (editor.initial_camera()) {
        s.camera = *editor.initial_camera();
        s.has_camera = true;
    }
    s.commands = editor.commands();
    return s;
}

}  // namespace lapedit
