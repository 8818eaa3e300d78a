#pragma once

//! \file The kept symbolic analyses' use count (factorization.h: keep_analysis), for tests that
//! check by counting, not timing, that a factorization started from a kept analysis.

namespace lapedit {

//! How many Factorization::compute() calls of this process started from a kept analysis and
//! went on to factor (those under an AnalysisOnlyScope, which stop at the analysis, are not
//! counted).
int kept_analysis_uses();

}  // namespace lapedit
