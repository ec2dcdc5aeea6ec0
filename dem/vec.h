// Small fixed-size vector type used throughout dem/ (Eigen, no alignment requirements).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace grainflow::dem {

using Vec3 = Eigen::Vector3d;

}  // namespace grainflow::dem
