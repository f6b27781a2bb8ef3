#pragma once
// Pore water acting on the particles each DEM step: eq. (1) and Darcy flow on the cells
// (PoreWaterGrid), the seepage force of eq. (2) and buoyancy (submerged weight).
#include <vector>

#include "core/integration/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"
#include "core/water/SeepageForce.hpp"

namespace liqdem {

struct PoreWaterCouplingOptions {
  SeepageForceForm form = SeepageForceForm::BedVolume;
  double porosity_cap = 0.6;  // BedVolume form only; see seepage_force_factor and docs/water.md
};

class PoreWaterCoupling : public StepModel {
 public:
  explicit PoreWaterCoupling(PoreWaterGrid grid, const PoreWaterCouplingOptions& options = {});

  std::string name() const override { return "pore_water"; }

  // First call: takes the current pore volumes as reference (no pressure change). Later calls:
  // advances the water by ctx.dt to the particles' positions. Then adds to every particle
  //   seepage  -sum_c v_pc * gradP_c * factor_c   (v_pc: its exact volume in cell c), and
  //   buoyancy -rho_w * (its volume in the grid) * g, rho_w = gamma_w / |g|.
  void add_forces(StepContext& ctx) override;

  // Upper bound of the stiffness the water couples to a particle, undrained (no flow):
  // 2 V_p f Ew h / PV_min, from the collective mode of all particles straddling one cell face
  // (docs/water.md). k / m is the same for every particle of one density; this returns the
  // value for the largest particle. Ew is the current stage's.
  double added_stiffness(const ParticleArrays& particles) const override;

  PoreWaterGrid& grid() { return grid_; }
  const PoreWaterGrid& grid() const { return grid_; }
  const PoreWaterCouplingOptions& options() const { return options_; }
  void set_options(const PoreWaterCouplingOptions& options);

 private:
  PoreWaterGrid grid_;
  PoreWaterCouplingOptions options_;
  bool started_ = false;
  std::vector<Vec3> gradient_;  // scratch: per cell, gradP * factor
};

}  // namespace liqdem
