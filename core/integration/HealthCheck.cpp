#include "core/integration/HealthCheck.hpp"

#include "core/integration/EnergyBalance.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liqdem {

void check_run_health(const Simulation& sim) {
  const ParticleArrays& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* what = !p.position[i].allFinite()           ? "position"
                       : !p.velocity[i].allFinite()         ? "velocity"
                       : !p.angular_velocity[i].allFinite() ? "angular velocity"
                                                            : nullptr;
    if (what) {
      std::ostringstream msg;
      msg << "blow-up at step " << sim.steps_done() << " (t = " << sim.time() << " s): non-finite "
          << what << " of particle " << i;
      throw std::runtime_error(msg.str());
    }
  }
  // A grain flung a whole domain size beyond the box has been given energy no load supplies.
  const Domain& d = sim.domain();
  const Vec3 margin = d.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    for (int a = d.periodic_x ? 1 : 0; a < 3; ++a) {
      if (x[a] < d.lo[a] - margin[a] || x[a] > d.hi[a] + margin[a]) {
        std::ostringstream msg;
        msg << "blow-up at step " << sim.steps_done() << " (t = " << sim.time() << " s): particle " << i
            << " (type " << static_cast<int>(p.type[i]) << ") was thrown out of the domain to "
            << "xyz"[a] << " = " << x[a] << " m with speed " << p.velocity[i].norm() << " m/s";
        throw std::runtime_error(msg.str());
      }
    }
  }
  const Simulation::Overlap deepest = sim.deepest_overlap();
  if (deepest.ratio > kMaxOverlapRatio) {
    std::ostringstream msg;
    msg << "blow-up at step " << sim.steps_done() << " (t = " << sim.time() << " s): particle "
        << deepest.i << " (type " << static_cast<int>(p.type[deepest.i]) << ") overlaps ";
    if (deepest.j == Simulation::kWall) msg << "a wall";
    else msg << "particle " << deepest.j << " (type " << static_cast<int>(p.type[deepest.j]) << ")";
    msg << " by " << deepest.ratio << " of the smaller radius (limit " << kMaxOverlapRatio
        << "); the load is too large for the contact stiffness or the time step";
    throw std::runtime_error(msg.str());
  }
  const EnergyBalance balance = energy_balance(sim);
  if (balance.relative() > kEnergyGrowthMargin) {
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.mass[i] * p.velocity[i].squaredNorm() > p.mass[fastest] * p.velocity[fastest].squaredNorm()) fastest = i;
    std::ostringstream msg;
    msg << "blow-up at step " << sim.steps_done() << " (t = " << sim.time() << " s): energy growth: the grains hold "
        << balance.growth() << " J more than their starting energy " << balance.initial
        << " J plus the work done on them " << balance.work << " J, " << balance.relative()
        << " of the energy moved (limit " << kEnergyGrowthMargin << "); fastest particle " << fastest << " (type "
        << static_cast<int>(p.type[fastest]) << ") at " << p.velocity[fastest].norm()
        << " m/s; the time step is too large for the stiffness or a load";
    throw std::runtime_error(msg.str());
  }
}

}  // namespace liqdem
