#pragma once

//! \file A ray in world space: the shared vocabulary of the camera and the picker (GL-free).

#include <Eigen/Core>

namespace lapedit {

//! Points origin + t·direction for t >= 0. `direction` need not be unit length; hit distances
//! are measured in multiples of it.
struct Ray {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();

    Eigen::Vector3d at(double t) const { return origin + t * direction; }
};

}  // namespace lapedit
