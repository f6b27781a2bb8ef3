#pragma once
// A membrane over the specimen's y sides keeps the specimen's water in. The grid spans the
// domain's width, so without it the water between a side that moves in and the grid's y boundary
// stays in the specimen's cells: lateral volume change moves no water, as if the sides drained.
// The membrane lies on the side grains (types SideNegY / SidePosY, picked each step by
// ConfiningPressure); each carries the patch pi r^2 that eq. (3) loads, moving with the grain's
// y velocity. Per cell, the volume outside the membrane grows by pi r^2 v_in dt for each side
// grain moving in, and the cell's pore volume is what is left: h^3 - solid - outside.
// MembranePressure is the matching force. Velocities, not positions, move the membrane, so a
// grain that surfaces and becomes the outermost one moves no water by being picked.
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"
#include "core/water/SpecimenUnderCap.hpp"

namespace liqdem {

struct SpecimenInMembrane {
  std::vector<double> outside;  // per cell: volume between the membrane and the grid's y boundary [m^3]

  // Moves each side grain's patch by its mean velocity over dt, in the specimen cell of its
  // position at mid-step (as the sweep takes the sections; cap may be null).
  void move(const CellGrid& grid, const SpecimenUnderCap* cap, const ParticleArrays& particles,
            const std::vector<Vec3>& velocity, double dt);
};

}  // namespace liqdem
