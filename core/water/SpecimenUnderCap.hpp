#pragma once
// A rigid cap over a sealed z face plane keeps the specimen's grains in the specimen. In the DEM
// the cap is made of grains, and the specimen's top grains nest into its interstices, poking
// above the plane. Left to the plain cell volumes, each such grain moves its solid (and the water
// it carries) out of the specimen's cells; pushed up by the pore pressure below, the top grains
// drain the specimen through the cap. Under a real cap's flat face the specimen's volume changes
// only as the cap moves. So the parts of the specimen's grains above the plane count in the cell
// below (same column), and only the cap's own grains pass solid across the plane.
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"
#include "core/water/WaterGeometrySweep.hpp"

namespace liqdem {

struct SpecimenUnderCap {
  int plane = 0;             // the sealed z face plane: the cell layers below it are the specimen
  std::vector<char> in_cap;  // per particle: 1 for the cap's grains, which move as one rigid body
  double cap_velocity = 0;   // the cap's vertical velocity at the last keep_cap_flux

  // Moves the specimen grains' shares above the plane into the cells below it (sign +1), or back
  // (sign -1), in geometry.cell_solid; the shares themselves keep the grains' true cells.
  void fold(const CellGrid& grid, double sign, WaterGeometry& geometry) const;
  // The plane's faces keep the cap grains' sections and solid flux alone, taken as the sweep
  // takes them (at the mid-step positions, from the sweep's mean velocities); notes the cap's velocity.
  void keep_cap_flux(const CellGrid& grid, const ParticleArrays& particles, const std::vector<Vec3>& velocity,
                     double dt, SolidFaceFlux& flux);
  // The cell a specimen grain's part in `cell` counts in: the one below the plane, same column, for
  // a cell at or above it.
  std::size_t specimen_cell(const CellGrid& grid, std::size_t cell) const {
    const auto c = grid.ijk(cell);
    return c[2] < plane ? cell : grid.index(c[0], c[1], plane - 1);
  }
  bool on_plane(const CellGrid& grid, std::size_t cell_above, int axis) const {
    return axis == 2 && grid.ijk(cell_above)[2] == plane;
  }
  // Water the cap carries up across a face of the plane in a step: the rest of the face beside
  // the cap's section moves with the cap, as the sealed plane (a membrane on a rigid piston) does.
  double carried_water(double face_area, double cap_section, double dt) const {
    return (face_area - cap_section) * cap_velocity * dt;
  }
};

}  // namespace liqdem
