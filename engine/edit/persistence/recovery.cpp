#include "engine/edit/persistence/recovery.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/io/io.h"

namespace lapedit {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kPrefix = "recovery-";
constexpr const char* kSessionSuffix = ".json";
constexpr const char* kMetaSuffix = ".meta.json";
constexpr const char* kLockSuffix = ".lock";
constexpr std::uint64_t kMaxMetaBytes = 1 << 20;  // a meta file is about 300 bytes
// Sessions are the person's work: the folder and its files are private.
constexpr int kFilePermissions = 0600;

bool ends_with(const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

std::string read_small_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return in ? text.str() : std::string();
}

std::string trimmed(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
        s.pop_back();
    return s;
}

std::string current_boot_id() {
    return trimmed(read_small_file("/proc/sys/kernel/random/boot_id"));
}

// State letter and start time from /proc/<pid>/stat; false if it cannot be read. The command
// name (field 2) may hold spaces and parentheses, so the fields are counted after the last ')'.
bool read_proc_stat(int pid, char& state, std::uint64_t& start_ticks) {
    const std::string text = read_small_file("/proc/" + std::to_string(pid) + "/stat");
    const auto close = text.rfind(')');
    if (close == std::string::npos)
        return false;
    std::istringstream fields(text.substr(close + 1));
    std::string field;
    // After ')': field 3 (state) ... field 22 (starttime).
    for (int index = 3; index <= 22 && fields >> field; ++index) {
        if (index == 3)
            state = field.empty() ? '?' : field[0];
        if (index == 22) {
            start_ticks = std::strtoull(field.c_str(), nullptr, 10);
            return true;
        }
    }
    return false;
}

std::int64_t unix_ms_now() {
    using namespace std::chrono;
    return duration_cast<milliseconds>(system_clock::now().time_since_epoch()).count();
}

std::int64_t mtime_unix_ms(const fs::path& path) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0)
        return 0;
    return std::int64_t{st.st_mtim.tv_sec} * 1000 + st.st_mtim.tv_nsec / 1000000;
}

// The pid in a stem `recovery-<pid>-<token>`, or 0.
int pid_of_stem(const std::string& stem) {
    const std::string digits = stem.substr(std::strlen(kPrefix));
    const int pid = std::atoi(digits.c_str());
    return pid > 0 ? pid : 0;
}

struct Meta {
    ProcessIdentity owner;
    std::int64_t started_unix_ms = 0;
    std::string document_path;
};

// The meta file, or what the stem says when it is missing or damaged (the pid only).
Meta read_meta(const fs::path& dir, const std::string& stem) {
    Meta meta;
    meta.owner.pid = pid_of_stem(stem);
    try {
        const std::string path = (dir / (stem + kMetaSuffix)).string();
        const json j = parse_json_bounded(read_input_file(path, "read_meta", kMaxMetaBytes),
                                          "read_meta", path);
        if (!j.is_object() || j.value("format", "") != kRecoveryFormat)
            return meta;
        // Range-checked: a pid of 2^32 + 1 must not read as pid 1.
        if (j.contains("pid"))
            meta.owner.pid = json_int(j["pid"], "pid", 1, INT_MAX);
        if (j.contains("process_start_ticks") && j["process_start_ticks"].is_number_unsigned())
            meta.owner.start_ticks = j["process_start_ticks"].get<std::uint64_t>();
        if (j.contains("boot_id") && j["boot_id"].is_string())
            meta.owner.boot_id = j["boot_id"].get<std::string>();
        if (j.contains("started_unix_ms"))
            meta.started_unix_ms = json_integer(j["started_unix_ms"], "started_unix_ms", 0,
                                                std::numeric_limits<std::int64_t>::max());
        if (j.contains("document_path") && j["document_path"].is_string())
            meta.document_path = j["document_path"].get<std::string>();
    } catch (const std::exception&) {
        // A damaged meta file only costs the extra facts; the stem still names the pid.
        meta = Meta{};
        meta.owner.pid = pid_of_stem(stem);
    }
    return meta;
}

enum class Owner { Running, Gone };

