#include "core/water/SolidVolumeInCell.hpp"

#include <algorithm>

#include <omp.h>

namespace liqdem {
namespace {

constexpr double pi = std::numbers::pi;

// Antiderivative in z of J(a; z) = rho^2/2 asin(a/rho) + a/2 sqrt(rho^2 - a^2), rho^2 = r^2 - z^2:
// the part of the disc of radius rho in the half-plane x >= 0 cut off beyond the chord x = a,
// less a half-strip. q = sqrt(r^2 - a^2 - z^2) is passed in because at the top of a corner it is
// known exactly. Valid for 0 <= a, 0 <= z, a^2 + z^2 <= r^2.
double chord_term(double r, double a, double z, double q) {
  if (a == 0.0) return 0.0;
  if (q == 0.0)  // on the sphere: every angle below is a right angle
    return 0.5 * pi * (0.5 * (r * r * z - z * z * z / 3.0) + a * (3.0 * r * r - a * a) / 6.0 - r * r * r / 3.0);
  return 0.5 * (r * r * z - z * z * z / 3.0) * std::atan2(a, q) + a * (3.0 * r * r - a * a) / 6.0 * std::atan2(z, q) +
         a * z * q / 3.0 - r * r * r / 3.0 * std::atan2(a * z, r * q);
}

double chord_q(double r, double a, double z) { return std::sqrt(std::max(0.0, r * r - a * a - z * z)); }

}  // namespace

namespace detail {

// Integral over z in [c, top] of the area of {x >= a, y >= b} in the disc of radius
// sqrt(r^2 - z^2), top = sqrt(r^2 - a^2 - b^2); the area is
// pi/4 rho^2 - J(a; z) - J(b; z) + a b.
double sphere_corner_volume(double r, double a, double b, double c) {
  const double top2 = r * r - a * a - b * b;
  if (top2 <= c * c) return 0.0;
  const double top = std::sqrt(top2);
  const double cubic = 0.25 * pi * ((r * r * top - top * top2 / 3.0) - (r * r * c - c * c * c / 3.0));
  const double at_top = chord_term(r, a, top, b) + chord_term(r, b, top, a);
  const double at_c = chord_term(r, a, c, chord_q(r, a, c)) + chord_term(r, b, c, chord_q(r, b, c));
  return cubic - (at_top - at_c) + a * b * (top - c);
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
  const std::size_t n = particles.size();
  cell_solid.assign(grid.cell_count(), 0.0);
  shares.offset.assign(n + 1, 0);
  // Each thread lists the shares of a contiguous range of particles; the lists are joined in
  // order. Thread-local so that their storage is kept from step to step.
  struct Part {
    std::vector<std::size_t> cell;
    std::vector<double> volume;
  };
  std::vector<const Part*> parts(static_cast<std::size_t>(std::max(threads, 1)), nullptr);
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    static thread_local Part part;
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    part.cell.clear();
    part.volume.clear();
    for (std::size_t p = n * t / T; p < n * (t + 1) / T; ++p) {
      const std::size_t before = part.cell.size();
      for_each_cell_share(grid, particles.position[p], particles.radius[p], [&](std::size_t cell, double v) {
        part.cell.push_back(cell);
        part.volume.push_back(v);
      });
      shares.offset[p + 1] = part.cell.size() - before;
    }
    parts[t] = &part;
  }
  for (std::size_t p = 0; p < n; ++p) shares.offset[p + 1] += shares.offset[p];
  shares.cell.clear();
  shares.volume.clear();
  for (const Part* part : parts)
    if (part) {
      shares.cell.insert(shares.cell.end(), part->cell.begin(), part->cell.end());
      shares.volume.insert(shares.volume.end(), part->volume.begin(), part->volume.end());
    }
  for (std::size_t e = 0; e < shares.cell.size(); ++e) cell_solid[shares.cell[e]] += shares.volume[e];
}

}  // namespace liqdem
