#include "core/integration/HealthCheck.hpp"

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
  const double overlap = sim.max_overlap_ratio();
  if (overlap > kMaxOverlapRatio) {
    std::ostringstream msg;
    msg << "blow-up at step " << sim.steps_done() << " (t = " << sim.time()
        << " s): an overlap reached " << overlap << " of the smaller radius (limit "
        << kMaxOverlapRatio << "); the load is too large for the contact stiffness";
    throw std::runtime_error(msg.str());
  }
}

}  // namespace liqdem
