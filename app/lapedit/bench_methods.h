#pragma once

//! \file The editing methods' figures: every method of the method table (editing_methods.h)
//! that the bench's controls select is measured, linear ones (a handle basis) by
//! measure_linear_method, iterative ones (an iteration count) by measure_iterative_method.
//! A method whose algorithm the bench knows (its data, factor and anchor changes) gets the
//! split figures; any other through the table's PreparedSolver: its full prepares, its drag
//! frames and the anchor changes adopt() makes.

#include <vector>

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_figures.h"
#include "engine/edit/editing_methods.h"

namespace lapedit {

//! The methods the bench's controls (anchors, no region of interest) select, in table order.
std::vector<const EditingMethodDef*> benchmarked_methods();

//! True for a method that iterates (it reads an iteration count) rather than solving once.
bool is_iterative(const EditingMethodDef& def);

//! The iterations of one drag frame of an iterative method: the fewest its table entry accepts.
int frame_iterations(const EditingMethodDef& def);

//! Prepare (split), basis, drag frames, sweep frame, add/remove one anchor, the references.
//! \throw SolverException when the basis or an anchor change is refused; the method's own.
LinearFigures measure_linear_method(const EditingMethodDef& def, const Mesh& mesh,
                                    const Controls& c, VertexNormalsData& nd,
                                    const BenchContext& ctx);

//! Prepare (split), drag frames of the fewest iterations the method accepts, the global
//! step's sweep, add/remove one anchor, and CGAL where it is the method's reference.
//! \throw SolverException when an anchor change is refused; the method's own.
IterativeFigures measure_iterative_method(const EditingMethodDef& def, const Mesh& mesh,
                                          const Controls& c, VertexNormalsData& nd,
                                          const BenchContext& ctx);

}  // namespace lapedit
