#pragma once
#include <cstdint>
#include <vector>

#include "core/integration/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"

namespace liqdem {

// The pore water under a sealed cap pushes the cap up: F = P_below x A, with P_below the mean excess
// pressure of the cell layer under the sealed face plane and A the grid's cross-section, shared
// equally among the cap's elements (a rigid group sums them). It runs after the water's update in
// the same step: the cap and the water below form a stiff spring, and a force one step late
// would pump energy into it.
class CapPressure : public StepModel {
 public:
  CapPressure(const PoreWaterGrid& grid, int plane, std::vector<std::uint32_t> members);
  std::string name() const override { return "cap_pressure"; }
  // The cap pushes only once the plane is sealed; the model is declared before, so that the
  // stage's time step already allows for it.
  void engage() { engaged_ = true; }
  void add_forces(StepContext& ctx) override;
  // dF/dz per member when the cap moves down by dz into the layer below, which is closed to flow
  // within a step: Ew A^2 (1 + r) / (PV_layer N), r the water carried per unit solid volume.
  double added_stiffness(const ParticleArrays& particles) const override;
  // The pressure under the cap at the last add_forces [Pa].
  double pressure() const { return pressure_; }

 private:
  double pressure_below() const;
  const PoreWaterGrid& grid_;
  int plane_;
  std::vector<std::uint32_t> members_;
  double pressure_ = 0.0;
  bool engaged_ = false;
};

}  // namespace liqdem
