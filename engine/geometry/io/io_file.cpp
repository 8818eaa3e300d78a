// Files at the edge of the engine: input files checked before they are read (regular files of a
// bounded size only), and output files written atomically, alone or staged as a group.

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/io/io_detail.h"

namespace lapedit {
namespace {

using io_detail::quote;

// What a non-regular file is, for messages.
const char* kind_of(mode_t mode) {
    if (S_ISDIR(mode))
        return "a directory";
    if (S_ISFIFO(mode))
        return "a FIFO";
    if (S_ISCHR(mode))
        return "a character device";
    if (S_ISBLK(mode))
        return "a block device";
    if (S_ISSOCK(mode))
        return "a socket";
    if (S_ISLNK(mode))
        return "a symbolic link";
    return "not a regular file";
}

std::string directory_of(const std::string& path) {
    const auto slash = path.rfind('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

// Flushes a directory's entries (a rename's new name) to disk; best effort: some file systems
// refuse fsync on directories, and the data itself is already safe.
void sync_directory(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)::fsync(fd);
        ::close(fd);
    }
}

// The file an output path really names: `path` itself, or for a symbolic link the file it
// points to. Refuses what must never be replaced by a regular file.
std::string output_target(const std::string& path, const char* who) {
    const auto refuse = [&](const std::string& what) {
        return IOException(std::string(who) + ": cannot write " + quote(path, path.size()) + ": " +
                           what);
    };
    struct stat st;
    if (::lstat(path.c_str(), &st) != 0)
        return path;  // nothing there yet (or a folder that is missing: the write says so)
    std::string target = path;
    if (S_ISLNK(st.st_mode)) {
        std::unique_ptr<char, void (*)(void*)> resolved(::realpath(path.c_str(), nullptr),
                                                        &std::free);
        if (!resolved)
            throw refuse("it is a symbolic link to nothing (" + std::string(std::strerror(errno)) +
                         ")");
        target = resolved.get();
        if (::stat(target.c_str(), &st) != 0)
            throw refuse("it is a symbolic link to nothing");
    }
    if (!S_ISREG(st.st_mode)) {
        throw refuse(std::string("it is ") + kind_of(st.st_mode) +
                     ", and outputs are regular files only");
    }
    return target;
}

thread_local StagedWrites* active_staging = nullptr;

}  // namespace

std::string read_input_file(const std::string& path, const char* who, std::uint64_t max_bytes) {
    const auto fail = [&](const std::string& what) {
        return IOException(std::string(who) + ": cannot open " + quote(path, path.size()) + ": " +
                           what);
    };
    // O_NONBLOCK: opening a FIFO without a writer would block; fstat below refuses it anyway.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        throw fail(std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st;
    if (::fstat(fd, &st) != 0)
        throw fail(std::strerror(errno));
    if (!S_ISREG(st.st_mode)) {
        throw IOException(std::string(who) + ": " + quote(path, path.size()) + " is " +
                          kind_of(st.st_mode) + ", not a regular file");
    }
    const auto size = static_cast<std::uint64_t>(st.st_size);
    if (size > max_bytes) {
        throw IOException(std::string(who) + ": " + quote(path, path.size()) + " is " +
                          std::to_string(size) + " bytes, more than the limit of " +
                          std::to_string(max_bytes) +
                          " bytes for this kind of file (raise it with --max-input-mb / "
                          "-max_input_mb)");
    }
    // A regular file never blocks, but clear the flag anyway (network file systems).
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0)
        (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    std::string data;
    data.reserve(static_cast<std::size_t>(size));
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            throw fail(std::strerror(errno));
        if (n == 0)
            break;
        // A file that grows while it is read stops at the limit too.
        if (data.size() + static_cast<std::size_t>(n) > max_bytes) {
            throw IOException(std::string(who) + ": " + quote(path, path.size()) +
                              " grew beyond the limit of " + std::to_string(max_bytes) +
                              " bytes while it was read");
        }
        data.append(buffer, static_cast<std::size_t>(n));
    }
    return data;
}

