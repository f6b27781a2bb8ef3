#include "core/water/MembranePressure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace liqdem {

MembranePressure::MembranePressure(const PoreWaterGrid& grid, double column) : grid_(grid), column_(column) {
  if (!(column > 0)) throw std::invalid_argument("membrane pressure: column size must be > 0 m, got " + std::to_string(column));
}

void MembranePressure::add_forces(StepContext& ctx) {
  ParticleArrays& p = ctx.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double in = side_inward_y(p.type[i]);
    if (in == 0.0) continue;
    p.force[i].y() -= in * grid_.pressure(grid_.specimen_cell(p.position[i])) * std::numbers::pi * p.radius[i] * p.radius[i];
  }
}

double MembranePressure::added_stiffness(const ParticleArrays& particles) const {
  if (particles.size() == 0) return 0.0;
  const CellGrid& cells = grid_.cells();
  // A cell's y face spans at most ceil(h / column) + 1 columns each way, one side grain each.
  const double per_face = std::pow(std::ceil(cells.h / column_) + 1.0, 2);
  double min_pore = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < cells.cell_count(); ++c) min_pore = std::min(min_pore, grid_.pore_volume(c));
  const double r_max = *std::max_element(particles.radius.begin(), particles.radius.end());
  const double S = per_face * std::numbers::pi * r_max * r_max;
  // The stable step divides by the lightest mass: return m_min times the largest k_p / m_p.
  double ratio = 0, m_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double r = particles.radius[i];
    ratio = std::max(ratio, grid_.parameters().bulk_modulus * std::numbers::pi * r * r * S / min_pore / particles.mass[i]);
    m_min = std::min(m_min, particles.mass[i]);
  }
  return m_min * ratio;
}

}  // namespace liqdem
