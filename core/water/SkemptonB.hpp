#pragma once
// Skempton's pore-pressure coefficient for incompressible grains:
// B = 1 / (1 + n * K_skeleton / K_w), K_w the water modulus used (Ew), K_skeleton the measured
// drained stiffness of the skeleton on the same loading path (bulk modulus for isotropic loading,
// constrained modulus for one-dimensional loading). B near 1: undrained; a packing run with a
// small Ew has B well below 1 and is not undrained.
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liqdem {

inline double skempton_B(double porosity, double skeleton_modulus, double water_modulus) {
  if (!(porosity > 0.0 && porosity < 1.0) || !(skeleton_modulus >= 0.0) || !std::isfinite(skeleton_modulus) ||
      !(water_modulus > 0.0) || !std::isfinite(water_modulus)) {
    std::ostringstream msg;
    msg << "skempton_B needs 0 < porosity < 1, skeleton_modulus >= 0, water_modulus > 0; got " << porosity << ", "
        << skeleton_modulus << ", " << water_modulus;
    throw std::invalid_argument(msg.str());
  }
  return 1.0 / (1.0 + porosity * skeleton_modulus / water_modulus);
}

}  // namespace liqdem
