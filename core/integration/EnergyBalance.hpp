#pragma once
// The grains' energy balance: E(t) = E(0) + W_ext - D, with E kinetic + rotational +
// gravitational + elastic (Simulation::energy), W_ext the work metered by ExternalWorkMeter and
// D >= 0 what dashpots and friction dissipate (not metered). So growth = E - E(0) - W_ext = -D
// is never positive for a sound run, up to the scheme's own error: velocity Verlet's kinetic
// energy runs ahead of the trapezoid work by dt^2 |F|^2 / (8 m), which for a contact of
// frequency omega is (omega dt)^2 / 4 of its energy, at most 0.04 within the stable limit
// (omega dt <= 2 / sqrt(24), StableTimeStep.hpp).
#include "core/integration/Simulation.hpp"

namespace liqdem {

struct EnergyBalance {
  double initial = 0;   // J, E(0)
  double current = 0;   // J, E(t)
  double work = 0;      // J, W_ext
  // J: the energy that moves: kinetic + elastic at both ends, |gravitational change|, sum |work|.
  double scale = 0;
  double growth() const { return current - initial - work; }
  // growth / scale: <= 0 up to the scheme's error; minus the dissipated share of the scale.
  double relative() const { return scale > 0 ? growth() / scale : 0.0; }
};

EnergyBalance energy_balance(const Simulation& sim);

// Growth above this fraction of the scale is energy the scheme made: a blow-up (HealthCheck).
// 0.1: above the 0.04 bound of a sound run's wander, far below the growth of any blow-up, whose
// energy soon dwarfs everything else.
inline constexpr double kEnergyGrowthMargin = 0.1;

}  // namespace liqdem
