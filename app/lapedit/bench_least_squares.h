#pragma once

//! \file Two figures of the least-squares system beyond its method's: its matrix factored in
//! both of CHOLMOD's layouts, and a handle group dragged as one affine block of its basis.

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_figures.h"

namespace lapedit {

//! The least-squares matrix LᵀL + w² SᵀS of the 26 anchors, factored in both layouts.
CholmodFigures measure_cholmod_layouts(const Mesh& mesh, const Controls& c);

//! The region (the top 4 % along the longest axis) rotated and lifted through a 4-column basis.
//! \throw SolverException if a frame is refused.
RegionFigures measure_region(const Mesh& mesh, const Controls& c, const BenchContext& ctx);

}  // namespace lapedit
