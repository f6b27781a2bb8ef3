#include "core/water/SpecimenUnderCap.hpp"

#include <cmath>

namespace liqdem {

void SpecimenUnderCap::fold(const CellGrid& grid, double sign, WaterGeometry& geometry) const {
  const ParticleCellShares& shares = geometry.shares;
  for (std::size_t p = 0; p + 1 < shares.offset.size(); ++p) {
    if (in_cap[p]) continue;
    for (std::size_t e = shares.offset[p]; e < shares.offset[p + 1]; ++e) {
      const std::size_t below = specimen_cell(grid, shares.cell[e]);
      if (below == shares.cell[e]) continue;
      geometry.cell_solid[shares.cell[e]] -= sign * shares.volume[e];
      geometry.cell_solid[below] += sign * shares.volume[e];
    }
  }
}

void SpecimenUnderCap::keep_cap_flux(const CellGrid& grid, const ParticleArrays& particles,
                                     const std::vector<Vec3>& velocity, double dt, SolidFaceFlux& flux) {
  for (int j = 0; j < grid.n[1]; ++j)
    for (int i = 0; i < grid.n[0]; ++i) {
      const std::size_t face = grid.index(i, j, plane);
      flux.low_area[face].z() = 0.0;
      flux.low_flux[face].z() = 0.0;
    }
  const double z = grid.lo.z() + plane * grid.h;
  double rise = 0;  // sum of the members' vertical velocities
  std::size_t members = 0;
  for (std::size_t p = 0; p < particles.size(); ++p) {
    if (!in_cap[p]) continue;
    rise += velocity[p].z();
    ++members;
    const Vec3 mid = particles.position[p] - 0.5 * dt * velocity[p];
    if (std::abs(mid.z() - z) >= particles.radius[p]) continue;
    for_each_face_section(grid, mid, particles.radius[p], [&](int axis, std::size_t cell, bool, double area) {
      if (axis != 2 || grid.ijk(cell)[2] != plane) return;
      flux.low_area[cell].z() += area;
      flux.low_flux[cell].z() += area * velocity[p].z();
    });
  }
  cap_velocity = members > 0 ? rise / static_cast<double>(members) : 0.0;
}

}  // namespace liqdem
