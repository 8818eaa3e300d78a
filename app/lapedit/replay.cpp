#include "app/lapedit/replay.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/render/image.h"

#ifdef LAPEDIT_HAVE_SCENE
#include "engine/render/context.h"
#include "engine/render/render_error.h"
#include "engine/render/renderer.h"
#include "engine/scene/document_scene.h"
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
// Inside a staging folder: report.json's per-command entries while the session runs.
constexpr const char* kCommandLogName = ".lapedit-report-commands";
// What the last replay into DIR wrote there (names, sizes, SHA-256): the files it may replace.
constexpr const char* kManifestName = ".lapedit-replay-manifest.json";
constexpr const char* kManifestFormat = "lapedit-replay-manifest";
// The file that makes a staging folder replay's: only folders holding it are ever removed.
constexpr const char* kStagingMarker = ".lapedit-replay-staging";
// Inside a staging folder: what DIR held under the names being replaced, during the commit.
constexpr const char* kPreviousName = ".lapedit-previous";
// Pixels of one image (a `beside` image is as wide as both), and of the images kept at once
// for a later `beside`: one image of the largest --size each.
constexpr std::int64_t kMaxImagePixels = std::int64_t{kMaxSize} * kMaxSize;
constexpr std::int64_t kMaxKeptPixels = std::int64_t{kMaxSize} * kMaxSize;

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

//! A random 128-bit token, in hex.
std::string random_token() {
    std::random_device entropy;
    std::string hex;
    for (int k = 0; k < 4; ++k) {
        char part[9];
        std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(entropy()));
        hex += part;
    }
    return hex;
}

//! DIR as an absolute path without a trailing separator ("out/" -> "/abs/out").
fs::path output_dir(const fs::path& dir) {
    fs::path d = fs::absolute(dir).lexically_normal();
    if (!d.has_filename())
        d = d.parent_path();
    return d;
}

//! A file a session reads: replay never writes over one.
struct ReplayInput {
    std::string what;  //!< "the session file", "the session's mesh", ...
    fs::path path;
};

//! What the last replay into a folder wrote there: size and SHA-256 per file ("shots/001.png").
struct ManifestEntry {
    std::uint64_t bytes = 0;
    std::string sha256;
};

//! What replay may replace in DIR: the files the last replay into DIR wrote (its manifest lists
//! them) while they are byte for byte what it wrote; anything else only with --overwrite; an
//! input of the session never.
class OutputOwnership {
public:
    OutputOwnership(const fs::path& dir, std::vector<ReplayInput> inputs, bool overwrite)
        : dir_(dir), inputs_(std::move(inputs)), overwrite_(overwrite) {
        read_manifest();
    }

    //! Checks that replay may put `name` (a file or folder directly in DIR) there; `where`
    //! starts the message ("command 3 (screenshot): "). A name DIR does not hold is free.
    //! \throw InvalidInputException naming the file: an input of the session (always); a file
    //! replay did not write or that changed since (unless --overwrite, then it is replaced()).
    void check(const std::string& name, const std::string& where = "") {
        if (checked_.count(name))
            return;
        const fs::path target = dir_ / name;
        std::error_code ec;
        const fs::file_status st = fs::symlink_status(target, ec);
        if (st.type() == fs::file_type::not_found) {
            checked_.insert(name);
            return;
        }
        if (ec)
            throw IOException("replay: " + where + "cannot examine " + target.string() + ": " +
                              ec.message());
        if (const std::string input = input_at(target, st); !input.empty()) {
            throw InvalidInputException("replay: " + where + target.string() + " " + input +
                                        ": replay never writes over its inputs (choose another "
                                        "--out)");
        }
        const std::string why = not_ours(name, st);
        if (!why.empty()) {
            if (!overwrite_) {
                throw InvalidInputException("replay: " + where + target.string() + " " + why +
                                            "; --overwrite replaces it");
            }
            if (std::find(replaced_.begin(), replaced_.end(), name) == replaced_.end())
                replaced_.push_back(name);
        }
        checked_.insert(name);
    }

    //! Forgets what check() found, so that the next checks look at DIR again (before a commit:
    //! the user may have changed a file while the session replayed).
    void recheck() { checked_.clear(); }

