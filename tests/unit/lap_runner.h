#pragma once

//! \file Runs `lap` in-process for the command-line tests.

#include <string>
#include <vector>

namespace lapedit::test {

//! What `lap` printed and returned.
struct LapRun {
    int code;
    std::string out, err;
};

//! Runs `lap` with these arguments, headless (DISPLAY unset).
LapRun lap_cli(const std::vector<std::string>& args);

}  // namespace lapedit::test
