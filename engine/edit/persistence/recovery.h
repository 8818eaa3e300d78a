#pragma once

//! \file Autosave and crash recovery (docs/session-format.md, "Autosave and recovery").
//!
//! While a running editor has unsaved edits, its RecoveryStore writes the session to a recovery
//! file in the state directory, at most once per interval. A clean exit or a normal save removes
//! it, so a recovery file that outlives its editor means the editor crashed; the next start lists
//! it with find_recoverable() and offers to restore it.
//!
//! Each editor writes the files of one "stem" `recovery-<pid>-<token>` (the token keeps a reused
//! pid from overwriting a crashed editor's file):
//!   `<stem>.json`       a normal session file (save_session, load_session), written atomically
//!   `<stem>.meta.json`  who wrote it: pid, process start time, boot id, start time, document
//!   `<stem>.lock`       held with flock() for the editor's lifetime
//! An editor counts as running while its lock is held. The kernel drops the lock when the process
//! dies, however it dies, so pid reuse cannot fool this. When the lock file is missing (a temp
//! cleaner, a file system without flock), the meta's pid decides: kill(pid, 0), then the start
//! time in /proc/<pid>/stat and the boot id, so a pid reused by another process counts as dead.
//! Without /proc a reused pid looks alive and the file is kept (not offered) until that process
//! exits: the safe side.
//!
//! Nothing here throws after construction: failures come back as an error message ("" = fine), for
//! the UI to show.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/edit/persistence/session.h"

namespace lapedit {

inline constexpr const char* kRecoveryFormat = "lapedit-recovery";
inline constexpr int kRecoveryVersion = 1;

//! Where recovery files live: `$LAPEDIT_STATE_DIR` if set (tests use it), else
//! `$XDG_STATE_HOME/lapedit` (if absolute), else `$HOME/.local/state/lapedit`, else
//! `<temp>/lapedit-state-<uid>`. Only computes the path; RecoveryStore creates the folder.
std::filesystem::path default_recovery_dir();

//! Enough about a process to tell it from a later one with the same pid.
struct ProcessIdentity {
    int pid = 0;
    std::uint64_t start_ticks = 0;  //!< field 22 of /proc/<pid>/stat; 0 = unknown
    std::string boot_id;            //!< /proc/sys/kernel/random/boot_id; "" = unknown
};

//! This process.
ProcessIdentity current_process_identity();

//! False if the process is gone: no such pid (kill(pid, 0) gives ESRCH), a zombie, another
//! start time (the pid was reused) or another boot. Unknown fields are not compared.
bool process_is_running(const ProcessIdentity& process);

//! A recovery file left by an editor that is no longer running.
struct RecoveryCandidate {
    std::filesystem::path session_file;  //!< `<stem>.json`: restore with load_session()
    int pid = 0;                         //!< of the editor that wrote it
    std::string mesh_path;               //!< the session's mesh.path (absolute)
    std::size_t command_count = 0;
    std::int64_t saved_unix_ms = 0;    //!< when the file was last written (its mtime)
    std::int64_t started_unix_ms = 0;  //!< when that editor started; 0 = unknown
    std::string document_path;         //!< the session file it was editing; "" = never saved
    //! Non-empty: the file is damaged and cannot be restored; says why (the load_session
    //! error). mesh_path and command_count are then empty / 0.
    std::string error;

