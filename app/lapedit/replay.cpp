// `lapedit replay`'s run: each session through an Editor, command by command, into its staged
// output (replay_output), its images (replay_shots) and report.json (replay_report).
#include "app/lapedit/replay.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/lapedit/replay_output.h"
#include "app/lapedit/replay_report.h"
#include "app/lapedit/replay_shots.h"
#include "engine/edit/editor.h"
#include "engine/edit/persistence/session.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/render/image.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

//! Prints what a long command is doing, once a second from its first second on:
//! "lapedit replay: s.json: command 3 (move_anchor): solving 12.0 s (arap: iteration 120 of
//! 10000)". One thread for the whole session; a short command prints nothing.
class CommandTicker {
public:
    CommandTicker(const Editor& editor, std::string session)
        : editor_(editor), session_(std::move(session)), thread_([this] { run(); }) {}
    ~CommandTicker() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        thread_.join();
    }
    void start(size_t index, const std::string& type) {
        std::lock_guard lock(mutex_);
        index_ = index;
        type_ = type;
        since_ = std::chrono::steady_clock::now();
        running_ = true;
    }
    void stop() {
        std::lock_guard lock(mutex_);
        running_ = false;
    }

private:
    void run() {
        std::unique_lock lock(mutex_);
        while (!stop_) {
            wake_.wait_for(lock, std::chrono::seconds(1));
            const double seconds = ms_since(since_) / 1000;
            if (stop_ || !running_ || seconds < 1)
                continue;
            const SolveStatus status = editor_.solve_status();
            const char* phase = status.phase == SolveStatus::Phase::Preparing ? "factoring"
                                : status.phase == SolveStatus::Phase::Solving ? "solving"
                                                                              : "running";
            char elapsed[32];
            std::snprintf(elapsed, sizeof elapsed, " %.1f s", seconds);
            std::string line = "lapedit replay: " + session_ + ": command " +
                               std::to_string(index_) + " (" + type_ + "): " + phase + elapsed;
            if (const std::string work = editor_.work_progress(); !work.empty())
                line += " (" + work + ")";
            std::cout << line << std::endl;
        }
    }

    const Editor& editor_;
    const std::string session_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false, running_ = false;
    size_t index_ = 0;
    std::string type_;
    std::chrono::steady_clock::time_point since_{};
    std::thread thread_;  // last: starts once the rest is built
};

