#pragma once
#include <cstdint>
#include <vector>

#include "core/step/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"

namespace liqdem {

// The pore water under a sealed cap plane pushes the cap up as a piston pushes:
// F_i = sum_f P_f s_if + (1 / N) sum_f P_f (h^2 - S_f), f over the plane's faces, s_if the
// section of cap grain i on f, S_f the cap's section on f, P_f the excess pressure of the cell
// below f, N the cap's grains. The first term is the water on each grain's own section; the
// second the water on the rest of the face, which the sealed plane (a membrane fixed to the rigid
// cap) hands to the cap as a whole. The grid moves the cap's volume the same way
// (PoreWaterGrid::hold_specimen_under_cap): a cap moving down by dz takes h^2 dz from each cell
// below, so F dz is the work the water's stored energy pays and the coupling is symmetric.
// Summed it is P A. Without the reciprocal force the cap changes the pressure that pushes it but
// feels none of it, an unsymmetric coupling that grows into a flutter. The specimen's grains,
// held under the cap, take no water across and feel nothing here. With WaterTransport::FixedCells
// no water moves with the grains, and only the first term acts. It runs after the water's update
// in the same step: the cap and the water below form a stiff spring, and a force one step late
// would pump energy into it.
class CapPressure : public StepModel {
 public:
  // cap_members move as one rigid body (the loading plate's group).
  CapPressure(const PoreWaterGrid& grid, int plane, std::vector<std::uint32_t> cap_members);
  std::string name() const override { return "cap_pressure"; }
  StepPhase phase() const override { return StepPhase::WaterOnBoundary; }
  bool runs_inside_parallel_region() const override { return true; }
  // The water pushes only once the plane is sealed; the model is declared before, so that the
  // stage's time step already allows for it.
  void engage() { engaged_ = true; }
  void add_forces(StepContext& ctx) override;
  // Undrained stiffness of the piston per member: sum over the cells below of Ew h^4 / PV_c, over N.
  double added_stiffness(const ParticleArrays& particles) const override;

 private:
  const PoreWaterGrid& grid_;
  int plane_;
  std::vector<std::uint32_t> cap_members_;
  bool engaged_ = false;
  std::vector<double> face_solid_;  // scratch: the cap's section per face of the plane
};

}  // namespace liqdem
