#pragma once

//! \file Runs what a parsed `lap` command line asks for. Every computation is an engine
//! function; this file only sequences them, times them (-v) and writes the outputs, after all
//! of them succeeded (a failed run writes nothing).

#include <iosfwd>

#include "app/lap/lap_options.h"

namespace lapedit::lap {

//! Runs `lap` with parsed options; messages go to `out` and errors to `err`.
//! \return the process exit code: 0 on success, 1 on a lapedit error, 2 on a usage error.
int run_lap(const LapOptions& options, std::ostream& out, std::ostream& err);

//! Parses and runs; the whole of `lap`'s main().
int lap_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace lapedit::lap