// Whether the editor that writes `stem` runs. Its lock decides while the lock file exists: the
// kernel releases it when the process dies. Otherwise (or if flock is unsupported) the pid.
Owner owner_of(const fs::path& dir, const std::string& stem, const Meta& meta) {
    const std::string lock = (dir / (stem + kLockSuffix)).string();
    const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        // A free lock is taken for an instant; the owner retries when it meets it (acquire_lock).
        const int result = ::flock(fd, LOCK_SH | LOCK_NB);
        const int error = errno;
        ::close(fd);
        if (result == 0)
            return Owner::Gone;
        if (error == EWOULDBLOCK)
            return Owner::Running;
    }
    return process_is_running(meta.owner) ? Owner::Running : Owner::Gone;
}

// Removes `path` if it is there; the first failure goes to `errors`.
void remove_file(const fs::path& path, std::string& errors) {
    std::error_code ec;
    fs::remove(path, ec);
    // A folder that is not there (or is a file) holds no file either.
    if (ec && ec != std::errc::not_a_directory && errors.empty())
        errors = "cannot remove " + path.string() + ": " + ec.message();
}

std::string remove_stem(const fs::path& dir, const std::string& stem) {
    std::string errors;
    // The session first: once it is gone nothing is offered, whatever else is left.
    for (const char* suffix : {kSessionSuffix, kMetaSuffix, kLockSuffix})
        remove_file(dir / (stem + suffix), errors);
    // Temporaries of an interrupted write (write_file_atomically: `<file>.tmp-XXXXXX`).
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(stem + ".", 0) == 0 && name.find(".tmp-") != std::string::npos) {
            std::error_code ignored;
            fs::remove(it->path(), ignored);
        }
    }
    return errors;
}

}  // namespace

fs::path default_recovery_dir() {
    const auto env = [](const char* name) {
        const char* value = std::getenv(name);
        return std::string(value ? value : "");
    };
    if (const std::string dir = env("LAPEDIT_STATE_DIR"); !dir.empty())
        return dir;
    // The XDG spec says to ignore a relative XDG_STATE_HOME.
    if (const std::string dir = env("XDG_STATE_HOME"); !dir.empty() && dir[0] == '/')
        return fs::path(dir) / "lapedit";
    if (const std::string home = env("HOME"); !home.empty())
        return fs::path(home) / ".local" / "state" / "lapedit";
    std::error_code ec;
    fs::path temp = fs::temp_directory_path(ec);
    if (ec)
        temp = "/tmp";
    return temp / ("lapedit-state-" + std::to_string(::getuid()));
}

ProcessIdentity current_process_identity() {
    ProcessIdentity self;
    self.pid = static_cast<int>(::getpid());
    char state = 0;
    if (!read_proc_stat(self.pid, state, self.start_ticks))
        self.start_ticks = 0;
    self.boot_id = current_boot_id();
    return self;
}

bool process_is_running(const ProcessIdentity& process) {
    if (process.pid <= 0)
        return false;
    if (!process.boot_id.empty()) {
        const std::string boot = current_boot_id();
        if (!boot.empty() && boot != process.boot_id)
            return false;  // every process of an earlier boot is gone
    }
    // EPERM: it exists but belongs to someone else.
    if (::kill(static_cast<pid_t>(process.pid), 0) != 0 && errno == ESRCH)
        return false;
    char state = 0;
    std::uint64_t start_ticks = 0;
    if (read_proc_stat(process.pid, state, start_ticks)) {
        if (state == 'Z' || state == 'X')
            return false;  // dead, not yet reaped by its parent
        if (process.start_ticks != 0 && start_ticks != process.start_ticks)
            return false;  // the pid now belongs to a later process
    }
    return true;
}

bool is_recovery_file(const fs::path& path) {
    const std::string name = path.filename().string();
    if (name.rfind(kPrefix, 0) != 0)
        return false;
    const auto dot = name.find('.');
    return dot != std::string::npos && pid_of_stem(name.substr(0, dot)) > 0;
}

