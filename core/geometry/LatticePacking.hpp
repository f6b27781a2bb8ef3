#pragma once
#include <array>
#include <cstdint>

#include "core/geometry/LogNormalRadii.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// The paper's initial specimen: elements at the corners of a 3-D grid, radii log-normal, before
// they fall under gravity. A jitter moves each corner randomly by up to +- jitter x spacing per
// axis, breaking the lattice's symmetry so the packing is random.
struct LatticePacking {
  Vec3 origin = Vec3::Zero();                   // m, centre of the first element
  std::array<int, 3> counts{10, 10, 10};        // elements along x, y, z
  Vec3 spacing = Vec3::Constant(3.2e-3);        // m between neighbouring corners
  double jitter = 0.0;                          // fraction of the spacing, in [0, 0.5)

  std::int64_t count() const { return std::int64_t{counts[0]} * counts[1] * counts[2]; }

  // Throws std::invalid_argument naming the field when the lattice cannot hold the radii.
  ParticleArrays generate(const LogNormalRadii& radii, double density, std::uint64_t seed) const;
};

}  // namespace liqdem
