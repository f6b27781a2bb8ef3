#pragma once
// The DEM's analytical checks, each a function of its resolution so the tests and the
// `liqdem verify` sweep run the same scene. Errors are relative unless said otherwise.
#include "core/integration/Simulation.hpp"
#include "core/verification/AnalyticalComparison.hpp"

namespace liqdem::verification {

// Two equal spheres meet head-on (no-tension linear spring-dashpot, damping from restitution e)
// against spring_dashpot_impact: the rebound ratio and the contact duration times omega, the
// latter interpolated where k x + c x' changes sign.
struct ImpactErrors {
  AnalyticalComparison restitution;
  AnalyticalComparison duration;
};
ImpactErrors impact_errors(double restitution, int steps_per_contact);

// One sphere (r 1 mm, kn 1e4 N/m) on a frictional floor under gravity, with damping ratio zeta;
// Direct stiffness, so time_step_safety is the fraction of the stable limit the run uses.
Simulation sphere_on_floor(double zeta, double mu, double time_step_safety = kDefaultTimeStepSafety);

// The overlap (m) after `damped_periods` periods of settling against the static m g / kn.
AnalyticalComparison static_overlap(double damped_periods, double time_step_safety = kDefaultTimeStepSafety);

// A settled sphere set sliding at v0 without spin on a floor with friction mu rolls at 5/7 v0
// (I = 2/5 m r^2). After three slip times 2 v0 / (7 mu g): v / v0 against 5/7 and the contact
// point's slip speed over v0 against 0.
struct RollingErrors {
  AnalyticalComparison speed;
  AnalyticalComparison slip;
};
RollingErrors rolling_errors(double time_step_safety);

// A 1-D chain of 400 spheres (wave-theory stiffness, E 1e8 Pa, nu 0.25) carries a smooth velocity
// pulse `pulse_length` / omega long, axis 0 longitudinal (P wave), 1 transverse (S wave, no
// rotation). Speeds measured between particles 100 and 300 from the velocity peaks.
struct ChainRun {
  double measured_speed;
  double chain_speed;     // a sqrt(k / m) from the springs actually used
  double material_speed;  // sqrt(E / rho) or sqrt(G / rho)
};
ChainRun chain_wave(int axis, double pulse_length = 80);

// Non-overlapping spheres (log-normal radii up to r_max) on a jittered lattice of per_side^3
// sites inside [lo, hi], with random velocities up to `speed` per component.
ParticleArrays random_gas(int per_side, const Vec3& lo, const Vec3& hi, double r_max, double speed,
                          std::uint64_t seed);

// Undamped frictionless spheres in a closed box: the largest |E(t) - E(0)| / E(0) over `steps`
// steps at time_step_safety of the stable limit, and the neighbour builds (proof of motion).
struct EnergyDrift {
  double worst;
  std::size_t builds;
};
EnergyDrift energy_drift(double time_step_safety, long long steps);

}  // namespace liqdem::verification
