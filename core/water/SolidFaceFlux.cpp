#include "core/water/SolidFaceFlux.hpp"

#include <algorithm>

#include <omp.h>

namespace liqdem {
namespace {

// Area of the disc inside {u >= a, v >= b} for 0 <= a, b: the quarter disc less the two strips,
// 1/2 rho^2 (acos(b/rho) - asin(a/rho)) - 1/2 (a sqrt(rho^2 - a^2) + b sqrt(rho^2 - b^2)) + a b.
double disc_corner_area(double rho, double a, double b) {
  if (a * a + b * b >= rho * rho) return 0.0;
  const double qa = std::sqrt(rho * rho - a * a), qb = std::sqrt(rho * rho - b * b);
  return 0.5 * rho * rho * (std::atan2(qb, b) - std::atan2(a, qa)) - 0.5 * (a * qa + b * qb) + a * b;
}

}  // namespace

double disc_quadrant_area(double rho, double a, double b) {
  if (a >= rho || b >= rho) return 0.0;
  // A negative offset is the uncut half-plane minus the mirror image; an uncut axis is two halves.
  if (a < 0.0 && a > -rho) return disc_quadrant_area(rho, -rho, b) - disc_quadrant_area(rho, -a, b);
  if (b < 0.0 && b > -rho) return disc_quadrant_area(rho, a, -rho) - disc_quadrant_area(rho, a, -b);
  double factor = 1.0;
  if (a <= -rho) { a = 0.0; factor *= 2.0; }
  if (b <= -rho) { b = 0.0; factor *= 2.0; }
  return factor * disc_corner_area(rho, a, b);
}

void accumulate_solid_face_flux(const CellGrid& grid, const ParticleArrays& particles, double dt, SolidFaceFlux& flux,
                                int threads) {
  for (auto* v : {&flux.low_area, &flux.low_flux, &flux.high_boundary_area, &flux.high_boundary_flux})
    v->assign(grid.cell_count(), Vec3::Zero());
  // Each thread lists the sections of a contiguous range of particles; the lists are summed in
  // particle order, as a single thread would.
  struct Section {
    std::size_t cell;
    int axis;
    bool high_boundary;
    double area, flux;
  };
  const std::size_t n = particles.size();
  std::vector<const std::vector<Section>*> parts(static_cast<std::size_t>(std::max(threads, 1)), nullptr);
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    static thread_local std::vector<Section> part;
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    part.clear();
    for (std::size_t p = n * t / T; p < n * (t + 1) / T; ++p) {
      const Vec3& v = particles.velocity[p];
      for_each_face_section(grid, particles.position[p] - 0.5 * dt * v, particles.radius[p],
                            [&](int axis, std::size_t cell, bool high_boundary, double area) {
                              part.push_back({cell, axis, high_boundary, area, area * v[axis]});
                            });
    }
    parts[t] = &part;
  }
  for (const std::vector<Section>* part : parts)
    if (part)
      for (const Section& s : *part) {
        (s.high_boundary ? flux.high_boundary_area : flux.low_area)[s.cell][s.axis] += s.area;
        (s.high_boundary ? flux.high_boundary_flux : flux.low_flux)[s.cell][s.axis] += s.flux;
      }
}

}  // namespace liqdem
