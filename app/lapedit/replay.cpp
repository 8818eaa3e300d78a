#include "app/lapedit/replay.h"

#include <chrono>
#include <filesystem>
#include <iostream>

#include "engine/edit/editor.h"
#include "engine/edit/session.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/field_io.h"
#include "engine/geometry/io.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

//! Replays one session into `dir`. Nothing is written unless every command succeeded.
void replay_one(const std::string& session_path, const fs::path& dir, bool force) {
    const Session session = load_session(session_path);
    const std::string mesh_path = resolve_mesh_path(session, session_path);
    Mesh mesh = read_mesh(mesh_path);
    check_session_mesh(session, mesh, mesh_path, force);
    validate_session_commands(session, mesh);

    Editor editor(mesh, session.settings);
    json report = {{"session", session_path}, {"mesh", mesh_path}, {"commands", json::array()}};
    const auto start = std::chrono::steady_clock::now();
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const auto t = std::chrono::steady_clock::now();
        editor.execute(session.commands[i]);
        editor.finish();
        const std::string error = editor.take_error();
        if (!error.empty()) {
            throw SolverException("replay: command " + std::to_string(i) + " (" +
                                  session.commands[i]["type"].get<std::string>() + "): " + error);
        }
        report["commands"].push_back({{"index", i},
                                      {"type", session.commands[i]["type"]},
                                      {"ms", ms_since(t)},
                                      {"prepare_ms", editor.last_prepare_ms()},
                                      {"solve_ms", editor.last_solve_ms()}});
    }
    report["total_ms"] = ms_since(start);
    const std::vector<Command> shots = editor.take_screenshot_requests();
    report["screenshots_requested"] = shots.size();

    fs::create_directories(dir);
    mesh.set_positions(editor.display_positions());
    write_mesh(mesh, (dir / "final.off").string());
    const Document& doc = editor.document();
    if (doc.field_values)
        write_vertex_function((dir / "field.txt").string(), *doc.field_values);
    if (doc.uv)
        write_uv((dir / "uv.txt").string(), *doc.uv);
    write_file_atomically((dir / "report.json").string(), report.dump(2) + "\n");
}

}  // namespace

int replay_main(const std::vector<std::string>& args) {
    std::vector<std::string> sessions;
    std::string out;
    bool force = false;
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--out" && i + 1 < args.size()) {
            out = args[++i];
        } else if (args[i] == "--force") {
            force = true;
        } else if (!args[i].empty() && args[i][0] == '-') {
            std::cerr << "lapedit replay: unknown option " << args[i] << "\n";
            return 2;
        } else {
            sessions.push_back(args[i]);
        }
    }
    if (sessions.empty() || out.empty()) {
        std::cerr << "usage: lapedit replay session.json [more.json ...] --out DIR [--force]\n";
        return 2;
    }
    int failures = 0;
    for (const std::string& s : sessions) {
        const fs::path dir =
            sessions.size() == 1 ? fs::path(out) : fs::path(out) / fs::path(s).stem();
        try {
            replay_one(s, dir, force);
            std::cout << "lapedit replay: " << s << " -> " << dir.string() << "\n";
        } catch (const Exception& e) {
            std::cerr << "lapedit replay: " << e.what() << "\n";
            ++failures;
        }
    }
    return failures ? 1 : 0;
}

}  // namespace lapedit
