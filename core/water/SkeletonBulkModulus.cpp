#include "core/water/SkeletonBulkModulus.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liqdem {

double skeleton_bulk_modulus(const ParticleArrays& particles, const NeighbourList& neighbours,
                             const ContactLaw& contact, double length_x, double volume) {
  if (!(volume > 0.0) || !std::isfinite(volume)) {
    std::ostringstream msg;
    msg << "skeleton_bulk_modulus needs a positive finite volume, got " << volume << " m^3";
    throw std::invalid_argument(msg.str());
  }
  double sum = 0.0;
  const NeighbourList& nl = neighbours;
  for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      Vec3 l = particles.position[j] - particles.position[i];
      l.x() += nl.image[k] * length_x;
      const double l2 = l.squaredNorm();
      const double reach = particles.radius[i] + particles.radius[j];
      if (l2 < reach * reach) sum += contact.normal_stiffness(i, j) * l2;
    }
  return sum / (9.0 * volume);
}

}  // namespace liqdem
