#include "core/contact/ContactLaw.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace liqdem {

namespace {
[[noreturn]] void refuse(const std::string& what) {
  throw std::invalid_argument("contact: " + what);
}
}  // namespace

void ContactParameters::check() const {
  if (source == StiffnessSource::Direct) {
    if (!(normal_stiffness > 0)) refuse("normal_stiffness must be > 0 N/m");
    if (!(shear_stiffness >= 0)) refuse("shear_stiffness must be >= 0 N/m");
  } else {
    if (!(young_modulus > 0)) refuse("young_modulus must be > 0 Pa");
    if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
      refuse("poisson_ratio must lie in (-1, 0.5), got " + std::to_string(poisson_ratio));
  }
  if (!(damping_ratio >= 0 && damping_ratio < 1))
    refuse("damping_ratio must lie in [0, 1), got " + std::to_string(damping_ratio));
  if (!(friction >= 0)) refuse("friction must be >= 0");
  if (!(wall_friction >= 0)) refuse("wall_friction must be >= 0");
}

double ContactParameters::shear_to_normal_ratio() const {
  if (source == StiffnessSource::Direct) return shear_stiffness / normal_stiffness;
  return 1.0 / (2.0 * (1.0 + poisson_ratio));  // G / E
}

ImpactSolution spring_dashpot_impact(double zeta) {
  // x(t) = v0/wd e^{-zeta w t} sin(wd t); the force k x + c x' vanishes where
  // tan(wd t) = -2 zeta sqrt(1 - zeta^2) / (1 - 2 zeta^2).
  const double s = std::sqrt(1.0 - zeta * zeta);
  const double phase = std::numbers::pi - std::atan2(2.0 * zeta * s, 1.0 - 2.0 * zeta * zeta);
  const double t = phase / s;  // in units of 1 / w
  const double rebound = -std::exp(-zeta * t) * (std::cos(phase) - zeta / s * std::sin(phase));
  return {rebound, t};
}

double ContactParameters::damping_ratio_for_restitution(double e) {
  // Without tension the contact lets go early, so even critical damping rebounds at e^-2.
  const double e_min = spring_dashpot_impact(1.0 - 1e-12).restitution;
  if (!(e > e_min && e <= 1))
    refuse("restitution must lie in (" + std::to_string(e_min) +
           ", 1] (the no-tension spring-dashpot cannot dissipate more), got " + std::to_string(e));
  // Restitution falls monotonically with zeta on [0, 1): bisect to round-off.
  double lo = 0.0, hi = 1.0 - 1e-12;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (spring_dashpot_impact(mid).restitution > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ContactLaw::ContactLaw(const ContactParameters& p) : params_(p) {
  params_.check();
  shear_ratio_ = params_.shear_to_normal_ratio();
}

void ContactLaw::prepare(const ParticleArrays& particles) {
  half_link_.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    half_link_[i] = params_.source == StiffnessSource::Direct
                        ? 2.0 * params_.normal_stiffness
                        : 2.0 * std::numbers::pi / 3.0 * params_.young_modulus * particles.radius[i];
  }
}

double ContactLaw::max_normal_stiffness() const {
  if (half_link_.empty()) return 0.0;
  // Series stiffness grows with both half-links, so the largest pair is the stiffest particle
  // with itself (s/2), which is also its wall stiffness.
  return 0.5 * *std::max_element(half_link_.begin(), half_link_.end());
}

}  // namespace liqdem
