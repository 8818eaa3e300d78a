#include "app/lapedit/replay.h"

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <signal.h>
#include <unistd.h>

#include "engine/edit/editor.h"
#include "engine/edit/session.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/field_io.h"
#include "engine/geometry/io.h"
#include "engine/geometry/laplacian.h"
#include "engine/render/image.h"

#ifdef LAPEDIT_HAVE_SCENE
#include "engine/edit/scene/document_scene.h"
#include "engine/render/context.h"
#include "engine/render/render_error.h"
#include "engine/render/renderer.h"
#endif

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;
constexpr const char* kSizeExpected = "expected WxH with W and H in [16, 8192], e.g. 800x600";
// Files replay itself writes into DIR: a screenshot may not take their names.
const std::set<std::string> kReservedNames = {"final.off", "final.png",   "field.txt",
                                              "uv.txt",    "report.json", "shots"};

#ifdef LAPEDIT_HAVE_SCENE
constexpr bool kHaveRenderer = true;
#else
constexpr bool kHaveRenderer = false;
#endif

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

const char* to_string(ReplayScreenshots mode) {
    switch (mode) {
        case ReplayScreenshots::None:
            return "none";
        case ReplayScreenshots::Marked:
            return "marked";
        case ReplayScreenshots::Every:
            return "every";
    }
    return "?";
}

//! The GL side of replay, shared by every session of a batch: one headless context and one
//! Renderer, made on the first image, so `--screenshots none` never touches GL.
class ShotRenderer {
public:
    //! Makes the context and the renderer if there are none yet (so their setup is not
    //! counted in the first image's time).
    void prepare(int width, int height) {
#ifdef LAPEDIT_HAVE_SCENE
        make_context(width, height);
#else
        render_unavailable();
#endif
    }

    //! The image of `editor`'s document now, as the editor window would draw it.
    Image render(const Editor& editor, int width, int height) {
#ifdef LAPEDIT_HAVE_SCENE
        make_context(width, height);
        if (!scene_ || scene_editor_ != &editor) {
            scene_ = std::make_unique<DocumentScene>(editor, *renderer_);
            scene_editor_ = &editor;
        }
        return render_document(*scene_, *renderer_, width, height);
#else
        (void)editor, (void)width, (void)height;
        render_unavailable();
#endif
    }

    //! Drops the scene bound to a session's Editor (before that Editor goes away).
    void end_session() {
#ifdef LAPEDIT_HAVE_SCENE
        scene_.reset();
        scene_editor_ = nullptr;
#endif
    }

    //! GL_VERSION / GL_RENDERER once a context exists, else "".
    const std::string& description() const {
        return description_;
    }
    //! Milliseconds it took to make the context and the renderer (0 before).
    double setup_ms() const {
        return setup_ms_;
    }

private:
    std::string description_;
    double setup_ms_ = 0;
#ifndef LAPEDIT_HAVE_SCENE
    [[noreturn]] static void render_unavailable() {
        throw InvalidInputException(
            "replay: this lapedit was built without the render engine (LAPEDIT_BUILD_GUI=OFF) "
            "and cannot write screenshots; use --screenshots none");
    }
#else
    void make_context(int width, int height) {
        if (context_)
            return;
        // A failure is remembered: the next session of a batch reports it without retrying.
        if (!error_.empty())
            throw RenderException(error_);
        const auto start = std::chrono::steady_clock::now();
        try {
            context_ = create_headless_context(width, height);
            renderer_ = std::make_unique<Renderer>();
            description_ = context_->description();
            setup_ms_ = ms_since(start);
        } catch (const Exception& e) {
            renderer_.reset();
            context_.reset();
            error_ = std::string("replay: cannot render screenshots: ") + e.what() +
                     " (--screenshots none replays without images)";
            throw RenderException(error_);
        }
    }

    // Destroyed in reverse: the scene, then the renderer while its context still exists.
    std::unique_ptr<RenderContext> context_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<DocumentScene> scene_;
    const Editor* scene_editor_ = nullptr;
    std::string error_;
#endif
};

