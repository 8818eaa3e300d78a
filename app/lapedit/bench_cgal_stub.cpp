// Built instead of bench_cgal.cpp when CGAL is not installed: the bench runs without the CGAL
// column (its targets then report no value).
#include "app/lapedit/bench_cgal.h"

namespace lapedit {

bool cgal_available() {
    return false;
}

CgalArapTimes cgal_arap_times(const Mesh&, const std::vector<int>&, const std::vector<int>&,
                              const MatrixXd&) {
    return {};
}

}  // namespace lapedit
