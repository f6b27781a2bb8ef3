#include "core/integration/EnergyBalance.hpp"

#include <cmath>

namespace liqdem {

EnergyBalance energy_balance(const Simulation& sim) {
  const EnergyBudget e = sim.energy();
  EnergyBalance b;
  const EnergyBudget& e0 = sim.initial_energy();
  b.initial = e0.total();
  b.current = e.total();
  b.work = sim.external_work().total();
  b.scale = e0.translational + e0.rotational + e0.elastic + e.translational + e.rotational + e.elastic +
            std::abs(e.gravitational - e0.gravitational) + sim.external_work().magnitude();
  return b;
}

}  // namespace liqdem
