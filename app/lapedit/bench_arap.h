#pragma once

//! \file ARAP's detailed figures, with CGAL's Surface_mesh_deformation as its reference.

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_figures.h"

namespace lapedit {

//! Every IterativeFigures figure of ARAP, drag frames of `iterations` iterations.
//! \throw SolverException when a handle change is refused; arap_precompute's.
IterativeFigures measure_arap(const Mesh& mesh, const Controls& c, int iterations,
                              VertexNormalsData& nd, const BenchContext& ctx);

}  // namespace lapedit
