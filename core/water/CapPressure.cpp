#include "core/water/CapPressure.hpp"

#include <cmath>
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

void CapPressure::add_forces(StepContext& ctx) {
  if (!engaged_) return;
  const CellGrid& cells = grid_.cells();
  ParticleArrays& p = ctx.particles;
  const auto below = [&](int i, int j) { return grid_.pressure(cells.index(i, j, plane_ - 1)); };
  double total = 0;
  if (grid_.transport() == WaterTransport::WithSkeleton) {
    for (int j = 0; j < cells.n[1]; ++j)
      for (int i = 0; i < cells.n[0]; ++i) total += below(i, j) * cells.h * cells.h;
  } else {
    const double z = cells.lo.z() + plane_ * cells.h;
    for (std::uint32_t m : cap_members_) {
      if (std::abs(p.position[m].z() - z) >= p.radius[m]) continue;
      for_each_face_section(cells, p.position[m], p.radius[m], [&](int axis, std::size_t above, bool, double area) {
        const auto f = cells.ijk(above);
        if (axis == 2 && f[2] == plane_) total += below(f[0], f[1]) * area;
      });
    }
  }
  const double share = total / static_cast<double>(cap_members_.size());
  for (std::uint32_t m : cap_members_) p.force[m].z() += share;
}

double CapPressure::added_stiffness(const ParticleArrays&) const {
  // Within one step no water flows, so each cell below answers alone: dF = sum Ew h^4 / PV_c dz.
  const CellGrid& cells = grid_.cells();
  const double face = cells.h * cells.h;
  double stiffness = 0;
  for (int j = 0; j < cells.n[1]; ++j)
    for (int i = 0; i < cells.n[0]; ++i)
      stiffness += grid_.parameters().bulk_modulus * face * face / grid_.pore_volume(cells.index(i, j, plane_ - 1));
  return stiffness / static_cast<double>(cap_members_.size());
}

}  // namespace liqdem
