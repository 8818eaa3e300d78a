#include "app/lapedit/replay_output.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <utility>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/edit/persistence/json_read.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kManifestFormat = "lapedit-replay-manifest";
// The file that makes a staging folder replay's: only folders holding it are ever removed.
constexpr const char* kStagingMarker = ".lapedit-replay-staging";
// Inside a staging folder: what DIR held under the names being replaced, during the commit.
constexpr const char* kPreviousName = ".lapedit-previous";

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

std::string relative_name(const fs::path& path, const fs::path& root) {
    return path.lexically_relative(root).generic_string();
}
ManifestEntry entry_of(const fs::path& file) {
    return {static_cast<std::uint64_t>(fs::file_size(file)), sha256_file(file.string())};
}

// The marker file's "pid" and "token" lines ({0, ""} if `marker` is not one).
std::pair<long, std::string> read_marker(const fs::path& marker) {
    std::error_code ec;
    if (fs::symlink_status(marker, ec).type() != fs::file_type::regular ||
        fs::file_size(marker, ec) > 4096 || ec)
        return {0, ""};
    std::ifstream in(marker);
    std::string title, pid_key, token_key, token;
    long pid = 0;
    if (!std::getline(in, title) || title != "lapedit replay staging folder" ||
        !(in >> pid_key >> pid >> token_key >> token) || pid_key != "pid" || token_key != "token" ||
        token.size() != 32 || token.find_first_not_of("0123456789abcdef") != std::string::npos)
        return {0, ""};
    return {pid, token};
}
std::string marker_token(const fs::path& marker) {
    return read_marker(marker).second;
}

// Removes the staging folders in `parent` named `<prefix>.replay-<pid>[-<suffix>]` that a
// replay no longer running left: only a folder holding a marker with that pid, and no
// file it had moved aside during a commit (those are put nowhere else).
void remove_stale(const fs::path& parent, const std::string& prefix) {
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

}  // namespace

// DIR as an absolute path without a trailing separator ("out/" -> "/abs/out").
fs::path output_dir(const fs::path& dir) {
    fs::path d = fs::absolute(dir).lexically_normal();
    if (!d.has_filename())
        d = d.parent_path();
    return d;
}

OutputOwnership::OutputOwnership(const fs::path& dir, std::vector<ReplayInput> inputs,
                                 bool overwrite)
    : dir_(dir), inputs_(std::move(inputs)), overwrite_(overwrite) {
    read_manifest();
}

void OutputOwnership::check(const std::string& name, const std::string& where) {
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

std::string OutputOwnership::manifest_text(const fs::path& staging,
                                           const std::vector<fs::path>& names) const {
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

void OutputOwnership::read_manifest() {
    const fs::path path = dir_ / kManifestName;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(path, ec);
    if (st.type() == fs::file_type::not_found)
        return;
    manifest_error_ = "is not a replay manifest";
    if (st.type() != fs::file_type::regular)
        return;
    try {
        const json j =
            parse_json_bounded(read_input_file(path.string(), "replay", std::uint64_t{64} << 20),
                               "replay", path.string());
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

std::string OutputOwnership::input_at(const fs::path& target, const fs::file_status& st) const {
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

std::string OutputOwnership::not_ours(const std::string& name, const fs::file_status& st) const {
    if (name == kManifestName)
        return st.type() == fs::file_type::regular ? manifest_error_ : "is not a replay manifest";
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

OutputOwnership::FileState OutputOwnership::file_state(const std::string& rel) const {
    const auto it = files_.find(rel);
    if (it == files_.end())
        return FileState::NotWritten;
    const fs::path p = dir_ / rel;
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(p, ec);
    if (ec || size != it->second.bytes)
        return FileState::Changed;
    try {
        return sha256_file(p.string()) == it->second.sha256 ? FileState::Ours : FileState::Changed;
    } catch (const Exception&) {
        return FileState::Changed;
    }
}

StagedOutput::StagedOutput(const fs::path& dir) : dir_(output_dir(dir)) {
    const std::string tag = ".replay-" + std::to_string(::getpid());
    if (fs::is_directory(dir_)) {
        remove_stale(dir_, "");
        staging_ = make_staging(dir_, tag);
        into_existing_ = true;
    } else {
        if (fs::symlink_status(dir_).type() != fs::file_type::not_found) {
            throw IOException("replay: --out " + dir_.string() + " exists and is not a directory");
        }
        fs::create_directories(dir_.parent_path());
        std::string hidden = ".";  // (built in steps: GCC 12 warns falsely on "." + string)
        hidden += dir_.filename().string();
        remove_stale(dir_.parent_path(), hidden);
        hidden += tag;
        staging_ = make_staging(dir_.parent_path(), hidden);
    }
}

StagedOutput::~StagedOutput() {
    // Only a folder still holding this replay's marker is removed: never another's.
    if (!committed_ && (marker_removed_ || marker_token(staging_ / kStagingMarker) == token_)) {
        std::error_code ignored;
        fs::remove_all(staging_, ignored);
    }
}

std::string StagedOutput::path(const std::string& relative) const {
    const fs::path p = staging_ / relative;
    fs::create_directories(p.parent_path());
    return p.string();
}

std::vector<fs::path> StagedOutput::names() const {
    std::vector<fs::path> list;
    for (const fs::directory_entry& e : fs::directory_iterator(staging_)) {
        const fs::path name = e.path().filename();
        if (name != kStagingMarker && name != kPreviousName && name != kCommandLogName)
            list.push_back(name);
    }
    return list;
}

void StagedOutput::commit() {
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

// Makes `parent`/`name` (or, if that name is taken, `name`-<random>) and its marker.

fs::path StagedOutput::make_staging(const fs::path& parent, const std::string& name) {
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

}  // namespace lapedit
