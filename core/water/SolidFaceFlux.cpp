#include "core/water/SolidFaceFlux.hpp"

#include <cmath>
#include <utility>

#include "core/water/Arctangent.hpp"
#include "core/water/WaterGeometrySweep.hpp"

namespace liqdem {
namespace detail {

// Area of the disc inside {u >= a, v >= b} for 0 <= a, b: the quarter disc less the two strips,
// 1/2 rho^2 (acos(b/rho) - asin(a/rho)) - 1/2 (a sqrt(rho^2 - a^2) + b sqrt(rho^2 - b^2)) + a b,
// the angle difference atan2(q_b, b) - atan2(a, q_a) taken as one atan2 (it lies in [0, pi/2]).
double disc_corner_area(double rho, double a, double b) {
  if (a * a + b * b >= rho * rho) return 0.0;
  const double qa = std::sqrt(rho * rho - a * a), qb = std::sqrt(rho * rho - b * b);
  return 0.5 * rho * rho * arctangent(qa * qb - a * b, b * qa + a * qb) - 0.5 * (a * qa + b * qb) + a * b;
}

}  // namespace detail

double disc_quadrant_area(double rho, double a, double b) {
  if (a >= rho || b >= rho) return 0.0;
  // A negative offset is the uncut half-plane minus the mirror image; an uncut axis is two halves.
  if (a < 0.0 && a > -rho) return disc_quadrant_area(rho, -rho, b) - disc_quadrant_area(rho, -a, b);
  if (b < 0.0 && b > -rho) return disc_quadrant_area(rho, a, -rho) - disc_quadrant_area(rho, a, -b);
  double factor = 1.0;
  if (a <= -rho) { a = 0.0; factor *= 2.0; }
  if (b <= -rho) { b = 0.0; factor *= 2.0; }
  return factor * detail::disc_corner_area(rho, a, b);
}

void accumulate_solid_face_flux(const CellGrid& grid, const ParticleArrays& particles, double dt, SolidFaceFlux& flux,
                                int threads) {
  WaterGeometry geometry;
  std::swap(geometry.flux, flux);
  sweep_water_geometry(grid, particles, particles.velocity, dt, true, geometry, threads);
  std::swap(flux, geometry.flux);
}

}  // namespace liqdem
