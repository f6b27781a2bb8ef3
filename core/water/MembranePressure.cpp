#include "core/water/MembranePressure.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace liqdem {

MembranePressure::MembranePressure(const PoreWaterGrid& grid) : grid_(grid) {}

void MembranePressure::set_cell_pressure(double pressure) {
  if (!(pressure >= 0)) throw std::invalid_argument("membrane: cell pressure must be >= 0 Pa, got " + std::to_string(pressure));
  cell_pressure_ = pressure;
}

void MembranePressure::add_forces(StepContext& ctx) {
  lateral_force_ = 0;
  plate_force_.setZero();
  const MembraneSurface* surface = grid_.membrane();
  if (!surface) return;
  ParticleArrays& p = ctx.particles;
  const double area = surface->tile_area(), inv_r = 1.0 / surface->bridge_radius();
  for (const MembraneSurface::Rest& t : surface->rests()) {
    const double load = (cell_pressure_ - grid_.pressure(t.cell)) * area;
    const Vec3 f = load * Vec3(-t.dx * inv_r, t.in, -t.dz * inv_r);
    p.force[t.grain] += f;
    if (p.type[t.grain] == ParticleType::LoadingPlate) plate_force_ += f;
    lateral_force_ += load;
  }
}

double MembranePressure::added_stiffness(const ParticleArrays&) const {
  const MembraneSurface* surface = grid_.membrane();
  if (!surface) return 0.0;
  const CellGrid& cells = grid_.cells();
  double min_pore = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < cells.cell_count(); ++c) min_pore = std::min(min_pore, grid_.pore_volume(c));
  return grid_.parameters().bulk_modulus * surface->max_area_per_grain() * cells.h * cells.h / min_pore;
}

}  // namespace liqdem
