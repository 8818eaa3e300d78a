#include "app/lapedit/replay_report.h"

#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

//! Flushes `path` to the disk (the staged files are renamed into DIR later).
bool fsync_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return false;
    const bool ok = ::fsync(fd) == 0;
    ::close(fd);
    return ok;
}

//! The counts that are not zero, by the name of their path (counts[i] is E's value i).
template <class E>
json counts_by_name(const int* counts, int n) {
    json j = json::object();
    for (int i = 0; i < n; ++i) {
        if (counts[i] != 0)
            j[to_string(static_cast<E>(i))] = counts[i];
    }
    return j;
}

}  // namespace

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

json solve_path_json(const SolvePathCounts& c) {
    return {
        {"previews", counts_by_name<SolvePath>(c.preview, kSolvePaths)},
        {"commits", counts_by_name<SolvePath>(c.commit, kSolvePaths)},
        {"preview_structures", counts_by_name<StructurePath>(c.preview_structure, kStructurePaths)},
        {"commit_structures", counts_by_name<StructurePath>(c.commit_structure, kStructurePaths)}};
}

CommandLog::CommandLog(std::string path) : path_(std::move(path)), file_(path_) {
    if (!file_)
        throw IOException("replay: cannot write " + path_);
}

void CommandLog::write_report(json report, const std::string& report_path) {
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

}  // namespace lapedit