//! Unbinds the renderer from a session's Editor however the session ends.
struct SessionScope {
    ShotRenderer& renderer;
    ~SessionScope() { renderer.end_session(); }
};

//! One session's output files, written into a hidden staging directory and moved into DIR
//! only by commit(): a session that fails leaves DIR as it was (the staging directory is
//! removed). Staging sits inside DIR when DIR exists, else next to it, so that every move is
//! a rename within one file system. Staging folders that a killed replay left behind (their
//! pid is gone) are removed on the way.
class StagedOutput {
public:
    explicit StagedOutput(const fs::path& dir) {
        dir_ = fs::absolute(dir).lexically_normal();
        if (!dir_.has_filename())
            dir_ = dir_.parent_path();  // "out/" -> "out"
        const std::string tag = ".replay-" + std::to_string(::getpid());
        if (fs::is_directory(dir_)) {
            remove_stale(dir_, "");
            staging_ = dir_ / tag;
            into_existing_ = true;
        } else {
            if (fs::exists(dir_)) {
                throw IOException("replay: --out " + dir_.string() +
                                  " exists and is not a directory");
            }
            fs::create_directories(dir_.parent_path());
            std::string hidden = ".";  // (built in steps: GCC 12 warns falsely on "." + string)
            hidden += dir_.filename().string();
            remove_stale(dir_.parent_path(), hidden);
            hidden += tag;
            staging_ = dir_.parent_path() / hidden;
        }
        fs::remove_all(staging_);
        fs::create_directories(staging_);
    }
    ~StagedOutput() {
        if (!committed_) {
            std::error_code ignored;
            fs::remove_all(staging_, ignored);
        }
    }
    StagedOutput(const StagedOutput&) = delete;
    StagedOutput& operator=(const StagedOutput&) = delete;

    //! Where to write `relative` (e.g. "shots/001_add_anchor.png") now; its folder exists.
    std::string path(const std::string& relative) const {
        const fs::path p = staging_ / relative;
        fs::create_directories(p.parent_path());
        return p.string();
    }

    //! Moves every staged file into DIR; a staged folder (shots/) replaces DIR's. All or
    //! nothing: what DIR held under those names is first moved aside into the staging folder,
    //! and put back if a move fails.
    void commit() {
        if (!into_existing_) {
            fs::rename(staging_, dir_);
            committed_ = true;
            return;
        }
        const fs::path old = staging_ / ".previous";
        fs::create_directories(old);
        std::vector<fs::path> names, moved_aside, moved_in;
        for (const fs::directory_entry& e : fs::directory_iterator(staging_)) {
            if (e.path() != old)
                names.push_back(e.path().filename());
        }
        try {
            for (const fs::path& name : names) {
                if (fs::symlink_status(dir_ / name).type() != fs::file_type::not_found) {
                    fs::rename(dir_ / name, old / name);
                    moved_aside.push_back(name);
                }
                fs::rename(staging_ / name, dir_ / name);
                moved_in.push_back(name);
            }
        } catch (const fs::filesystem_error&) {
            std::error_code ignored;
            for (const fs::path& name : moved_in)
                fs::rename(dir_ / name, staging_ / name, ignored);
            for (const fs::path& name : moved_aside)
                fs::rename(old / name, dir_ / name, ignored);
            throw;
        }
        committed_ = true;
        std::error_code ignored;
        fs::remove_all(staging_, ignored);
    }

private:
    // Removes `<prefix>.replay-<pid>` folders in `parent` whose replay is no longer running.
    static void remove_stale(const fs::path& parent, const std::string& prefix) {
        const std::string marker = prefix + ".replay-";
        std::error_code ec;
        for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string name = it->path().filename().string();
            if (name.rfind(marker, 0) != 0)
                continue;
            const std::string digits = name.substr(marker.size());
            if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
                digits.size() > 9)
                continue;
            const int pid = std::stoi(digits);
            if (pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) {
                std::error_code ignored;
                fs::remove_all(it->path(), ignored);
            }
        }
    }

    fs::path dir_, staging_;
    bool into_existing_ = false;
    bool committed_ = false;
};

