#pragma once

//! \file Eigen aliases used throughout engine/geometry. One place, so every header agrees.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>

namespace lapedit {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major
using Triplet = Eigen::Triplet<double>;
using Eigen::MatrixXd;
using Eigen::MatrixXi;
using Eigen::Vector3d;
using Eigen::VectorXd;
using Eigen::VectorXi;

//! Row i of a #V by 3 matrix as a 3-vector.
inline Vector3d row3(const MatrixXd& V, int i) {
    return V.row(i).transpose();
}

}  // namespace lapedit
