#include "core/integration/StableTimeStep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace liqdem {

double explicit_stable_time_step(const ParticleArrays& p, const ContactLaw& law,
                                 double added_stiffness) {
  constexpr double kMaxContacts = 12.0;  // kissing number: contacts the lightest sphere can have
  double m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.inv_mass[i] > 0) m_min = std::min(m_min, p.mass[i]);
  if (!std::isfinite(m_min)) return std::numeric_limits<double>::infinity();
  const double kn = law.max_normal_stiffness();
  const double kc = std::max(kn, 3.5 * law.shear_ratio() * kn);
  const double omega2 = (2.0 * kMaxContacts * kc + added_stiffness) / m_min;
  return 2.0 / std::sqrt(omega2);
}

}  // namespace liqdem
