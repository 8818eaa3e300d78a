#pragma once

//! \file The linear methods' detailed figures: each algorithm the bench knows seen through one
//! interface (LinearMethod), and the measurements over it.

#include <functional>
#include <optional>
#include <vector>

#include "app/lapedit/bench_controls.h"
#include "app/lapedit/bench_figures.h"
#include "engine/geometry/linalg/factorization.h"

namespace lapedit {

//! A linear method seen by the bench: prepare a structure (anchors), its factor, its solve.
struct LinearMethod {
    std::function<void(const std::vector<int>& anchors, SolverBackend backend)> prepare;
    std::function<const Factorization&()> factor;
    MethodSolve solve;
    BasisPrecompute basis;
    //! A right-hand side of the factored system (for the stock solve).
    std::function<MatrixXd()> rhs;
    //! Anchor changes by a low-rank correction of the prepared factor, where the method has
    //! them (else empty): the anchor `vertex` added, the anchor at `index` removed.
    std::function<void(int vertex)> add_anchor;
    std::function<void(int index)> remove_anchor;
    //! The basis corrected after such a change (handle_basis_update), from the anchors before.
    std::function<bool(const std::vector<int>& old, const std::vector<BasisBlock>&, HandleBasis&)>
        update_basis;
};

//! The algorithm behind `method` over `mesh` (kept by reference), if the bench knows it.
std::optional<LinearMethod> linear_algorithm(EditingMethod method, const Mesh& mesh);

//! Every LinearFigures figure of `m`.
//! \throw SolverException when the basis exceeds its cap or an anchor change is refused.
LinearFigures measure_linear(const Mesh& mesh, const Controls& c, LinearMethod& m,
                             VertexNormalsData& nd, const BenchContext& ctx);

}  // namespace lapedit
