#pragma once

//! \file `lapedit replay`'s report.json: the per-command entries logged to a staged file while
//! the session runs and spliced into the report at the end, and the timings it records.

#include <chrono>
#include <cstddef>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/lapedit/replay.h"
#include "engine/edit/solve_path.h"

namespace lapedit {

//! Milliseconds from `t` to now.
inline double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

//! The report's name of a screenshot mode: "none", "marked", "every".
const char* to_string(ReplayScreenshots mode);

//! `counts` as report.json writes them: {"previews": {path: n}, "commits": {path: n},
//! "preview_structures": {how: n}, "commit_structures": {how: n}}, zero counts left out.
nlohmann::json solve_path_json(const SolvePathCounts& counts);

//! report.json's "commands" array, written entry by entry into a staged file while the session
//! runs and spliced into the report at the end, so the report costs no memory per command.
class CommandLog {
public:
    //! \throw IOException if `path` cannot be written.
    explicit CommandLog(std::string path);
    //! Appends one command's entry.
    void add(const nlohmann::json& entry) {
        file_ << (count_++ ? ",\n    " : "\n    ") << entry.dump();
    }
    //! Writes `report` (without "commands") with the logged entries as its "commands" array
    //! into `report_path` (in the staging folder), flushed to the disk, and removes the log.
    //! \throw IOException if the report cannot be written.
    void write_report(nlohmann::json report, const std::string& report_path);

private:
    std::string path_;
    std::ofstream file_;
    size_t count_ = 0;
};

}  // namespace lapedit
