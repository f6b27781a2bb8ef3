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
  for_each_touching_pair(neighbours, particles, length_x,
                         [&](std::size_t i, std::size_t j, std::size_t, const Vec3& branch) {
                           sum += contact.normal_stiffness(i, j) * branch.squaredNorm();
                         });
  return sum / (9.0 * volume);
}

}  // namespace liqdem