//! Checks the names of the session's screenshots before anything runs: a duplicate would
//! overwrite an earlier image, a reserved name one of replay's own files; a `beside` must name an
//! earlier screenshot of the same height. \return the names some later `beside` needs kept.
std::set<std::string> check_screenshot_names(const Session& session, const ReplayOptions& options) {
    std::map<std::string, int> heights;  // earlier screenshots
    std::set<std::string> kept;
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const Command& c = session.commands[i];
        if (c["type"] != "screenshot")
            continue;
        const std::string name = c["name"].get<std::string>();
        const std::string where = "replay: command " + std::to_string(i) + " (screenshot): ";
        if (kReservedNames.count(name))
            throw InvalidInputException(where + "\"" + name + "\" is a name replay writes itself");
        const int height = c.value("height", options.height);
        if (c.contains("beside")) {
            const std::string beside = c["beside"].get<std::string>();
            const auto it = heights.find(beside);
            if (it == heights.end()) {
                throw InvalidInputException(where + "\"beside\": \"" + beside +
                                            "\" is not an earlier screenshot of the session");
            }
            if (it->second != height) {
                throw InvalidInputException(where + "\"beside\": \"" + beside + "\" is " +
                                            std::to_string(it->second) + " pixels high, this one " +
                                            std::to_string(height));
            }
            kept.insert(beside);
        }
        if (!heights.emplace(name, height).second) {
            throw InvalidInputException(where + "\"" + name +
                                        "\" is the name of an earlier screenshot");
        }
    }
    return kept;
}

//! "shots/007_move_anchor.png": the index padded to the width of the last one (at least 3).
std::string every_shot_name(size_t index, size_t count, const std::string& type) {
    const size_t digits = std::max<size_t>(3, std::to_string(count - 1).size());
    std::string number = std::to_string(index);
    number.insert(0, digits - number.size(), '0');
    return "shots/" + number + "_" + type + ".png";
}

