#pragma once

//! \file The bench's outputs: the targets, the JSON (docs/bench.json is
//! one), the markdown table and the log-log plot.

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/lapedit/bench_figures.h"

namespace lapedit {

//! One target: `value` must be at most `target` (a ratio, or GB).
struct Target {
    std::string name, size;
    double value, target;
    std::string unit;
};

//! The targets at one size, in the order the JSON and the table list them.
std::vector<Target> targets_of(const SizeFigures& s, const BenchContext& ctx);

//! `v` with `digits` decimals; "–" when it is not finite.
std::string fixed(double v, int digits);
//! `seconds` in ms, with fewer decimals the longer it is.
std::string ms(double seconds);

//! The run as JSON: machine, frames, every size's figures, the targets.
nlohmann::json to_json(const std::vector<SizeFigures>& sizes, const BenchContext& ctx,
                       const std::string& mesh_path);

//! The run as markdown: one row per figure (a column per size), then the targets.
void print_table(std::ostream& out, const std::vector<SizeFigures>& sizes, const BenchContext& ctx);

//! Drag frame time against vertex count, log-log, as PNG.
void write_plot(const std::string& path, const std::vector<SizeFigures>& sizes);

}  // namespace lapedit
