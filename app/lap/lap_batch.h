#pragma once

//! \file Runs what a parsed `lap` command line asks for. Every computation is an engine
//! function; this file only sequences them, times them (-v) and writes the outputs, after all
//! of them succeeded (a failed run writes nothing).

#include <functional>
#include <iosfwd>

#include "app/lap/lap_options.h"

namespace lapedit::lap {

//! Runs `lap` with parsed options; messages go to `out` and errors to `err`.
//! \return the process exit code: 0 on success, 1 on a lapedit error, 2 on a usage error.
//! Opens the editor for a command line without -batch (app/lap/main.cpp supplies it when the
//! build has the editor); returns the exit code.
using EditorLauncher = std::function<int(const LapOptions&)>;

int run_lap(const LapOptions& options, std::ostream& out, std::ostream& err,
            const EditorLauncher& editor = {});

//! Parses and runs; the whole of `lap`'s main().
int lap_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
             const EditorLauncher& editor = {});

}  // namespace lapedit::lap