//! Renders the editor's document into the staged `name` and records it in the report.
//! `left`, if given, is drawn to the image's left (a screenshot's `beside`).
Image write_shot(ShotRenderer& renderer, const Editor& editor, const StagedOutput& out,
                 const std::string& name, int width, int height, json command, json& report,
                 const Image* left = nullptr) {
    renderer.prepare(width, height);
    const auto t = std::chrono::steady_clock::now();
    Image image = renderer.render(editor, width, height);
    const double render_ms = ms_since(t);
    Image written = left ? side_by_side(*left, image) : Image();
    const auto w = std::chrono::steady_clock::now();
    write_png(out.path(name), left ? written : image);
    report["screenshots"].push_back({{"name", name},
                                     {"command", std::move(command)},
                                     {"width", left ? written.width : width},
                                     {"height", height},
                                     {"ms", render_ms},
                                     {"write_ms", ms_since(w)}});
    return image;  // without `left`: what a later `beside` shows of this state
}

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
//! and every file was written. \return the number of images written.
int replay_one(const std::string& session_path, const fs::path& dir, const ReplayOptions& options,
               ShotRenderer& renderer) {
    const Session session = load_session(session_path, options.max_session_bytes);
    const std::string mesh_path = resolve_mesh_path(session, session_path);
    Mesh mesh = read_mesh(mesh_path, options.max_mesh_bytes);
    check_session_mesh(session, mesh, mesh_path, options.force);
    validate_session_commands(session, mesh);
    const bool images = options.screenshots != ReplayScreenshots::None;
    std::set<std::string> kept_names;  // screenshots a later `beside` shows
    std::map<std::string, Image> kept;
    if (images) {
        kept_names = check_screenshot_names(session, options);
        // Every image mode writes final.png: find out now, not after the replay, if GL works.
        renderer.prepare(options.width, options.height);
    }

    // The session's starting settings and camera, as the editor takes them when it opens it.
    std::optional<CameraState> camera;
    if (session.has_camera)
        camera = session.camera;
    Editor editor(mesh, session.settings, camera);
    editor.set_spectral_budget(options.spectral_budget);
    CommandTicker ticker(editor, session_path);
    const SessionScope scope{renderer};
    StagedOutput out(dir);
    json report = {{"session", session_path},
                   {"mesh", mesh_path},
                   {"screenshot_mode", to_string(options.screenshots)},
                   {"size", {options.width, options.height}},
                   {"commands", json::array()},
                   {"screenshots", json::array()}};
    if (const std::string note = mollification_note(mesh); !note.empty()) {
        report["notes"].push_back(note);
        std::cout << "lapedit replay: " << session_path << ": note: " << note << "\n";
    }
    const auto start = std::chrono::steady_clock::now();
    const size_t n = session.commands.size();
    for (size_t i = 0; i < n; ++i) {
        const Command& command = session.commands[i];
        const std::string type = command["type"].get<std::string>();
        const auto t = std::chrono::steady_clock::now();
        ticker.start(i, type);
        editor.execute(command);
        editor.finish();
        const std::string error = editor.take_error();
        if (!error.empty())
            throw SolverException("replay: command " + std::to_string(i) + " (" + type +
                                  "): " + error);
        report["commands"].push_back({{"index", i},
                                      {"type", type},
                                      {"ms", ms_since(t)},
                                      {"prepare_ms", editor.last_prepare_ms()},
                                      {"solve_ms", editor.last_solve_ms()}});
        // The state right after this command: later commands must not show in its image.
        for (const Command& shot : editor.take_screenshot_requests()) {
            if (!images)
                continue;
            const std::string name = shot["name"].get<std::string>();
            const Image* left = shot.contains("beside") ? &kept.at(shot["beside"]) : nullptr;
            Image image =
                write_shot(renderer, editor, out, name, shot.value("width", options.width),
                           shot.value("height", options.height), i, report, left);
            if (kept_names.count(name))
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

    mesh.set_positions(editor.display_positions());
    write_mesh(mesh, out.path("final.off"));
    const Document& doc = editor.document();
    if (doc.field_values)
        write_vertex_function(out.path("field.txt"), *doc.field_values);
    if (doc.uv)
        write_uv(out.path("uv.txt"), *doc.uv);
    write_file_atomically(out.path("report.json"), report.dump(2) + "\n");
    out.commit();
    return static_cast<int>(report["screenshots"].size());
}

constexpr const char* kReplayUsage =
    "usage: lapedit replay session.json [more.json ...] --out DIR [--size WxH]\n"
    "                      [--screenshots none|marked|every] [--force] [--max-input-mb N]\n"
    "  --size WxH       final.png, shots/ and screenshots without their own size (800x600)\n"
    "  --screenshots    none: no images (no GL); marked: the session's screenshots and\n"
    "                   final.png (default); every: also shots/NNN_<type>.png per command\n"
    "  --force          replay even if the mesh file's SHA-256 differs from the session's\n"
    "  --max-input-mb N the largest session and mesh file read (default 256 and 1024)\n"
    "  --max-spectral-mb N, --max-spectral-minutes N\n"
    "                   the most an eigenvector field's eigensolve may need by its estimate\n"
    "                   (default half the memory and 10 minutes)\n";

}  // namespace

void parse_image_size(const std::string& text, int& width, int& height) {
    const auto fail = [&] {
        throw InvalidInputException("parse_image_size: \"" + text + "\": " + kSizeExpected);
    };
    const size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 == text.size())
        fail();
    int parsed[2] = {0, 0};
    const std::string parts[2] = {text.substr(0, x), text.substr(x + 1)};
    for (int k = 0; k < 2; ++k) {
        if (parts[k].size() > 5 || parts[k].find_first_not_of("0123456789") != std::string::npos) {
            fail();
        }
        parsed[k] = std::stoi(parts[k]);
        if (parsed[k] < kMinSize || parsed[k] > kMaxSize)
            fail();
    }
    width = parsed[0];
    height = parsed[1];
}

