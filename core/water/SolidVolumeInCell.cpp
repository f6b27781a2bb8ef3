#include "core/water/SolidVolumeInCell.hpp"

#include <utility>

#include "core/water/Arctangent.hpp"
#include "core/water/WaterGeometrySweep.hpp"

namespace liqdem {
namespace detail {

// Integral over z in [c, top] of the area of {x >= a, y >= b} in the disc of radius
// rho = sqrt(r^2 - z^2), top = sqrt(r^2 - a^2 - b^2); the area is
// pi/4 rho^2 - J(a; z) - J(b; z) + a b with J(a; z) = rho^2/2 asin(a/rho) + a/2 sqrt(rho^2 - a^2).
// The antiderivative of J is K(a; z, q) = (r^2 z - z^3/3)/2 atan2(a, q) + a (3 r^2 - a^2)/6 atan2(z, q)
// + a z q/3 - r^3/3 atan2(a z, r q), q = sqrt(r^2 - a^2 - z^2). Its twelve arctangents at the two
// ends combine by the addition theorem (angles of complex products) into four: at z = top,
// atan2(a, b) + atan2(b, a) = pi/2 and atan2(a top, r b) + atan2(b top, r a) = atan2(r top, a b);
// the rest pair up as differences. Every combined angle lies in (-pi/2, pi/2], where atan2 of the
// product is the sum, because q_a = q(a, c) > b and q_b > a whenever the corner is not empty.
double sphere_corner_volume(double r, double a, double b, double c) {
  const double r2 = r * r, top2 = r2 - a * a - b * b;
  if (top2 <= c * c) return 0.0;
  const double top = std::sqrt(top2);
  const double qa = std::sqrt(r2 - a * a - c * c), qb = std::sqrt(r2 - b * b - c * c);
  // atan2(top, b) - atan2(c, q_a), and the same with a and b swapped.
  const double za = arctangent(top * qa - b * c, b * qa + top * c);
  const double zb = arctangent(top * qb - a * c, a * qb + top * c);
  // atan2(r top, a b) - atan2(a c, r q_a) - atan2(b c, r q_b).
  const double x = r2 * qa * qb - a * b * c * c, y = r * c * (a * qb + b * qa);
  const double corner = arctangent(r * top * x - a * b * y, a * b * x + r * top * y);
  double v = r2 * r / 3.0 * corner - a * (3.0 * r2 - a * a) / 6.0 * za - b * (3.0 * r2 - b * b) / 6.0 * zb +
             a * b * (top / 3.0 - c) + c * (a * qa + b * qb) / 3.0;
  if (c > 0.0)  // (r^2 c - c^3/3)/2 (atan2(a, q_a) + atan2(b, q_b) - pi/2)
    v += 0.5 * (r2 * c - c * c * c / 3.0) * arctangent(a * b - qa * qb, a * qb + b * qa);
  return v;
}

}  // namespace detail

double sphere_orthant_volume(double r, double a, double b, double c) {
  const detail::AxisTerms t[3] = {detail::axis_terms(a, 0), detail::axis_terms(b, 0), detail::axis_terms(c, 0)};
  const double offset[3] = {std::abs(a), std::abs(b), std::abs(c)};
  double v = 0.0;
  for (int k = 0; k < t[2].size; ++k)
    for (int j = 0; j < t[1].size; ++j)
      for (int i = 0; i < t[0].size; ++i) {
        const int leaf[3] = {t[0].leaf[i], t[1].leaf[j], t[2].leaf[k]};
        double mirror = 1.0, cut[3];
        for (int d = 0; d < 3; ++d) {
          mirror *= leaf[d] == 0 ? 2.0 : 1.0;
          cut[d] = leaf[d] == 0 ? 0.0 : offset[d];
        }
        v += t[0].coef[i] * t[1].coef[j] * t[2].coef[k] * mirror * detail::sphere_corner_volume(r, cut[0], cut[1], cut[2]);
      }
  return v;
}

double sphere_box_volume(const Vec3& centre, double r, const Vec3& lo, const Vec3& hi) {
  const Vec3 l = lo - centre;
  const Vec3 u = hi - centre;
  if ((u.array() <= l.array()).any()) return 0.0;
  double v = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const bool ux = corner & 1, uy = corner & 2, uz = corner & 4;
    const double sign = ((ux + uy + uz) % 2 == 0) ? 1.0 : -1.0;
    v += sign * sphere_orthant_volume(r, ux ? u.x() : l.x(), uy ? u.y() : l.y(), uz ? u.z() : l.z());
  }
  return v;
}

void accumulate_solid_volume(const CellGrid& grid, const ParticleArrays& particles, std::vector<double>& cell_solid,
                             ParticleCellShares& shares, int threads) {
  WaterGeometry geometry;
  geometry.cell_solid.swap(cell_solid);
  std::swap(geometry.shares, shares);
  sweep_water_geometry(grid, particles, particles.velocity, 0.0, false, geometry, threads);
  cell_solid.swap(geometry.cell_solid);
  std::swap(shares, geometry.shares);
}

}  // namespace liqdem
