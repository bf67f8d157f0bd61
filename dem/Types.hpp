#pragma once
// Basic types of the particle engine. SI units throughout: m, s, kg, N, Pa, rad.
#include <Eigen/Core>

namespace rockslide::dem {

using Vec3 = Eigen::Vector3d;

}  // namespace rockslide::dem
