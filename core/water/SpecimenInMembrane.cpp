#include "core/water/SpecimenInMembrane.hpp"

#include <numbers>

namespace liqdem {

void SpecimenInMembrane::move(const CellGrid& grid, const SpecimenUnderCap* cap, const ParticleArrays& particles,
                              const std::vector<Vec3>& velocity, double dt) {
  for (std::size_t p = 0; p < particles.size(); ++p) {
    const double in = side_inward_y(particles.type[p]);
    if (in == 0.0) continue;
    const double r = particles.radius[p];
    const std::size_t cell = grid.cell_containing(particles.position[p] - 0.5 * dt * velocity[p]);
    outside[cap ? cap->specimen_cell(grid, cell) : cell] += std::numbers::pi * r * r * in * velocity[p].y() * dt;
  }
}

}  // namespace liqdem