    //! The names check() let --overwrite replace although replay did not write them.
    const std::vector<std::string>& replaced() const { return replaced_; }

    //! The manifest of this replay: every file staged in `staging` under `names` (their sizes
    //! and SHA-256), and the last manifest's entries under the names this replay does not write.
    std::string manifest_text(const fs::path& staging, const std::vector<fs::path>& names) const {
        std::set<std::string> written;
        std::map<std::string, ManifestEntry> files;
        for (const fs::path& name : names) {
            written.insert(name.string());
            const fs::path p = staging / name;
            if (fs::is_directory(p)) {
                for (const fs::directory_entry& e : fs::recursive_directory_iterator(p)) {
                    if (e.is_regular_file())
                        files[relative_name(e.path(), staging)] = entry_of(e.path());
                }
            } else {
                files[name.string()] = entry_of(p);
            }
        }
        for (const auto& [name, entry] : files_) {
            if (!written.count(name.substr(0, name.find('/'))))
                files.emplace(name, entry);
        }
        json list = json::object();
        for (const auto& [name, entry] : files)
            list[name] = {{"bytes", entry.bytes}, {"sha256", entry.sha256}};
        const json manifest = {{"format", kManifestFormat},
                               {"version", 1},
                               {"about",
                                "the files lapedit replay wrote into this folder; replay replaces "
                                "them (while unchanged) and nothing else without --overwrite"},
                               {"files", std::move(list)}};
        return manifest.dump(1) + "\n";
    }

private:
    static std::string relative_name(const fs::path& path, const fs::path& root) {
        return path.lexically_relative(root).generic_string();
    }
    static ManifestEntry entry_of(const fs::path& file) {
        return {static_cast<std::uint64_t>(fs::file_size(file)), sha256_file(file.string())};
    }

    void read_manifest() {
        const fs::path path = dir_ / kManifestName;
        std::error_code ec;
        const fs::file_status st = fs::symlink_status(path, ec);
        if (st.type() == fs::file_type::not_found)
            return;
        manifest_error_ = "is not a replay manifest";
        if (st.type() != fs::file_type::regular)
            return;
        try {
            const json j = parse_json_bounded(
                read_input_file(path.string(), "replay", std::uint64_t{64} << 20), "replay",
                path.string());
            if (!j.is_object() || j.value("format", "") != kManifestFormat ||
                j.value("version", 0) != 1 || !j.contains("files") || !j["files"].is_object())
                return;
            std::map<std::string, ManifestEntry> files;
            for (const auto& [name, e] : j["files"].items()) {
                if (!e.is_object() || !e.contains("bytes") || !e["bytes"].is_number_unsigned() ||
                    !e.contains("sha256") || !e["sha256"].is_string())
                    return;
                files[name] = {e["bytes"].get<std::uint64_t>(), e["sha256"].get<std::string>()};
            }
            files_ = std::move(files);
            manifest_error_.clear();
        } catch (const Exception&) {
            // Unreadable or not JSON: not a manifest replay wrote.
        }
    }

    //! "is the session's mesh" / "holds the session file (shots/s.json)" when `target` is (or
    //! holds) an input, compared by device and inode so that links count; else "".
    std::string input_at(const fs::path& target, const fs::file_status& st) const {
        const auto same = [&](const fs::path& p) -> const ReplayInput* {
            for (const ReplayInput& input : inputs_) {
                std::error_code ec;
                if (fs::equivalent(p, input.path, ec) && !ec)
                    return &input;
            }
            return nullptr;
        };
        if (const ReplayInput* input = same(target))
            return "is " + input->what;
        if (st.type() == fs::file_type::directory) {
            std::error_code ec;
            for (fs::recursive_directory_iterator it(target, ec), end; !ec && it != end;
                 it.increment(ec)) {
                if (const ReplayInput* input = same(it->path()))
                    return "holds " + input->what + " (" + relative_name(it->path(), dir_) + ")";
            }
        }
        return "";
    }

