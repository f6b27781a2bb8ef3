#include "core/water/CapPressure.hpp"

#include <stdexcept>
#include <string>

namespace liqdem {

CapPressure::CapPressure(const PoreWaterGrid& grid, int plane, std::vector<std::uint32_t> members)
    : grid_(grid), plane_(plane), members_(std::move(members)) {
  if (plane < 1 || plane > grid.cells().n[2] - 1)
    throw std::invalid_argument("cap pressure: face plane " + std::to_string(plane) + " is not inside the grid");
  if (members_.empty()) throw std::invalid_argument("cap pressure: the cap has no elements");
}

double CapPressure::pressure_below() const {
  const CellGrid& cells = grid_.cells();
  double sum = 0;
  for (int j = 0; j < cells.n[1]; ++j)
    for (int i = 0; i < cells.n[0]; ++i) sum += grid_.pressure(cells.index(i, j, plane_ - 1));
  return sum / (cells.n[0] * cells.n[1]);
}

void CapPressure::add_forces(StepContext& ctx) {
  if (!engaged_) return;
  const CellGrid& cells = grid_.cells();
  pressure_ = pressure_below();
  const double share = pressure_ * cells.n[0] * cells.n[1] * cells.h * cells.h / static_cast<double>(members_.size());
  for (std::uint32_t i : members_) ctx.particles.force[i].z() += share;
}

double CapPressure::added_stiffness(const ParticleArrays&) const {
  const CellGrid& cells = grid_.cells();
  const double area = cells.n[0] * cells.n[1] * cells.h * cells.h;
  double pore = 0;
  for (int j = 0; j < cells.n[1]; ++j)
    for (int i = 0; i < cells.n[0]; ++i) pore += grid_.pore_volume(cells.index(i, j, plane_ - 1));
  const double cap = grid_.skeleton_porosity_cap();
  const double carried = cap / (1.0 - cap);
  return grid_.parameters().bulk_modulus * area * area * (1.0 + carried) / (pore * static_cast<double>(members_.size()));
}

}  // namespace liqdem