//! Replays one session into `dir`. Nothing appears in `dir` unless every command succeeded
//! and every file was written, and nothing there is replaced that replay does not own
//! (OutputOwnership); `batch` are the session files of the whole run (inputs too).
//! \return the number of images written.
int replay_one(const std::string& session_path, const fs::path& dir, const ReplayOptions& options,
               ShotRenderer& renderer, const std::vector<std::string>& batch) {
    const Session session = load_session(session_path, options.max_session_bytes);
    const std::string mesh_path = resolve_mesh_path(session, session_path);
    Mesh mesh = read_mesh(mesh_path, options.max_mesh_bytes);
    check_session_mesh(session, mesh, mesh_path, options.force);
    validate_session_commands(session, mesh);
    const bool images = options.screenshots != ReplayScreenshots::None;
    ScreenshotPlan plan;
    if (images)
        plan = check_screenshot_names(session, options);

    // What DIR holds under the names this replay surely writes is checked now, before anything
    // is computed; field.txt and uv.txt (written if the session ends with them) before commit.
    std::vector<ReplayInput> inputs = {{"the session file", session_path},
                                       {"the session's mesh", mesh_path}};
    for (const std::string& other : batch) {
        if (other != session_path)
            inputs.push_back({"the session file " + other + " of this batch", other});
    }
    const fs::path out_dir = output_dir(dir);
    OutputOwnership ownership(out_dir, std::move(inputs), options.overwrite);
    for (const char* name : {"final.off", "report.json", kManifestName})
        ownership.check(name);
    if (images) {
        ownership.check("final.png");
        for (const auto& [name, where] : plan.where)
            ownership.check(name, where);
        if (options.screenshots == ReplayScreenshots::Every)
            ownership.check("shots");
        // Every image mode writes final.png: find out now, not after the replay, if GL works.
        renderer.prepare(options.width, options.height);
    }
    std::map<std::string, Image> kept;  // screenshots a later `beside` shows

    // The session's starting settings and camera, as the editor takes them when it opens it.
    std::optional<CameraState> camera;
    if (session.has_camera)
        camera = session.camera;
    Editor editor(mesh, session.settings, camera);
    // Replay never undoes: an undo history would only hold memory (up to its budget).
    editor.set_history_budget(0);
    editor.set_spectral_budget(options.spectral_budget);
    CommandTicker ticker(editor, session_path);
    const SessionScope scope{renderer};
    StagedOutput out(out_dir);
    // The report's per-command entries go to a staged file as they happen, not into a tree
    // that a session of millions of commands would make larger than the session itself.
    CommandLog command_log(out.path(kCommandLogName));
    json report = {{"session", session_path},
                   {"mesh", mesh_path},
                   {"screenshot_mode", to_string(options.screenshots)},
                   {"size", {options.width, options.height}},
                   {"screenshots", json::array()}};
    const auto note = [&](const std::string& text) {
        report["notes"].push_back(text);
        std::cout << "lapedit replay: " << session_path << ": note: " << text << "\n";
    };
    for (const std::string& text : mesh_notes(mesh))
        note(text);
    const auto start = std::chrono::steady_clock::now();
    const size_t n = session.commands.size();
    std::vector<std::string> unshown;  // what the state asks to show and cannot, so far
    for (size_t i = 0; i < n; ++i) {
        const CommandJson& command = session.commands[i];
        const std::string type = command["type"].get<std::string>();
        const auto t = std::chrono::steady_clock::now();
        const SolvePathCounts paths_before = editor.solve_path_counts();
        ticker.start(i, type);
        editor.execute(command);
        editor.finish();
        const std::string error = editor.take_error();
        if (!error.empty())
            throw SolverException("replay: command " + std::to_string(i) + " (" + type +
                                  "): " + error);
        json entry = {{"index", i},
                      {"type", type},
                      {"ms", ms_since(t)},
                      {"prepare_ms", editor.last_prepare_ms()},
                      {"solve_ms", editor.last_solve_ms()}};
        // What answered this command's solves (none: the command solved nothing).
        const SolvePathCounts paths = editor.solve_path_counts() - paths_before;
        const json solved = solve_path_json(paths);
        if (!solved["commits"].empty()) {
            entry["solve_path"] = solved["commits"];
            entry["structure_path"] = solved["commit_structures"];
        }
        command_log.add(entry);
        // Said once, by the command that asked for it (a later command may provide it).
        const std::vector<std::string> now = unshown_requests(editor.document());
        for (const std::string& what : now) {
            if (std::find(unshown.begin(), unshown.end(), what) == unshown.end())
                note("command " + std::to_string(i) + " (" + type + "): " + what);
        }
        unshown = now;
        // The state right after this command: later commands must not show in its image.
        for (const ScreenshotCommand& shot : editor.take_screenshot_requests()) {
            if (!images)
                continue;
            const std::string& name = shot.name;
            const std::string beside = shot.beside.value_or("");
            const Image* left = beside.empty() ? nullptr : &kept.at(beside);
            Image image =
                write_shot(renderer, editor, out, name, shot.width.value_or(options.width),
                           shot.height.value_or(options.height), i, report, left);
            if (!beside.empty() && plan.kept.at(beside) == i)
                kept.erase(beside);  // its last `beside`
            if (plan.kept.count(name))
                kept.emplace(name, std::move(image));
        }
        if (options.screenshots == ReplayScreenshots::Every) {
            write_shot(renderer, editor, out, every_shot_name(i, n, type), options.width,
                       options.height, i, report);
        }
        ticker.stop();  // (a large screenshot is part of its command's time)
    }
    if (images) {
        write_shot(renderer, editor, out, "final.png", options.width, options.height, nullptr,
                   report);
        report["gl"] = renderer.description();
        report["gl_setup_ms"] = renderer.setup_ms();
    }
    report["total_ms"] = ms_since(start);
    report["solve_paths"] = solve_path_json(editor.solve_path_counts());

    mesh.set_positions(editor.display_positions());
    write_mesh(mesh, out.path("final.off"));
    const Document& doc = editor.document();
    if (doc.field_values)
        write_vertex_function(out.path("field.txt"), *doc.field_values,
                              doc.field.kind == FieldKind::Function && !doc.field.interpolate);
    if (doc.uv)
        write_uv(out.path("uv.txt"), *doc.uv);
    // Every name once more, as DIR is now: nothing in it has changed yet.
    ownership.recheck();
    for (const char* name : {"report.json", kManifestName})
        ownership.check(name);
    for (const fs::path& name : out.names()) {
        const auto where = plan.where.find(name.string());
        ownership.check(name.string(), where == plan.where.end() ? "" : where->second);
    }
    for (const std::string& name : ownership.replaced()) {
        note("replaced " + (out_dir / name).string() +
             ", which replay did not write (--overwrite)");
    }
    command_log.write_report(report, out.path("report.json"));
    write_file_atomically(out.path(kManifestName),
                          ownership.manifest_text(out.staging(), out.names()));
    out.commit();
    return static_cast<int>(report["screenshots"].size());
}

}  // namespace

int replay_sessions(const std::vector<std::string>& sessions, const ReplayOptions& options) {
    ShotRenderer renderer;
    int failures = 0;
    const std::vector<std::string> dirs = replay_output_dirs(sessions, options.out);
    for (size_t i = 0; i < sessions.size(); ++i) {
        const std::string& s = sessions[i];
        const fs::path dir = dirs[i];
        // Every failure is this session's: it is named, and the batch goes on.
        try {
            const int written = replay_one(s, dir, options, renderer, sessions);
            std::cout << "lapedit replay: " << s << " -> " << dir.string() << "\n";
            if (options.screenshots != ReplayScreenshots::None)
                std::cout << "wrote " << written << " screenshots to " << dir.string() << "\n";
        } catch (const Exception& e) {
            std::cerr << "lapedit replay: " << s << ": " << e.what() << "\n";
            ++failures;
        } catch (const fs::filesystem_error& e) {
            std::cerr << "lapedit replay: " << s << ": cannot write " << dir.string() << ": "
                      << e.what() << "\n";
            ++failures;
        } catch (const std::bad_alloc&) {
            std::cerr << "lapedit replay: " << s << ": out of memory\n";
            ++failures;
        } catch (const std::exception& e) {
            std::cerr << "lapedit replay: " << s << ": " << e.what() << "\n";
            ++failures;
        }
    }
    return failures ? 1 : 0;
}

}  // namespace lapedit
