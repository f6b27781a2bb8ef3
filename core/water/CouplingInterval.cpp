#include "core/water/CouplingInterval.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liqdem {

int automatic_coupling_interval(double omega_w, double dt, double max_explicit_span) {
  using L = CouplingIntervalLimits;
  double n = L::kAutomaticMax;
  if (omega_w > 0.0) n = std::min(n, std::floor(L::kAutomaticPhase / (omega_w * dt)));
  n = std::min(n, std::floor(max_explicit_span / dt));
  return std::max(1, static_cast<int>(n));
}

void check_coupling_interval(int n, double omega_w, double dt, const std::string& what) {
  using L = CouplingIntervalLimits;
  if (n < 1) throw std::invalid_argument(what + " must be >= 1 step, got " + std::to_string(n));
  // One step is the DEM's own stable step, which allows for the water's stiffness already.
  const double phase = omega_w * n * dt;
  if (n == 1 || phase <= L::kStablePhase) return;
  std::ostringstream msg;
  msg << what << " = " << n << " steps spans " << n * dt << " s, where the water's stiffest undrained mode (omega_w = "
      << omega_w << " rad/s) allows at most " << std::floor(L::kStablePhase / (omega_w * dt))
      << " steps (omega_w n dt <= " << L::kStablePhase << "); use a smaller interval or \"auto\"";
  throw std::invalid_argument(msg.str());
}

}  // namespace liqdem
