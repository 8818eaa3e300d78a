#pragma once

//! \file The bench's outputs: the targets, the JSON (docs/bench.json is
//! one), the markdown table and the log-log plot, drawn at the end of a run or from its JSON.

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

//! Drag frame time against vertex count, log-log, as PNG: the kernels' frames, the editor
//! path's handle previews and ARAP's editor move, the references dashed (the least-squares
//! factor's 12-byte limit, the editor's frame limit of one moved column, Eigen, CGAL). A series
//! with no measured figure is left out.
//! \throw IOException if the file cannot be written.
void write_plot(const std::string& path, const std::vector<SizeFigures>& sizes,
                const BenchContext& ctx);

//! The figures write_plot reads, from the JSON of a run (`lapedit bench --json=FILE`) at `path`:
//! the read bandwidth and each size's vertex count, and per method the figures of its series.
//! A method (or the editor path) a size's object does not have leaves its series out there, as
//! does a figure the run wrote as null (unmeasured). Read through parse_json_bounded.
//! \throw IOException "lapedit bench: <path> ..." for a file that cannot be read or is not JSON
//! (naming where the parser stopped, as sizes[1].arap.local_step_s); InvalidInputException
//! "lapedit bench: <path>: \"<field>\" ..." for a field that is missing or of the wrong type.
std::vector<SizeFigures> read_plot_figures(const std::string& path, BenchContext& ctx);

}  // namespace lapedit
