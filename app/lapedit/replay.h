#pragma once

//! \file `lapedit replay`: runs saved sessions with no display through the same Editor (and so
//! the same SolveService) as the interactive editor, waiting for each command's work.

#include <string>
#include <vector>

namespace lapedit {

//! `lapedit replay a.json [b.json ...] --out DIR [--force]`. Writes per session DIR/<name>/:
//! final.off (the final positions), field.txt (the shown field, if any), uv.txt (the last
//! parameterization, if any) and report.json (per-command timings and results).
//! \return the exit code (0 when every session replayed).
int replay_main(const std::vector<std::string>& args);

}  // namespace lapedit
