#include "core/geometry/LatticePacking.hpp"

#include <random>
#include <stdexcept>
#include <string>

namespace liqdem {

ParticleArrays LatticePacking::generate(const LogNormalRadii& radii, double density,
                                        std::uint64_t seed) const {
  if (counts[0] < 1 || counts[1] < 1 || counts[2] < 1)
    throw std::invalid_argument("lattice: counts must all be >= 1");
  if (!(jitter >= 0 && jitter < 0.5)) throw std::invalid_argument("lattice: jitter must lie in [0, 0.5)");
  // Two neighbours jittered towards each other keep spacing (1 - 2 jitter) between centres.
  const double closest = spacing.minCoeff() * (1 - 2 * jitter);
  if (!(closest >= 2 * radii.max))
    throw std::invalid_argument("lattice: spacing x (1 - 2 jitter) = " + std::to_string(closest) +
                                " m is below the largest diameter " + std::to_string(2 * radii.max) +
                                " m, so neighbouring elements could overlap");
  if (!(density > 0)) throw std::invalid_argument("lattice: density must be > 0");
  const std::size_t n = static_cast<std::size_t>(counts[0]) * counts[1] * counts[2];
  const std::vector<double> r = radii.draw(n, seed);
  // A second stream (seed + 1) for positions keeps the radii independent of the jitter setting.
  std::mt19937_64 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ParticleArrays p;
  std::size_t k = 0;
  for (int z = 0; z < counts[2]; ++z)
    for (int y = 0; y < counts[1]; ++y)
      for (int x = 0; x < counts[0]; ++x) {
        const Vec3 offset = jitter * spacing.cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
        p.add(origin + spacing.cwiseProduct(Vec3(x, y, z)) + offset, r[k], density);
        ++k;
      }
  return p;
}

}  // namespace liqdem
