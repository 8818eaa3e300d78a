#include "engine/edit/session.h"

#include <climits>
#include <filesystem>

#include "engine/edit/editor.h"
#include "engine/edit/json_read.h"
#include "engine/edit/sha256.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"

namespace lapedit {

using nlohmann::json;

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
    j["commands"] = s.commands;
    return j;
}

Session session_from_json(const json& j) {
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
    Session s;
    if (!j.contains("mesh") || !j["mesh"].is_object())
        fail("\"mesh\" must be an object");
    const json& m = j["mesh"];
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
    for (size_t i = 0; i < j["commands"].size(); ++i) {
        const json& c = j["commands"][i];
        if (!c.is_object() || !c.contains("type") || !c["type"].is_string()) {
            fail("command " + std::to_string(i) + " must be an object with a \"type\"");
        }
        const std::string type = c["type"].get<std::string>();
        if (std::find(types.begin(), types.end(), type) == types.end()) {
            fail("command " + std::to_string(i) + " has unknown type \"" + type + "\"");
        }
        s.commands.push_back(c);
    }
    return s;
}

void save_session(const Session& session, const std::string& path) {
    write_file_atomically(path, session_to_json(session).dump(2) + "\n");
}

Session load_session(const std::string& path, std::uint64_t max_bytes) {
    // Regular files of a bounded size and depth only: nothing recursive sees a deeper tree.
    const json j =
        parse_json_bounded(read_input_file(path, "load_session", max_bytes), "load_session", path);
    try {
        return session_from_json(j);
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
