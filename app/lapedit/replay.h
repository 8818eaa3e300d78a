#pragma once

//! \file `lapedit replay`: runs saved sessions with no display through the same Editor (and so
//! the same SolveService) as the interactive editor, waiting for each command's work, and
//! renders the screenshots a session marks headlessly (EGL surfaceless) through the same
//! DocumentScene as the editor window.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/geometry/io/io.h"
#include "engine/geometry/operators/spectral.h"

namespace lapedit {

//! Which images a replay writes.
enum class ReplayScreenshots {
    None,    //!< no images (and no GL)
    Marked,  //!< each `screenshot` command's image, plus final.png
    Every,   //!< as Marked, plus shots/NNN_<type>.png after every command
};

struct ReplayOptions {
    std::string out;  //!< output directory (one session), or its parent (several)
    int width = 800;  //!< --size: final.png, shots/ and screenshots without a size of their own
    int height = 600;
    ReplayScreenshots screenshots = ReplayScreenshots::Marked;
    bool force = false;  //!< replay on a mesh file whose SHA-256 differs
    //! --overwrite: replace files in DIR that the last replay there did not write (its manifest).
    bool overwrite = false;
    //! --max-input-mb: the largest session and mesh file read (docs/robustness.md).
    std::uint64_t max_session_bytes = kDefaultMaxSessionBytes;
    std::uint64_t max_mesh_bytes = kDefaultMaxMeshBytes;
    //! --max-spectral-mb, --max-spectral-minutes: the eigenvector field's budget.
    SpectralBudget spectral_budget = default_spectral_budget();
};

//! The output folder of each session of a batch: DIR/<file name without .json>, where a name
//! that is not a plain folder name ("", ".", "..", from `...json`) becomes "session-<index>",
//! and a name taken by an earlier session of the batch gets "-2", "-3", ...: a batch writes
//! only inside DIR, and no session overwrites another's folder. One session: DIR itself.
std::vector<std::string> replay_output_dirs(const std::vector<std::string>& sessions,
                                            const std::string& out);

//! Parses `--size`'s "WxH" (each in [16, 8192], the `screenshot` command's range).
//! \throw InvalidInputException quoting the text and saying what is expected.
void parse_image_size(const std::string& text, int& width, int& height);

//! Replays each session into options.out (DIR/<session name>/ when there are several), printing
//! one line per session and the errors of those that fail.
//! \return 0 when every session replayed, else 1.
int replay_sessions(const std::vector<std::string>& sessions, const ReplayOptions& options);

//! `lapedit replay a.json [b.json ...] --out DIR [--size WxH] [--screenshots none|marked|every]
//! [--force] [--overwrite] [--max-input-mb N]`. Writes per session DIR/ (one session) or
//! DIR/<session name>/ (several):
//! final.off (the final positions), field.txt (the shown field, if any), uv.txt (the last
//! parameterization, if any), the marked screenshots, final.png, shots/ (`every`) and
//! report.json (per-command timings and results, per-image sizes and timings), and
//! .lapedit-replay-manifest.json (what it wrote: the only files a later replay there replaces
//! without --overwrite). A session's files appear only once it replayed completely; a file it
//! did not write, or an input of the session, is never replaced (refused by name).
//! \return the exit code: 0 when every session replayed, 1 if one failed, 2 for a usage error.
int replay_main(const std::vector<std::string>& args);

}  // namespace lapedit