std::vector<std::string> replay_output_dirs(const std::vector<std::string>& sessions,
                                            const std::string& out) {
    if (sessions.size() == 1)
        return {out};
    std::vector<std::string> dirs;
    std::set<std::string> taken;
    for (size_t i = 0; i < sessions.size(); ++i) {
        std::string stem = fs::path(sessions[i]).stem().string();
        // `...json` has the stem "..": DIR/.. is outside DIR.
        if (stem.empty() || stem == "." || stem == "..")
            stem = "session-" + std::to_string(i);
        std::string name = stem;
        for (int k = 2; !taken.insert(name).second; ++k)
            name = stem + "-" + std::to_string(k);
        dirs.push_back((fs::path(out) / name).string());
    }
    return dirs;
}

int replay_sessions(const std::vector<std::string>& sessions, const ReplayOptions& options) {
    ShotRenderer renderer;
    int failures = 0;
    const std::vector<std::string> dirs = replay_output_dirs(sessions, options.out);
    for (size_t i = 0; i < sessions.size(); ++i) {
        const std::string& s = sessions[i];
        const fs::path dir = dirs[i];
        // Every failure is this session's: it is named, and the batch goes on.
        try {
            const int written = replay_one(s, dir, options, renderer);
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

int replay_main(const std::vector<std::string>& args) {
    std::vector<std::string> sessions;
    ReplayOptions options;
    options.screenshots = kHaveRenderer ? ReplayScreenshots::Marked : ReplayScreenshots::None;
    const auto usage_error = [](const std::string& message) {
        std::cerr << "lapedit replay: " << message << "\n" << kReplayUsage;
        return 2;
    };
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool has_value = i + 1 < args.size();
        if (a == "--help" || a == "-h") {
            std::cout << kReplayUsage;
            return 0;
        } else if (a == "--out" || a == "--size" || a == "--screenshots" || a == "--max-input-mb") {
            if (!has_value)
                return usage_error(a + " needs a value");
            const std::string& value = args[++i];
            if (a == "--out") {
                options.out = value;
            } else if (a == "--max-input-mb") {
                if (value.empty() || value.size() > 7 ||
                    value.find_first_not_of("0123456789") != std::string::npos ||
                    std::stoul(value) == 0) {
                    return usage_error("--max-input-mb \"" + value +
                                       "\": expected a whole number of MiB in [1, 9999999]");
                }
                options.max_session_bytes = options.max_mesh_bytes =
                    std::uint64_t{std::stoul(value)} << 20;
            } else if (a == "--size") {
                try {
                    parse_image_size(value, options.width, options.height);
                } catch (const InvalidInputException&) {
                    return usage_error("--size \"" + value + "\": " + kSizeExpected);
                }
            } else if (value == "none") {
                options.screenshots = ReplayScreenshots::None;
            } else if (value == "marked") {
                options.screenshots = ReplayScreenshots::Marked;
            } else if (value == "every") {
                options.screenshots = ReplayScreenshots::Every;
            } else {
                return usage_error("--screenshots \"" + value +
                                   "\": expected none, marked or every");
            }
        } else if (a == "--max-spectral-mb" || a == "--max-spectral-minutes") {
            const std::string value = has_value ? args[++i] : "";
            if (value.empty() || value.size() > 7 ||
                value.find_first_not_of("0123456789") != std::string::npos ||
                std::stoul(value) == 0) {
                return usage_error(a + " \"" + value +
                                   "\": expected a whole number in [1, 9999999]");
            }
            if (a == "--max-spectral-mb")
                options.spectral_budget.max_bytes = std::int64_t(std::stoul(value)) << 20;
            else
                options.spectral_budget.max_seconds = 60.0 * std::stoul(value);
        } else if (a == "--force") {
            options.force = true;
        } else if (!a.empty() && a[0] == '-') {
            return usage_error("unknown option " + a);
        } else {
            sessions.push_back(a);
        }
    }
    if (sessions.empty() || options.out.empty())
        return usage_error(sessions.empty() ? "no session file given" : "--out DIR is required");
    if (!kHaveRenderer && options.screenshots != ReplayScreenshots::None) {
        return usage_error(
            "this lapedit was built without the render engine (LAPEDIT_BUILD_GUI=OFF): only "
            "--screenshots none is available");
    }
    return replay_sessions(sessions, options);
}

}  // namespace lapedit
