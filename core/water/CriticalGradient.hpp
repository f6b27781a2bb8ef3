#pragma once
// Terzaghi's critical hydraulic gradient of an upward-seepage bed, i_c = (Gs - 1)(1 - n): the
// gradient whose seepage force per unit bed volume, i gamma_w, equals the grains' buoyant weight.

namespace liqdem {

inline double critical_hydraulic_gradient(double specific_gravity, double porosity) {
  return (specific_gravity - 1.0) * (1.0 - porosity);
}

}  // namespace liqdem
