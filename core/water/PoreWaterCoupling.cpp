#include "core/water/PoreWaterCoupling.hpp"

#include <algorithm>

namespace liqdem {

PoreWaterCoupling::PoreWaterCoupling(PoreWaterGrid grid, const PoreWaterCouplingOptions& options)
    : grid_(std::move(grid)) {
  set_options(options);
}

void PoreWaterCoupling::set_options(const PoreWaterCouplingOptions& options) {
  validate_porosity_cap(options.porosity_cap);
  options_ = options;
}

void PoreWaterCoupling::add_forces(StepContext& ctx) {
  ParticleArrays& particles = ctx.particles;
  if (!started_) {
    grid_.reset_pore_volume(particles);
    started_ = true;
  } else {
    grid_.advance(particles, ctx.dt);
  }

  grid_.cell_pressure_gradients(gradient_);
  for (std::size_t c = 0; c < gradient_.size(); ++c)
    gradient_[c] *= seepage_force_factor(options_.form, grid_.porosity(c), options_.porosity_cap);

  const double g = ctx.gravity.norm();
  const Vec3 buoyancy_per_volume = g > 0.0 ? Vec3(-grid_.parameters().unit_weight / g * ctx.gravity) : Vec3::Zero();
  const ParticleCellShares& shares = grid_.particle_shares();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles.size());
#pragma omp parallel for num_threads(ctx.threads) schedule(static)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    Vec3 f = Vec3::Zero();
    double inside = 0.0;
    for (std::size_t e = shares.offset[p]; e < shares.offset[p + 1]; ++e) {
      f -= shares.volume[e] * gradient_[shares.cell[e]];
      inside += shares.volume[e];
    }
    particles.force[p] += f + inside * buoyancy_per_volume;
  }
}

double PoreWaterCoupling::added_stiffness(const ParticleArrays& particles) const {
  if (particles.size() == 0) return 0.0;
  std::vector<double> solid;
  ParticleCellShares shares;
  accumulate_solid_volume(grid_.cells(), particles, solid, shares);
  const double cell = grid_.cells().cell_volume();
  double min_pore = cell, max_factor = 1.0;
  for (double s : solid) {
    min_pore = std::min(min_pore, cell - s);
    if (s > 0.0) max_factor = std::max(max_factor, seepage_force_factor(options_.form, 1.0 - s / cell, options_.porosity_cap));
  }
  if (!(min_pore > 0.0)) return std::numeric_limits<double>::infinity();
  double max_volume = 0.0;
  for (std::size_t p = 0; p < particles.size(); ++p) max_volume = std::max(max_volume, particles.volume(p));
  return 2.0 * max_volume * max_factor * grid_.parameters().bulk_modulus * grid_.cells().h / min_pore;
}

}  // namespace liqdem