std::vector<RecoveryCandidate> find_recoverable(const fs::path& dir, std::string* error) {
    if (error)
        error->clear();
    std::vector<RecoveryCandidate> found;
    // Every stem in the folder, and whether it has a session file.
    std::map<std::string, bool> stems;
    std::error_code ec;
    if (!fs::exists(dir, ec) && !ec)
        return found;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(kPrefix, 0) != 0)
            continue;
        const auto dot = name.find('.');
        const std::string stem = name.substr(0, dot);
        if (dot == std::string::npos || pid_of_stem(stem) == 0)
            continue;
        const std::string rest = name.substr(dot);
        stems[stem] = stems[stem] || rest == kSessionSuffix;
    }
    if (ec) {
        if (error)
            *error = "find_recoverable: cannot list " + dir.string() + ": " + ec.message();
        return found;
    }
    for (const auto& [stem, has_session] : stems) {
        const Meta meta = read_meta(dir, stem);
        if (owner_of(dir, stem, meta) == Owner::Running)
            continue;
        if (!has_session) {
            (void)remove_stem(dir, stem);  // nothing to restore: a lock, meta or temporary
            continue;
        }
        RecoveryCandidate c;
        c.session_file = dir / (stem + kSessionSuffix);
        c.pid = meta.owner.pid;
        c.started_unix_ms = meta.started_unix_ms;
        c.document_path = meta.document_path;
        c.saved_unix_ms = mtime_unix_ms(c.session_file);
        try {
            const Session session = load_session(c.session_file.string());
            c.mesh_path = session.mesh.path;
            c.command_count = session.commands.size();
        } catch (const std::exception& e) {
            c.error = e.what();
        }
        found.push_back(std::move(c));
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
        if (a.saved_unix_ms != b.saved_unix_ms)
            return a.saved_unix_ms > b.saved_unix_ms;
        return a.session_file < b.session_file;
    });
    return found;
}

std::string remove_candidate(const RecoveryCandidate& candidate) {
    try {
        const std::string name = candidate.session_file.filename().string();
        if (name.rfind(kPrefix, 0) != 0 || !ends_with(name, kSessionSuffix)) {
            return "remove_candidate: " + candidate.session_file.string() +
                   " is not a recovery file";
        }
        const std::string stem = name.substr(0, name.size() - std::strlen(kSessionSuffix));
        const std::string errors = remove_stem(candidate.session_file.parent_path(), stem);
        return errors.empty() ? errors : "remove_candidate: " + errors;
    } catch (const std::exception& e) {
        return std::string("remove_candidate: ") + e.what();
    }
}

RecoveryStore::RecoveryStore(fs::path dir, Clock::duration interval, ProcessIdentity owner)
    : dir_(std::move(dir)),
      interval_(interval),
      owner_(std::move(owner)),
      started_unix_ms_(unix_ms_now()) {
    std::random_device entropy;
    char token[16];
    std::snprintf(token, sizeof token, "%08x", static_cast<unsigned>(entropy()));
    stem_ = std::string(kPrefix) + std::to_string(owner_.pid) + "-" + token;
}

RecoveryStore::~RecoveryStore() {
    release_lock();
}

fs::path RecoveryStore::file(const char* suffix) const {
    return dir_ / (stem_ + suffix);
}

fs::path RecoveryStore::session_file() const {
    return file(kSessionSuffix);
}

void RecoveryStore::note_change(std::uint64_t revision) {
    revision_ = revision;
}

bool RecoveryStore::dirty() const {
    return revision_ != autosaved_revision_ && revision_ != saved_revision_;
}

bool RecoveryStore::due(Clock::time_point now) const {
    return dirty() && (!attempted_ || now - last_attempt_ >= interval_);
}

void RecoveryStore::set_document_path(std::string path) {
    if (path != document_path_) {
        document_path_ = std::move(path);
        meta_written_ = false;
    }
}

std::string RecoveryStore::acquire_lock() {
    const std::string path = file(kLockSuffix).string();
    // A finder probing the lock holds it for an instant; a finder that thought the lock file was
    // a dead editor's may unlink it under us. Retry until we hold the file that is at the path.
    for (int attempt = 0; attempt < 100; ++attempt) {
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
        if (fd < 0)
            return "cannot create " + path + ": " + std::strerror(errno);
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int error = errno;
            ::close(fd);
            if (error != EWOULDBLOCK) {
                // No flock here: finders fall back to the pid in the meta file.
                ::unlink(path.c_str());
                return "";
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
        }
        struct stat held, named;
        if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
            held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
            lock_fd_ = fd;
            return "";
        }
        ::close(fd);
    }
    return "cannot lock " + path;
}

