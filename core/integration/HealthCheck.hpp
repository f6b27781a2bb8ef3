#pragma once
#include "core/integration/Simulation.hpp"

namespace liqdem {

// Largest overlap, as a fraction of the smaller radius, a run may reach before it is declared
// blown up: linear springs are only meaningful for overlaps well below the radius.
inline constexpr double kMaxOverlapRatio = 0.5;

// Throws std::runtime_error naming the step, the cause and the particle when the state is no
// longer physical: a non-finite position or velocity, a particle thrown more than a domain size
// out of the box, an overlap past kMaxOverlapRatio, or energy growth past kEnergyGrowthMargin
// (core/integration/EnergyBalance.hpp).
void check_run_health(const Simulation& sim);

}  // namespace liqdem
