#pragma once
// One vector type for the whole core: Eigen's fixed 3-vector (no alignment requirement, so it can
// sit in std::vector without an aligned allocator).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace liqdem {
using Vec3 = Eigen::Vector3d;
}  // namespace liqdem
