#pragma once

//! \file The figures `lapedit bench` measures, one struct per part (seconds unless named
//! otherwise), and the run's context. docs/performance.md explains every figure.

#include <string>
#include <utility>
#include <vector>

#include "app/lapedit/bench_editor_path.h"
#include "app/lapedit/bench_timing.h"
#include "app/lapedit/bench_ui.h"
#include "engine/edit/editing_methods.h"
#include "engine/geometry/linalg/factorization.h"

namespace lapedit {

//! What every method's figures have: its prepare split, its factor's size against the
//! machine, one anchor added and removed (by the method's correction, and by full prepares), and
//! the normals of a drag frame (median).
struct MethodFigures {
    double assemble = kNotMeasured, analyze = kNotMeasured, factor = kNotMeasured;
    double nnz = kNotMeasured, limit = kNotMeasured;  //!< entries of L; 12-byte limit
    double add = kNotMeasured, add_full = kNotMeasured, remove = kNotMeasured,
           remove_full = kNotMeasured;
    double normals = kNotMeasured;
};

//! One linear method's figures at one size.
struct LinearFigures : MethodFigures {
    double basis = kNotMeasured;
    //! Per frame, median.
    double product = kNotMeasured, buffer = kNotMeasured;
    double sweep_frame = kNotMeasured;  //!< the method's own solve
    //! Eigen's SimplicialLLT analyse+factor, and its solve.
    double eigen_factor = kNotMeasured, eigen_solve = kNotMeasured;
    double basis_difference = kNotMeasured;  //!< vs the method's solve, relative
    double prepare() const { return assemble + analyze + factor + basis; }
    double frame() const { return product + normals + buffer; }
};

//! One iterative method's figures at one size (ARAP).
struct IterativeFigures : MethodFigures {
    double local = kNotMeasured, global = kNotMeasured, sweep = kNotMeasured;
    double frame = kNotMeasured;  //!< the whole solve of a drag frame (fewest iterations), median
    //! CGAL's Surface_mesh_deformation on the same controls (ARAP's reference).
    double cgal_preprocess = kNotMeasured, cgal_deform = kNotMeasured;
    //! CGAL's counterpart of `assemble`: its constructor's half-edge weights plus the matrix
    //! its preprocess() builds from them, without the factorization (bench_cgal.h).
    double cgal_assembly = kNotMeasured;
    double prepare() const { return assemble + analyze + factor; }
};

//! CHOLMOD's two factor layouts on the least-squares matrix (OpenBLAS under the supernodal
//! one), and what Auto picks.
struct LayoutFigures {
    double analyze = kNotMeasured, factor = kNotMeasured, sweep = kNotMeasured,
           backend_solve = kNotMeasured;
};
struct CholmodFigures {
    LayoutFigures supernodal, simplicial;
    bool auto_supernodal = false;
};

//! A handle group dragged through the least-squares basis: the region (every vertex in the
//! top 4 % along the longest axis) as one affine block, 4 columns, against one column per
//! vertex.
struct RegionFigures {
    int vertices = 0;
    double basis = kNotMeasured, frame = kNotMeasured;  //!< the 4 columns; one frame (median)
    double per_vertex_bytes = kNotMeasured;             //!< G with one column per region vertex
    double difference = kNotMeasured;                   //!< vs the method's solve, relative
};

//! The vertex normals of a frame: the incidence built once per mesh, the one-off serial pass
//! over the faces, and the gather on 1 and 2 threads.
struct NormalsFigures {
    double precompute = kNotMeasured, serial = kNotMeasured, gather1 = kNotMeasured,
           gather2 = kNotMeasured;
};

//! Everything measured at one size. The methods are those of the method table that the bench's
//! controls select, in table order.
struct SizeFigures {
    int vertices = 0;
    std::string label;
    NormalsFigures normals;
    UiFrameFigures ui;  //!< measured at the run's largest size only
    bool ui_measured = false;
    std::vector<std::string> skipped;  //!< the parts that could not be measured, and why
    std::vector<std::pair<EditingMethod, LinearFigures>> linear;
    std::vector<std::pair<EditingMethod, IterativeFigures>> iterative;
    CholmodFigures cholmod;
    RegionFigures region;
    std::vector<std::pair<EditingMethod, EditorPathFigures>> editor_path;
    double session_peak_gb = kNotMeasured;

    //! The figures of `method`; unmeasured figures if the run has none.
    const LinearFigures& linear_of(EditingMethod method) const;
    const IterativeFigures& iterative_of(EditingMethod method) const;
};

//! What every part of a run reads.
struct BenchContext {
    double bandwidth_gbs = 0;
    int frames = 100;
    bool cgal = false;
};

//! The time of reading a factor with `nnz` entries twice (forward and back) at 12 bytes each
//! at the machine's read bandwidth.
inline double limit_seconds(double nnz, const BenchContext& ctx) {
    return 2.0 * 12.0 * nnz / (ctx.bandwidth_gbs * 1e9);
}

//! Splits a prepare of `total_s` seconds by the factorization `F` it made (assemble, analyze,
//! factor) and sets the factor's size and its 12-byte limit.
void factor_figures(double total_s, const Factorization& F, const BenchContext& ctx,
                    MethodFigures& r);

//! The name a method's rows and targets print ("least squares", "bi-Laplacian"); the method
//! table's name for a method the bench has no label of.
std::string method_label(EditingMethod method);

}  // namespace lapedit