    bool damaged() const { return !error.empty(); }
};

//! Whether `path`'s name is one of a RecoveryStore's files (`recovery-<pid>-<token>.json`,
//! its meta, lock or a temporary): internal files, never a document the person opened or saved
//! (Recent files leaves them out).
bool is_recovery_file(const std::filesystem::path& path);

//! The recovery files in `dir` whose editors are not running, newest first; damaged ones are
//! listed with the reason in `error`. A missing `dir` gives none. Leftovers of dead editors with
//! nothing to restore (a lock or meta file without a session, a temporary from an interrupted
//! write) are removed on the way.
//! \param error set to why `dir` could not be listed ("" otherwise), if given.
std::vector<RecoveryCandidate> find_recoverable(const std::filesystem::path& dir,
                                                std::string* error = nullptr);

//! Removes a candidate's files (after it was restored, or declined). Returns "" or the error.
std::string remove_candidate(const RecoveryCandidate& candidate);

//! The autosave of one running editor. The caller counts revisions: any number that changes on
//! every edit (execute, undo, redo) and is the same while nothing changes. Time is passed in.
//! \code
//!   RecoveryStore recovery(default_recovery_dir());   // once, at start
//!   recovery.note_change(++revision);                 // after every edit
//!   if (recovery.due(now))                            // every frame
//!       error = recovery.save(current_session(), now);
//!   recovery.mark_saved(revision);                    // after a normal save
//!   recovery.discard();                               // on a clean exit
//! \endcode
class RecoveryStore {
public:
    using Clock = std::chrono::steady_clock;

    //! Creates nothing yet: the folder and files appear at the first save().
    //! \param interval the least time between two writes.
    //! \param owner who the files say wrote them (tests pretend to be another process).
    explicit RecoveryStore(std::filesystem::path dir,
                           Clock::duration interval = std::chrono::seconds(3),
                           ProcessIdentity owner = current_process_identity());
    //! Releases the lock and keeps the files, as a crash would: call discard() on a clean exit.
    ~RecoveryStore();
    RecoveryStore(const RecoveryStore&) = delete;
    RecoveryStore& operator=(const RecoveryStore&) = delete;

    //! The document is now at `revision`. The store starts clean at revision 0.
    void note_change(std::uint64_t revision);

    //! True when the noted revision is neither autosaved nor saved by the person, and the last
    //! write (or failed attempt) is at least one interval before `now`. The first change after a
    //! quiet interval is due at once; a burst of changes is written once per interval.
    bool due(Clock::time_point now) const;

    //! Writes `session` (the document at the last noted revision) to the recovery file, through a
    //! temporary file and a rename: a failed write leaves the previous recovery file as it was.
    //! A relative mesh.path is made absolute (against the current directory). Counts as an
    //! attempt for due() even when it fails, so a full disk is retried once per interval.
    //! \return "" or the error (folder not writable, disk full, ...); never throws.
    std::string save(const Session& session, Clock::time_point now);

    //! The person saved the document at `revision`: if that is the noted revision, nothing is
    //! left to recover and the recovery files go (the lock stays). Returns "" or the error.
    std::string mark_saved(std::uint64_t revision);

    //! Clean exit (or the document was closed): removes every file of this store and releases
    //! the lock. The store can be used again afterwards. Returns "" or the error.
    std::string discard();

    //! The session file the person is editing ("" = never saved), recorded in the meta file so
    //! that a restore knows where the document belongs. Written with the next save().
    void set_document_path(std::string path);

    //! True while the noted revision is not safely on disk (recovery file or person's save).
    bool dirty() const;
    const std::filesystem::path& dir() const { return dir_; }
    //! Where save() writes (`<dir>/<stem>.json`).
    std::filesystem::path session_file() const;
    //! The error of the last save / mark_saved / discard ("" after a success).
    const std::string& last_error() const { return last_error_; }

private:
    std::filesystem::path file(const char* suffix) const;
    std::string acquire_lock();
    void release_lock();
    std::string remove_files();

    std::filesystem::path dir_;
    Clock::duration interval_;
    ProcessIdentity owner_;
    std::int64_t started_unix_ms_ = 0;
    std::string stem_;
    std::string document_path_;
    int lock_fd_ = -1;
    bool meta_written_ = false;  // the meta file holds owner_ and document_path_
    std::uint64_t revision_ = 0;
    std::uint64_t autosaved_revision_ = 0;
    std::uint64_t saved_revision_ = 0;
    bool attempted_ = false;
    Clock::time_point last_attempt_{};
    std::string last_error_;
};

}  // namespace lapedit
