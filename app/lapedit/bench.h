#pragma once

//! \file `lapedit bench`: the deformation methods on the armadillo of libcgal-demo and its two
//! 1:4 midpoint subdivisions (26K, 104K, 416K vertices) with fixed controls (cotangent,
//! 20 fixed anchors and 6 handles along the longest axis), against references measured in the
//! same run: the machine's read bandwidth (the 12-byte limit of each factor), Eigen's stock
//! SimplicialLLT and CGAL's Surface_mesh_deformation. Prints one table (markdown), or JSON with
//! each figure and its target. docs/performance.md explains every figure.

#include <string>
#include <vector>

namespace lapedit {

//! Runs the bench for the command line `args` (after "bench"); returns the exit status.
int run_bench(const std::vector<std::string>& args);

}  // namespace lapedit