void RecoveryStore::release_lock() {
    if (lock_fd_ >= 0) {
        ::close(lock_fd_);
        lock_fd_ = -1;
    }
}

std::string RecoveryStore::save(const Session& session, Clock::time_point now) {
    attempted_ = true;
    last_attempt_ = now;
    try {
        if (session.mesh.path.empty()) {
            // A generated mesh has no file to replay the commands on: such a file could never
            // be restored.
            return last_error_ =
                       "RecoveryStore::save: the document's mesh has no file (save the mesh "
                       "first); nothing is written";
        }
        std::error_code ec;
        if (!fs::is_directory(dir_, ec)) {
            fs::create_directories(dir_, ec);
            if (ec) {
                return last_error_ = "RecoveryStore::save: cannot create the folder " +
                                     dir_.string() + ": " + ec.message();
            }
        }
        // Sessions are the person's work: keep the folder private, also one that an older
        // lapedit (or the umask) left open. Best effort: a folder of another owner stays.
        struct stat st;
        if (::stat(dir_.c_str(), &st) == 0 && (st.st_mode & 07777) != 0700 &&
            st.st_uid == ::getuid()) {
            (void)::chmod(dir_.c_str(), 0700);
        }
        if (lock_fd_ < 0) {
            if (std::string error = acquire_lock(); !error.empty())
                return last_error_ = "RecoveryStore::save: " + error;
        }
        // The meta file before the first session file, so that a session file always has it.
        if (!meta_written_) {
            const json meta = {{"format", kRecoveryFormat},
                               {"version", kRecoveryVersion},
                               {"pid", owner_.pid},
                               {"process_start_ticks", owner_.start_ticks},
                               {"boot_id", owner_.boot_id},
                               {"started_unix_ms", started_unix_ms_},
                               {"document_path", document_path_}};
            write_file_atomically(file(kMetaSuffix).string(), meta.dump(2) + "\n",
                                  kFilePermissions);
            meta_written_ = true;
        }
        Session copy = session;
        if (!copy.mesh.path.empty() && fs::path(copy.mesh.path).is_relative())
            copy.mesh.path = fs::absolute(copy.mesh.path).lexically_normal().string();
        write_file_atomically(session_file().string(), session_to_json(copy).dump(2) + "\n",
                              kFilePermissions);
        autosaved_revision_ = revision_;
        last_error_.clear();
        return "";
    } catch (const std::exception& e) {
        return last_error_ = std::string("RecoveryStore::save: ") + e.what();
    } catch (...) {
        return last_error_ = "RecoveryStore::save: unknown error";
    }
}

std::string RecoveryStore::remove_files() {
    std::string errors;
    for (const char* suffix : {kSessionSuffix, kMetaSuffix})
        remove_file(file(suffix), errors);
    meta_written_ = false;
    return errors;
}

std::string RecoveryStore::mark_saved(std::uint64_t revision) {
    saved_revision_ = revision;
    if (revision != revision_)
        return last_error_ = "";  // newer edits are still only in the recovery file
    try {
        const std::string errors = remove_files();
        return last_error_ = errors.empty() ? errors : "RecoveryStore::mark_saved: " + errors;
    } catch (const std::exception& e) {
        return last_error_ = std::string("RecoveryStore::mark_saved: ") + e.what();
    }
}

std::string RecoveryStore::discard() {
    saved_revision_ = revision_;
    try {
        std::string errors = remove_files();
        if (lock_fd_ >= 0)
            remove_file(file(kLockSuffix), errors);  // before closing: never a free lock
        release_lock();
        return last_error_ = errors.empty() ? errors : "RecoveryStore::discard: " + errors;
    } catch (const std::exception& e) {
        release_lock();
        return last_error_ = std::string("RecoveryStore::discard: ") + e.what();
    }
}

}  // namespace lapedit
