#pragma once

//! \file What an editing session costs around the solves: the vertex normals of a frame, and
//! the peak memory of a session that prepares and drags least squares, then ARAP.

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_figures.h"

namespace lapedit {

//! The incidence precompute (into `nd`), the serial pass and the gather on 1 and 2 threads.
NormalsFigures measure_normals(const Mesh& mesh, VertexNormalsData& nd);

//! The bench's editing session for the peak memory, in GB: 26 anchors, least squares
//! (prepare, basis, frames), then ARAP (prepare, frames), both kept as the SolveService's
//! cache keeps them.
double session_peak_gb(const Mesh& mesh, const Controls& c, VertexNormalsData& nd,
                       const BenchContext& ctx);

}  // namespace lapedit