    //! Why `name` in DIR is not replay's to replace ("" when it is), to follow its path.
    std::string not_ours(const std::string& name, const fs::file_status& st) const {
        if (name == kManifestName)
            return st.type() == fs::file_type::regular ? manifest_error_
                                                       : "is not a replay manifest";
        if (st.type() == fs::file_type::regular) {
            switch (file_state(name)) {
                case FileState::Ours:
                    return "";
                case FileState::Changed:
                    return "changed since replay wrote it";
                case FileState::NotWritten:
                    break;
            }
            return std::string("was not written by replay") +
                   (files_.empty() ? " (the folder has no replay manifest)" : "");
        }
        if (st.type() == fs::file_type::directory) {
            // A folder (shots/) is replaced whole: only if replay wrote everything in it.
            std::error_code ec;
            for (fs::recursive_directory_iterator it(dir_ / name, ec), end; !ec && it != end;
                 it.increment(ec)) {
                const std::string rel = relative_name(it->path(), dir_);
                const FileState state = it->symlink_status().type() == fs::file_type::regular
                                            ? file_state(rel)
                                            : FileState::NotWritten;
                if (state == FileState::NotWritten)
                    return "holds " + rel + ", which replay did not write";
                if (state == FileState::Changed)
                    return "holds " + rel + ", which changed since replay wrote it";
            }
            if (ec)
                return "cannot be read through (" + ec.message() + ")";
            return "";
        }
        return st.type() == fs::file_type::symlink ? "is a symbolic link replay did not make"
                                                   : "is not a file replay wrote";
    }

    enum class FileState { Ours, NotWritten, Changed };
    //! Whether the regular file `rel` is what the manifest says replay wrote there.
    FileState file_state(const std::string& rel) const {
        const auto it = files_.find(rel);
        if (it == files_.end())
            return FileState::NotWritten;
        const fs::path p = dir_ / rel;
        std::error_code ec;
        const std::uintmax_t size = fs::file_size(p, ec);
        if (ec || size != it->second.bytes)
            return FileState::Changed;
        try {
            return sha256_file(p.string()) == it->second.sha256 ? FileState::Ours
                                                                : FileState::Changed;
        } catch (const Exception&) {
            return FileState::Changed;
        }
    }

    fs::path dir_;
    std::vector<ReplayInput> inputs_;
    bool overwrite_ = false;
    std::map<std::string, ManifestEntry> files_;  // the last replay's manifest
    std::string manifest_error_;                  // why DIR's manifest is not one, "" if it is
    std::set<std::string> checked_;
    std::vector<std::string> replaced_;
};

