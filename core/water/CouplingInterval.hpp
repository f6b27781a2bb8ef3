#pragma once
// How many DEM steps one water update may span. The water's force acts as one impulse per
// interval, n times the force on the n-th step (impulse multiple time stepping, as r-RESPA treats
// a slow force): for the water's stiffness alone that is leapfrog at the step T = n dt, stable
// while omega_w T < 2, omega_w = sqrt(k_w / m) its fastest undrained mode (k_w the coupling's
// added_stiffness bound). The pore volumes are a function of the positions, so the pressure
// change over an interval is the same whatever n is; only the Darcy step and the force's timing
// change.
#include <string>

namespace liqdem {

struct CouplingIntervalLimits {
  // omega_w T the automatic interval stays within: a quarter of the stability limit, which
  // resolves the mode's period to 1 % (leapfrog's frequency error is (omega T)^2 / 24).
  static constexpr double kAutomaticPhase = 0.5;
  // omega_w T a given interval may reach: leapfrog's stability limit.
  static constexpr double kStablePhase = 2.0;
  // The automatic interval's largest value: beyond it the water's share of a step is already
  // under a tenth of the sweep's cost, and its pressures lag the grains by more steps.
  static constexpr int kAutomaticMax = 10;
};

// The interval the automatic rule takes: the largest n <= kAutomaticMax with omega_w n dt <=
// kAutomaticPhase and, for the explicit update, n dt within max_explicit_span (a water step its
// sub-steps can cover; infinity for the implicit one); at least 1.
int automatic_coupling_interval(double omega_w, double dt, double max_explicit_span);

// Throws std::invalid_argument naming the limit when a given interval n > 1 has omega_w n dt
// above kStablePhase (n = 1 is the DEM's own step, whose limit includes the water's stiffness).
// `what` names the setting in the message.
void check_coupling_interval(int n, double omega_w, double dt, const std::string& what);

}  // namespace liqdem
