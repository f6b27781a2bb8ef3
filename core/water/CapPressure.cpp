#include "core/water/CapPressure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/water/SolidFaceFlux.hpp"

namespace liqdem {

CapPressure::CapPressure(const PoreWaterGrid& grid, int plane, std::vector<std::uint32_t> cap_members)
    : grid_(grid), plane_(plane), cap_members_(std::move(cap_members)) {
  if (plane < 1 || plane > grid.cells().n[2] - 1)
    throw std::invalid_argument("cap pressure: face plane " + std::to_string(plane) + " is not inside the grid");
  if (cap_members_.empty()) throw std::invalid_argument("cap pressure: the cap has no elements");
}

double CapPressure::carried_ratio_bound() const {
  if (grid_.transport() != WaterTransport::WithSkeleton) return 0.0;
  const double cap = grid_.skeleton_porosity_cap();
  return cap / (1.0 - cap);
}

void CapPressure::add_forces(StepContext& ctx) {
  if (!engaged_) return;
  const CellGrid& cells = grid_.cells();
  const ParticleArrays& p = ctx.particles;
  const double z = cells.lo.z() + plane_ * cells.h;
  crossings_.clear();
  face_solid_.assign(cells.cell_count(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::abs(p.position[i].z() - z) >= p.radius[i]) continue;
    for_each_face_section(cells, p.position[i], p.radius[i], [&](int axis, std::size_t above, bool, double area) {
      const auto f = cells.ijk(above);
      if (axis != 2 || f[2] != plane_) return;
      face_solid_[above] += area;
      crossings_.push_back({static_cast<std::uint32_t>(i), above, cells.index(f[0], f[1], plane_ - 1), area});
    });
  }
  const double face = cells.h * cells.h, bound = carried_ratio_bound();
  for (const Crossing& c : crossings_) {
    const double solid = face_solid_[c.face];
    const double ratio = bound > 0.0 ? std::min((face - solid) / solid, bound) : 0.0;
    ctx.particles.force[c.particle].z() += grid_.pressure(c.below) * (1.0 + ratio) * c.area;
  }
}

double CapPressure::added_stiffness(const ParticleArrays& particles) const {
  const CellGrid& cells = grid_.cells();
  const double area = cells.n[0] * cells.n[1] * cells.h * cells.h;
  double layer = 0, smallest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < cells.n[1]; ++j)
    for (int i = 0; i < cells.n[0]; ++i) {
      const double pore = grid_.pore_volume(cells.index(i, j, plane_ - 1));
      layer += pore;
      smallest = std::min(smallest, pore);
    }
  const double Ew = grid_.parameters().bulk_modulus, c = 1.0 + carried_ratio_bound();
  const double cap = Ew * area * area * c / (layer * static_cast<double>(cap_members_.size()));
  // A lone grain's k / m grows with its radius; the stable step divides by the lightest mass.
  double max_ratio = 0, min_mass = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.inv_mass[i] == 0.0) continue;
    const double s = c * std::numbers::pi * particles.radius[i] * particles.radius[i];
    max_ratio = std::max(max_ratio, Ew * s * s / smallest / particles.mass[i]);
    min_mass = std::min(min_mass, particles.mass[i]);
  }
  return std::max(cap, max_ratio > 0 ? min_mass * max_ratio : 0.0);
}

}  // namespace liqdem
