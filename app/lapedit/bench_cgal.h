#pragma once

//! \file The CGAL reference of `lapedit bench`: CGAL's Surface_mesh_deformation
//! (ORIGINAL_ARAP, Debian's libcgal-dev, header-only) on the same mesh and controls. Compiled
//! only into the lapedit executable, and only when CGAL was found at configure time
//! (bench_cgal_stub.cpp otherwise).

#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

struct CgalArapTimes {
    bool available = false;   //!< false: built without CGAL, the other fields are 0
    double preprocess_s = 0;  //!< Surface_mesh_deformation::preprocess()
    double deform_s = 0;      //!< one deform(1) with the handles at their targets (best of 3)
    //! What CGAL assembles before its factorization, the counterpart of lapedit's ARAP
    //! assembly: the constructor (its cotangent weight of every half-edge) plus the matrix
    //! preprocess() builds from them (its set_coef loop into CGAL's Eigen_sparse_matrix and
    //! the compressed matrix), run here on its own since preprocess() times it together with
    //! the factorization.
    double weights_s = 0;
    double matrix_s = 0;
    double assembly_s() const { return weights_s + matrix_s; }
};

//! Whether this build has CGAL.
bool cgal_available();

//! ROI = every vertex but `fixed`; control vertices = `handles`, moved to `targets` (#handles
//! by 3). The fixed vertices stay at rest, as lapedit's fixed anchors.
CgalArapTimes cgal_arap_times(const Mesh& mesh, const std::vector<int>& fixed,
                              const std::vector<int>& handles, const MatrixXd& targets);

}  // namespace lapedit
