#pragma once
#include <array>
#include <cstdint>

#include "core/geometry/LogNormalRadii.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// The paper's initial specimen: elements at the corners of a 3-D grid, radii log-normal, before
// they fall under gravity. A jitter moves each centre randomly within the room its radius leaves,
// breaking the lattice's symmetry so the packing is random.
struct LatticePacking {
  Vec3 origin = Vec3::Zero();            // centre of the first element
  std::array<int, 3> counts{10, 10, 10}; // elements along x, y, z
  double spacing = 3.2e-3;               // m between lattice corners; >= the largest diameter
  double jitter = 0.0;                   // fraction in [0, 1) of the free room used

  // Throws std::invalid_argument naming the field when the lattice cannot hold the radii.
  ParticleArrays generate(const LogNormalRadii& radii, double density, std::uint64_t seed) const;
};

}  // namespace liqdem
