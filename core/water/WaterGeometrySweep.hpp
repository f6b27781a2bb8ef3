#pragma once
// The particles' part of a water step in one sweep: each sphere's exact volume in each cell
// (SolidVolumeInCell, at the step's positions) and its exact sections on the cell faces times
// its normal velocity (SolidFaceFlux, at the mid-step positions).
//
// The velocities are the grains' mean velocities over dt, their displacement / dt: over one DEM
// step the half-step velocities the drift used, over a coupling interval of several steps
// (PoreWaterCoupling) the displacement since the last water update over its length. With them
// the mid-step position x - v dt / 2 is the midpoint of the motion the flux stands for.
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"
#include "core/water/SolidFaceFlux.hpp"
#include "core/water/SolidVolumeInCell.hpp"

namespace liqdem {

struct WaterGeometry {
  std::vector<double> cell_solid;  // solid volume per cell
  ParticleCellShares shares;       // each particle's volume in each cell it overlaps
  SolidFaceFlux flux;              // filled only when the sweep is asked for it
};

// One pass over the particles, shared out among `threads` OpenMP threads in contiguous ranges;
// the per-thread lists are summed in particle order, so the result is the same bits for any
// number of threads. with_flux = false leaves geometry.flux untouched (no face sections taken).
// velocity: one per particle (see above).
void sweep_water_geometry(const CellGrid& grid, const ParticleArrays& particles, const std::vector<Vec3>& velocity,
                          double dt, bool with_flux, WaterGeometry& geometry, int threads = 1);

}  // namespace liqdem
