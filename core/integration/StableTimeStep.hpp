#pragma once
#include "core/contact/ContactLaw.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// The fraction of the stable limit a run steps at unless it asks for another (a case's
// /scene/time_step/safety_factor, SimulationSettings::time_step_safety).
inline constexpr double kDefaultTimeStepSafety = 0.5;

// Largest time step for which velocity Verlet stays stable: dt < 2 / omega_max, with omega_max^2
// bounded (Gershgorin) by the lightest moving particle held by 12 of the stiffest contacts:
// omega_max^2 <= (2 * 12 * k_c + k_added) / m_min, where k_c = max(kn, 3.5 ks) (a tangential
// spring drives translation and rotation, effective inverse mass 1/m + r^2/I = 3.5/m) and k_added
// is the stiffness other models (pore water, membrane, cap) couple to a particle, summed over them.
double explicit_stable_time_step(const ParticleArrays& particles, const ContactLaw& law,
                                 double added_stiffness);

}  // namespace liqdem
