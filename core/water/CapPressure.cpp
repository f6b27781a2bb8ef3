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
  const double z = cells.lo.z() + plane_ * cells.h;
  face_solid_.assign(cells.cell_count(), 0.0);
  for (std::uint32_t i : cap_members_) {
    if (std::abs(p.position[i].z() - z) >= p.radius[i]) continue;
    for_each_face_section(cells, p.position[i], p.radius[i], [&](int axis, std::size_t above, bool, double area) {
      const auto f = cells.ijk(above);
      if (axis != 2 || f[2] != plane_) return;
      face_solid_[above] += area;
      p.force[i].z() += grid_.pressure(cells.index(f[0], f[1], plane_ - 1)) * area;
    });
  }
  if (grid_.transport() != WaterTransport::WithSkeleton) return;
  double membrane = 0;
  for (int j = 0; j < cells.n[1]; ++j)
    for (int i = 0; i < cells.n[0]; ++i)
      membrane += grid_.pressure(cells.index(i, j, plane_ - 1)) * (cells.h * cells.h - face_solid_[cells.index(i, j, plane_)]);
  const double share = membrane / static_cast<double>(cap_members_.size());
  for (std::uint32_t i : cap_members_) p.force[i].z() += share;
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