void write_file_atomically(const std::string& path, const std::string& contents, int permissions) {
    const auto fail = [&](const std::string& what, int error) {
        return IOException("write_file_atomically: cannot write " + quote(path, path.size()) +
                           ": " + what + std::strerror(error));
    };
    const std::string target = output_target(path, "write_file_atomically");

    // A fresh temporary beside the target (same file system, so the rename is atomic).
    std::random_device entropy;
    std::string temp;
    int fd = -1;
    for (int attempt = 0; fd < 0; ++attempt) {
        char suffix[16];
        std::snprintf(suffix, sizeof suffix, ".tmp-%06x", entropy() & 0xffffffu);
        temp = target + suffix;
        // Private files never exist with wider permissions, not even for an instant.
        fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC,
                    permissions >= 0 ? 0600 : 0666);
        const int error = errno;
        if (fd < 0 && (error != EEXIST || attempt == 100)) {
            throw fail("cannot create " + quote(temp, temp.size()) + ": ", error);
        }
    }
    const auto abandon = [&](const std::string& what, int error) {
        ::close(fd);
        ::unlink(temp.c_str());
        return fail(what, error);
    };

    // An existing file keeps its permissions, unless they are given.
    struct stat existing;
    if (permissions >= 0) {
        if (::fchmod(fd, static_cast<mode_t>(permissions & 07777)) != 0) {
            const int error = errno;
            throw abandon("cannot set the permissions of the temporary: ", error);
        }
    } else if (::stat(target.c_str(), &existing) == 0 && S_ISREG(existing.st_mode)) {
        (void)::fchmod(fd, existing.st_mode & 07777);  // best effort
    }

    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            throw abandon("", error);
        }
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
        const int error = errno;
        throw abandon("", error);
    }
    if (::close(fd) != 0) {
        const int error = errno;
        ::unlink(temp.c_str());
        throw fail("", error);
    }
    if (StagedWrites* staged = StagedWrites::active()) {
        staged->add(temp, target);
        return;
    }
    if (::rename(temp.c_str(), target.c_str()) != 0) {
        const int error = errno;
        ::unlink(temp.c_str());
        throw fail("", error);
    }
    sync_directory(directory_of(target));
}

void make_output_folder(const std::string& path, const std::string& who) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(status))
        return;
    if (std::filesystem::exists(status)) {
        throw IOException(who + ": " + quote(path, path.size()) + " is " +
                          (std::filesystem::is_regular_file(status) ? "a file" : "a special file") +
                          ", not a folder");
    }
    std::filesystem::create_directories(path, ec);
    if (ec) {
        throw IOException(who + ": cannot make the folder " + quote(path, path.size()) + ": " +
                          ec.message());
    }
}

StagedWrites::StagedWrites() {
    if (active_staging)
        throw InvalidInputException("StagedWrites: one is already active on this thread");
    active_staging = this;
}

StagedWrites::~StagedWrites() {
    if (active_staging == this)
        active_staging = nullptr;
    if (!committed_) {
        for (const Entry& e : entries_)
            ::unlink(e.temporary.c_str());
    }
}

StagedWrites* StagedWrites::active() {
    return active_staging;
}

void StagedWrites::add(std::string temporary, std::string target) {
    // The same file written twice: the later contents win, the earlier temporary goes.
    for (Entry& e : entries_) {
        if (e.target == target) {
            ::unlink(e.temporary.c_str());
            e.temporary = std::move(temporary);
            return;
        }
    }
    entries_.push_back({std::move(temporary), std::move(target)});
}

void StagedWrites::commit() {
    if (active_staging == this)
        active_staging = nullptr;
    // The previous contents of each target, kept as a hard link until every rename is done.
    std::vector<std::string> backups(entries_.size());
    std::vector<char> existed(entries_.size(), 0);
    std::random_device entropy;
    const auto undo = [&](std::size_t done) {
        for (std::size_t k = 0; k < done; ++k) {
            if (!backups[k].empty())
                (void)::rename(backups[k].c_str(), entries_[k].target.c_str());
            else if (!existed[k])
                (void)::unlink(entries_[k].target.c_str());
        }
        for (std::size_t k = done; k < entries_.size(); ++k) {
            if (!backups[k].empty())
                (void)::unlink(backups[k].c_str());
            (void)::unlink(entries_[k].temporary.c_str());
        }
        committed_ = true;  // nothing is left to remove
    };
    for (std::size_t k = 0; k < entries_.size(); ++k) {
        const std::string& target = entries_[k].target;
        struct stat st;
        if (::lstat(target.c_str(), &st) != 0)
            continue;
        existed[k] = 1;
        char suffix[16];
        std::snprintf(suffix, sizeof suffix, ".bak-%06x", entropy() & 0xffffffu);
        const std::string backup = target + suffix;
        if (::link(target.c_str(), backup.c_str()) == 0)
            backups[k] = backup;
    }
    for (std::size_t k = 0; k < entries_.size(); ++k) {
        const Entry& e = entries_[k];
        if (::rename(e.temporary.c_str(), e.target.c_str()) != 0) {
            const int error = errno;
            undo(k);
            throw IOException("StagedWrites::commit: cannot write " +
                              quote(e.target, e.target.size()) + ": " + std::strerror(error) +
                              (k ? " (the outputs written before it were put back)" : ""));
        }
    }
    for (std::size_t k = 0; k < entries_.size(); ++k) {
        if (!backups[k].empty())
            (void)::unlink(backups[k].c_str());
        sync_directory(directory_of(entries_[k].target));
    }
    committed_ = true;
}

}  // namespace lapedit
