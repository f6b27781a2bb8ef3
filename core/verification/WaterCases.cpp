#include "core/verification/WaterCases.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace liqdem::verification {

WaterParameters water_parameters(double Ew, double k, double gamma_w) {
  WaterParameters p;
  p.bulk_modulus = Ew;
  p.permeability = k;
  p.unit_weight = gamma_w;
  return p;
}

double terzaghi_pressure(double zeta_over_H, double T) {
  double u = 0.0;
  for (int m = 0; m < 400; ++m) {
    const double M = (2 * m + 1) * std::numbers::pi / 2;
    u += 2.0 / M * std::sin(M * zeta_over_H) * std::exp(-M * M * T);
  }
  return u;
}

double column_diffusion_error(int N, double dT, WaterUpdate update) {
  const double H = 1.0, h = H / N, P0 = 1000.0;
  const WaterParameters w = water_parameters(1e6, 1e-2, 1e4);
  PoreWaterGrid grid(Domain{Vec3::Zero(), Vec3(h, h, H), false}, h, w, update);
  grid.set_max_explicit_substeps(1);
  grid.set_drained(DomainFace::ZHigh);
  ParticleArrays particles;
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) particles.add(grid.cells().centre(c), 0.3 * h, 2650.0);
  grid.reset_pore_volume(particles);
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) grid.set_pressure(c, P0);
  const double n = grid.porosity(0);
  const double c = w.permeability * w.bulk_modulus / (w.unit_weight * n);
  const double t_unit = H * H / c;  // T = t / t_unit
  double error = 0.0;
  long step = 0;
  for (double T : {0.05, 0.1, 0.2, 0.5, 1.0}) {
    const long target = std::lround(T / dT);
    for (; step < target; ++step) grid.advance(particles, dT * t_unit);
    for (std::size_t cell = 0; cell < grid.cells().cell_count(); ++cell) {
      const double zeta = H - grid.cells().centre(cell).z();
      error = std::max(error, std::abs(grid.pressure(cell) / P0 - terzaghi_pressure(zeta / H, step * dT)));
    }
  }
  return error;
}

double closed_box_water_residual(WaterUpdate update, double Ew, double k) {
  const double h = 0.01;
  PoreWaterGrid grid(Domain{Vec3::Zero(), Vec3(0.04, 0.03, 0.03), true}, h, water_parameters(Ew, k), update);
  grid.set_max_explicit_substeps(1000);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 0.04), uyz(0.002, 0.028), jitter(-2e-5, 2e-5);
  ParticleArrays p;
  for (int i = 0; i < 120; ++i) p.add(Vec3(ux(rng), uyz(rng), uyz(rng)), 0.0015, 2650.0);
  grid.reset_pore_volume(p);
  double moved = 0.0;
  std::vector<double> before(grid.cells().cell_count());
  for (int s = 0; s < 100; ++s) {
    for (std::size_t c = 0; c < before.size(); ++c) before[c] = grid.pore_volume(c);
    for (std::size_t q = 0; q < p.size(); ++q) {
      p.velocity[q] = Vec3(jitter(rng), jitter(rng), jitter(rng)) / 1e-4;  // carries water too
      p.position[q] += 1e-4 * p.velocity[q];
    }
    grid.advance(p, 1e-4);
    for (std::size_t c = 0; c < before.size(); ++c) moved += std::abs(grid.pore_volume(c) - before[c]);
  }
  const WaterVolumeBalance& b = grid.balance();
  if (b.injected != 0.0 || b.drained != 0.0) return std::numeric_limits<double>::infinity();  // not closed
  return std::abs(b.residual()) / moved;
}

}  // namespace liqdem::verification
