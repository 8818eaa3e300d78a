#pragma once

//! \file Private to factorization.cpp and factorization_analyses.cpp: the process-wide store of
//! kept CHOLMOD analyses behind keep_analysis(), KeepAnalysesScope and AnalysisOnlyScope
//! (factorization.h), as Factorization::compute() reaches it.

#include <cholmod.h>

#include "engine/geometry/core/types.h"
#include "engine/geometry/linalg/factorization.h"

namespace lapedit::detail {

//! What compute() on this thread does with the analysis it makes.
enum class KeepMode {
    None,          //!< only looks for a kept one
    Keep,          //!< keeps it (KeepAnalysesScope)
    AnalysisOnly,  //!< keeps it and stops there (AnalysisOnlyScope)
};

//! The mode the scopes alive on this thread set.
KeepMode keep_mode();

//! A copy of the analysis kept for A's pattern under `layout`, allocated through `common`;
//! null if none is kept. Marks it most recently used.
cholmod_factor* copy_kept_analysis(const SparseMatrix& A, CholmodLayout layout,
                                   cholmod_common* common);

//! Keeps a copy of the symbolic factor L of A's pattern (made by cholmod_analyze), unless one
//! is kept or it alone is over kept_analyses_max_bytes.
void keep_analysis_of(const SparseMatrix& A, CholmodLayout layout, cholmod_factor* L);

}  // namespace lapedit::detail
