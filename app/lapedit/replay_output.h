#pragma once

//! \file Where `lapedit replay` writes: a session's files staged in a hidden folder and moved
//! into DIR all at once (StagedOutput), and what in DIR replay may replace (OutputOwnership:
//! the files its manifest lists, never an input of the session).

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace lapedit {

//! Inside a staging folder: report.json's per-command entries while the session runs.
inline constexpr const char* kCommandLogName = ".lapedit-report-commands";
//! What the last replay into DIR wrote there (names, sizes, SHA-256): the files it may replace.
inline constexpr const char* kManifestName = ".lapedit-replay-manifest.json";

//! DIR as an absolute path without a trailing separator ("out/" -> "/abs/out").
std::filesystem::path output_dir(const std::filesystem::path& dir);

//! A file a session reads: replay never writes over one.
struct ReplayInput {
    std::string what;  //!< "the session file", "the session's mesh", ...
    std::filesystem::path path;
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
    OutputOwnership(const std::filesystem::path& dir, std::vector<ReplayInput> inputs,
                    bool overwrite);

    //! Checks that replay may put `name` (a file or folder directly in DIR) there; `where`
    //! starts the message ("command 3 (screenshot): "). A name DIR does not hold is free.
    //! \throw InvalidInputException naming the file: an input of the session (always); a file
    //! replay did not write or that changed since (unless --overwrite, then it is replaced()).
    void check(const std::string& name, const std::string& where = "");

    //! Forgets what check() found, so that the next checks look at DIR again (before a commit:
    //! the user may have changed a file while the session replayed).
    void recheck() { checked_.clear(); }

    //! The names check() let --overwrite replace although replay did not write them.
    const std::vector<std::string>& replaced() const { return replaced_; }

    //! The manifest of this replay: every file staged in `staging` under `names` (their sizes
    //! and SHA-256), and the last manifest's entries under the names this replay does not write.
    std::string manifest_text(const std::filesystem::path& staging,
                              const std::vector<std::filesystem::path>& names) const;

private:
    enum class FileState { Ours, NotWritten, Changed };

    void read_manifest();
    //! "is the session's mesh" / "holds the session file (shots/s.json)" when `target` is (or
    //! holds) an input, compared by device and inode so that links count; else "".
    std::string input_at(const std::filesystem::path& target,
                         const std::filesystem::file_status& st) const;
    //! Why `name` in DIR is not replay's to replace ("" when it is), to follow its path.
    std::string not_ours(const std::string& name, const std::filesystem::file_status& st) const;
    //! Whether the regular file `rel` is what the manifest says replay wrote there.
    FileState file_state(const std::string& rel) const;

    std::filesystem::path dir_;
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
//! gets a random suffix) and carries a marker file (the pid and a random token), so replay
//! tells its own staging folders from anything else: only a folder holding that marker, whose
//! pid is gone, is removed as one a killed replay left behind.
class StagedOutput {
public:
    explicit StagedOutput(const std::filesystem::path& dir);
    ~StagedOutput();
    StagedOutput(const StagedOutput&) = delete;
    StagedOutput& operator=(const StagedOutput&) = delete;

    //! Where to write `relative` (e.g. "shots/001_add_anchor.png") now; its folder exists.
    std::string path(const std::string& relative) const;

    //! The staging folder (the marker and the commit's folder aside are in it too).
    const std::filesystem::path& staging() const { return staging_; }

    //! The files and folders staged so far, each to appear under its name in DIR.
    std::vector<std::filesystem::path> names() const;

    //! Moves every staged file into DIR; a staged folder (shots/) replaces DIR's. All or
    //! nothing: what DIR held under those names is first moved aside into the staging folder,
    //! and put back if a move fails. The caller has checked that DIR's entries under these
    //! names are replay's to replace (OutputOwnership).
    void commit();

private:
    std::filesystem::path make_staging(const std::filesystem::path& parent,
                                       const std::string& name);

    std::filesystem::path dir_, staging_;
    std::string token_;
    bool into_existing_ = false;
    bool committed_ = false;
    bool marker_removed_ = false;
};

}  // namespace lapedit