//! One session's output files, written into a hidden staging directory and moved into DIR
//! only by commit(): a session that fails leaves DIR as it was (the staging directory is
//! removed). Staging sits inside DIR when DIR exists, else next to it, so that every move is
//! a rename within one file system. The staging directory is made anew (a name already taken
//! gets a random suffix) and carries a marker file (kStagingMarker: the pid and a random
//! token), so replay tells its own staging folders from anything else: only a folder holding
//! that marker, whose pid is gone, is removed as one a killed replay left behind.
class StagedOutput {
public:
    explicit StagedOutput(const fs::path& dir) : dir_(output_dir(dir)) {
        const std::string tag = ".replay-" + std::to_string(::getpid());
        if (fs::is_directory(dir_)) {
            remove_stale(dir_, "");
            staging_ = make_staging(dir_, tag);
            into_existing_ = true;
        } else {
            if (fs::symlink_status(dir_).type() != fs::file_type::not_found) {
                throw IOException("replay: --out " + dir_.string() +
                                  " exists and is not a directory");
            }
            fs::create_directories(dir_.parent_path());
            std::string hidden = ".";  // (built in steps: GCC 12 warns falsely on "." + string)
            hidden += dir_.filename().string();
            remove_stale(dir_.parent_path(), hidden);
            hidden += tag;
            staging_ = make_staging(dir_.parent_path(), hidden);
        }
    }
    ~StagedOutput() {
        // Only a folder still holding this replay's marker is removed: never another's.
        if (!committed_ && (marker_removed_ || marker_token(staging_ / kStagingMarker) == token_)) {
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

    //! The staging folder (the marker and the commit's folder aside are in it too).
    const fs::path& staging() const { return staging_; }

    //! The files and folders staged so far, each to appear under its name in DIR.
    std::vector<fs::path> names() const {
        std::vector<fs::path> list;
        for (const fs::directory_entry& e : fs::directory_iterator(staging_)) {
            const fs::path name = e.path().filename();
            if (name != kStagingMarker && name != kPreviousName && name != kCommandLogName)
                list.push_back(name);
        }
        return list;
    }

    //! Moves every staged file into DIR; a staged folder (shots/) replaces DIR's. All or
    //! nothing: what DIR held under those names is first moved aside into the staging folder,
    //! and put back if a move fails. The caller has checked that DIR's entries under these
    //! names are replay's to replace (OutputOwnership).
    void commit() {
        if (!into_existing_) {
            if (fs::symlink_status(dir_).type() != fs::file_type::not_found) {
                throw IOException("replay: --out " + dir_.string() +
                                  " was made by someone else during the replay");
            }
            fs::remove(staging_ / kStagingMarker);
            marker_removed_ = true;
            fs::rename(staging_, dir_);
            committed_ = true;
            return;
        }
        const std::vector<fs::path> staged = names();
        const fs::path old = staging_ / kPreviousName;
        fs::create_directories(old);
        std::vector<fs::path> moved_aside, moved_in;
        try {
            for (const fs::path& name : staged) {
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
    // Makes `parent`/`name` (or, if that name is taken, `name`-<random>) and its marker.
    fs::path make_staging(const fs::path& parent, const std::string& name) {
        token_ = random_token();
        for (int attempt = 0; attempt < 16; ++attempt) {
            const fs::path p = parent / (attempt ? name + "-" + random_token().substr(0, 8) : name);
            if (::mkdir(p.c_str(), 0777) != 0) {
                if (errno == EEXIST)
                    continue;  // not ours: another name, never the taken one removed
                throw IOException("replay: cannot make the staging folder " + p.string() + ": " +
                                  std::strerror(errno));
            }
            const std::string marker = std::string("lapedit replay staging folder\npid ") +
                                       std::to_string(::getpid()) + "\ntoken " + token_ + "\n";
            const fs::path m = p / kStagingMarker;
            const int fd = ::open(m.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
            const bool written = fd >= 0 && ::write(fd, marker.data(), marker.size()) ==
                                                static_cast<ssize_t>(marker.size());
            if (fd >= 0)
                ::close(fd);
            if (!written) {
                const std::string reason = std::strerror(errno);
                std::error_code ignored;
                fs::remove(m, ignored);
                fs::remove(p, ignored);
                throw IOException("replay: cannot write " + m.string() + ": " + reason);
            }
            return p;
        }
        throw IOException("replay: cannot make a staging folder in " + parent.string() +
                          ": 16 names were taken");
    }

    // The marker file's "pid" and "token" lines ({0, ""} if `marker` is not one).
    static std::pair<long, std::string> read_marker(const fs::path& marker) {
        std::error_code ec;
        if (fs::symlink_status(marker, ec).type() != fs::file_type::regular ||
            fs::file_size(marker, ec) > 4096 || ec)
            return {0, ""};
        std::ifstream in(marker);
        std::string title, pid_key, token_key, token;
        long pid = 0;
        if (!std::getline(in, title) || title != "lapedit replay staging folder" ||
            !(in >> pid_key >> pid >> token_key >> token) || pid_key != "pid" ||
            token_key != "token" || token.size() != 32 ||
            token.find_first_not_of("0123456789abcdef") != std::string::npos)
            return {0, ""};
        return {pid, token};
    }
    static std::string marker_token(const fs::path& marker) { return read_marker(marker).second; }

    // Removes the staging folders in `parent` named `<prefix>.replay-<pid>[-<suffix>]` that a
    // replay no longer running left: only a folder holding a marker with that pid, and no
    // file it had moved aside during a commit (those are put nowhere else).
    static void remove_stale(const fs::path& parent, const std::string& prefix) {
        const std::string tag = prefix + ".replay-";
        std::error_code ec;
        for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string name = it->path().filename().string();
            if (name.rfind(tag, 0) != 0)
                continue;
            std::string digits = name.substr(tag.size());
            digits = digits.substr(0, digits.find('-'));
            if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
                digits.size() > 9)
                continue;
            const long pid = std::stol(digits);
            std::error_code e2;
            if (it->symlink_status(e2).type() != fs::file_type::directory)
                continue;
            if (pid <= 0 || pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 ||
                errno != ESRCH)
                continue;
            if (read_marker(it->path() / kStagingMarker).first != pid)
                continue;  // not a staging folder of replay's
            const fs::path previous = it->path() / kPreviousName;
            if (fs::exists(previous, e2) && !fs::is_empty(previous, e2))
                continue;
            std::error_code ignored;
            fs::remove_all(it->path(), ignored);
        }
    }

    fs::path dir_, staging_;
    std::string token_;
    bool into_existing_ = false;
    bool committed_ = false;
    bool marker_removed_ = false;
};

//! What check_screenshot_names() found out about a session's screenshots.
struct ScreenshotPlan {
    //! Screenshots some later `beside` shows, each with the index of the last command that does.
    std::map<std::string, size_t> kept;
    //! "command i (screenshot): " per screenshot name, to start messages about it.
    std::map<std::string, std::string> where;
};

//! Flushes `path` to the disk (the staged files are renamed into DIR later).
bool fsync_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return false;
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
}

//! report.json's "commands" array, written entry by entry into a staged file while the session
//! runs and spliced into the report at the end, so the report costs no memory per command.
class CommandLog {
public:
    explicit CommandLog(std::string path) : path_(std::move(path)), file_(path_) {
        if (!file_)
            throw IOException("replay: cannot write " + path_);
    }
    void add(const json& entry) { file_ << (count_++ ? ",\n    " : "\n    ") << entry.dump(); }
    //! Writes `report` (without "commands") with the logged entries as its "commands" array
    //! into `report_path` (in the staging folder) and removes the log.
    void write_report(json report, const std::string& report_path) {
        file_.close();
        report["commands"] = json::array();
        const std::string text = report.dump(2) + "\n";
        const std::string placeholder = "\"commands\": []";
        const size_t at = text.find(placeholder);  // unique: a string would hold \"commands\"
        std::ofstream out(report_path, std::ios::binary);
        out << text.substr(0, at + placeholder.size() - 1);
        std::ifstream log(path_, std::ios::binary);
        if (count_)
            out << log.rdbuf() << "\n  ";
        out << text.substr(at + placeholder.size() - 1);
        out.close();
        if (!out || (count_ && !log) || !fsync_file(report_path))
            throw IOException("replay: cannot write " + report_path);
        log.close();
        fs::remove(path_);
    }

private:
    std::string path_;
    std::ofstream file_;
    size_t count_ = 0;
};

//! Checks the names and sizes of the session's screenshots before anything runs: a duplicate
//! would overwrite an earlier image, a reserved name one of replay's own files (or its staging
//! folders, manifest and marker: `.replay-…`, `.lapedit…`); a `beside` must name an earlier
//! screenshot of the same height; one image (a `beside` one as wide as both) and the images kept
//! at once for later `beside`s stay within their pixel budgets.
ScreenshotPlan check_screenshot_names(const Session& session, const ReplayOptions& options) {
    ScreenshotPlan plan;
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const Command& c = session.commands[i];
        if (c["type"] == "screenshot" && c.contains("beside"))
            plan.kept[c["beside"].get<std::string>()] = i;
    }
    std::map<std::string, std::pair<int, int>> sizes;  // earlier screenshots: width, height
    std::int64_t held = 0;  // pixels of the images kept for a later `beside`
    const auto budget = [](std::int64_t pixels) {
        return std::to_string(pixels) + " pixels (" + std::to_string(kMaxSize) + "x" +
               std::to_string(kMaxSize) + ")";
    };
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const Command& c = session.commands[i];
        if (c["type"] != "screenshot")
            continue;
        const std::string name = c["name"].get<std::string>();
        const std::string where = "replay: command " + std::to_string(i) + " (screenshot): ";
        if (kReservedNames.count(name))
            throw InvalidInputException(where + "\"" + name + "\" is a name replay writes itself");
        if (name.rfind(".replay-", 0) == 0 || name.rfind(".lapedit", 0) == 0) {
            throw InvalidInputException(where + "\"" + name +
                                        "\": names starting with \".replay-\" or \".lapedit\" are "
                                        "replay's own (its staging folders and manifest)");
        }
        const int width = c.value("width", options.width);
        const int height = c.value("height", options.height);
        std::int64_t pixels = std::int64_t{width} * height;
        if (c.contains("beside")) {
            const std::string beside = c["beside"].get<std::string>();
            const auto it = sizes.find(beside);
            if (it == sizes.end()) {
                throw InvalidInputException(where + "\"beside\": \"" + beside +
                                            "\" is not an earlier screenshot of the session");
            }
            if (it->second.second != height) {
                throw InvalidInputException(where + "\"beside\": \"" + beside + "\" is " +
                                            std::to_string(it->second.second) +
                                            " pixels high, this one " + std::to_string(height));
            }
            const int total = it->second.first + width;
            pixels = std::int64_t{total} * height;
            if (pixels > kMaxImagePixels) {
                throw InvalidInputException(
                    where + "\"" + name + "\" beside \"" + beside + "\" is a " +
                    std::to_string(total) + "x" + std::to_string(height) + " image, " +
                    std::to_string(pixels) + " pixels, over the budget of one image, " +
                    budget(kMaxImagePixels));
            }
            if (plan.kept.at(beside) == i)
                held -= std::int64_t{it->second.first} * it->second.second;
        }
        if (!sizes.emplace(name, std::pair{width, height}).second) {
            throw InvalidInputException(where + "\"" + name +
                                        "\" is the name of an earlier screenshot");
        }
        if (plan.kept.count(name)) {
            held += std::int64_t{width} * height;
            if (held > kMaxKeptPixels) {
                throw InvalidInputException(
                    where + "keeping \"" + name + "\" for a later \"beside\" holds " +
                    std::to_string(held) + " pixels of images at once, over the budget of " +
                    budget(kMaxKeptPixels));
            }
        }
        plan.where[name] = "command " + std::to_string(i) + " (screenshot): ";
    }
    return plan;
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
        command_log.add({{"index", i},
                         {"type", type},
                         {"ms", ms_since(t)},
                         {"prepare_ms", editor.last_prepare_ms()},
                         {"solve_ms", editor.last_solve_ms()}});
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

constexpr const char* kReplayUsage =
    "usage: lapedit replay session.json [more.json ...] --out DIR [--size WxH]\n"
    "                      [--screenshots none|marked|every] [--force] [--overwrite]\n"
    "                      [--max-input-mb N]\n"
    "  --size WxH       final.png, shots/ and screenshots without their own size (800x600)\n"
    "  --screenshots    none: no images (no GL); marked: the session's screenshots and\n"
    "                   final.png (default); every: also shots/NNN_<type>.png per command\n"
    "  --force          replay even if the mesh file's SHA-256 differs from the session's\n"
    "  --overwrite      replace files in DIR that replay did not write (or that changed since);\n"
    "                   without it they are refused, by name. Never the session's own inputs\n"
    "  --max-input-mb N the largest session and mesh file read (default 256 and 1024)\n"
    "  --max-spectral-mb N, --max-spectral-minutes N\n"
    "                   the most an eigenvector field's eigensolve may need by its estimate\n"
    "                   (default half the memory and 10 minutes)\n";

//! `text` as a whole number in [1, 9999999] (seven digits at most, so it cannot overflow), or
//! 0 when it is not one.
unsigned long whole_number(const std::string& text) {
    if (text.empty() || text.size() > 7 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        return 0;
    return std::stoul(text);
}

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
                const unsigned long mb = whole_number(value);
                if (mb == 0) {
                    return usage_error("--max-input-mb \"" + value +
                                       "\": expected a whole number of MiB in [1, 9999999]");
                }
                options.max_session_bytes = options.max_mesh_bytes = std::uint64_t{mb} << 20;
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
            const unsigned long number = whole_number(value);
            if (number == 0) {
                return usage_error(a + " \"" + value +
                                   "\": expected a whole number in [1, 9999999]");
            }
            if (a == "--max-spectral-mb")
                options.spectral_budget.max_bytes = std::int64_t(number) << 20;
            else
                options.spectral_budget.max_seconds = 60.0 * number;
        } else if (a == "--force") {
            options.force = true;
        } else if (a == "--overwrite") {
            options.overwrite = true;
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
