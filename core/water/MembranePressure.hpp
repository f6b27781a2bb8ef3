#pragma once
#include "core/step/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"

namespace liqdem {

// The pore water pushes the membrane out: F_i = -u_c pi r_i^2 along the inward normal of each side
// grain (types 3 and 4), u_c the excess pressure of the grain's specimen cell. With eq. (3)'s
// Pc pi r_i^2 (ConfiningPressure) the grain gets the paper's (Pc - u) pi r_i^2, with the u of its
// own cell. It is the reciprocal of the volume the grain's membrane patch displaces
// (SpecimenInMembrane): F . v dt is the work the water's stored energy pays. So it has no floor:
// where u exceeds Pc the water pushes the patch, and the grain under it, out, and the volume it
// gains lowers u again. Run it after ConfiningPressure has picked the side grains, which the next
// water step then moves the membrane with.
class MembranePressure : public StepModel {
 public:
  // column: edge of ConfiningPressure's (x, z) columns, one side grain each [m].
  MembranePressure(const PoreWaterGrid& grid, double column);
  std::string name() const override { return "membrane_pressure"; }
  StepPhase phase() const override { return StepPhase::WaterOnBoundary; }
  bool runs_inside_parallel_region() const override { return true; }
  void add_forces(StepContext& ctx) override;
  // The undrained spring of the side grains of one cell moving together:
  // Ew pi r^2 S / PV_min per grain, S the most membrane one cell's side grains can carry.
  double added_stiffness(const ParticleArrays& particles) const override;

 private:
  const PoreWaterGrid& grid_;
  double column_;
};

}  // namespace liqdem
