#pragma once
// Pore water acting on the particles each DEM step: eq. (1) and Darcy flow on the cells
// (PoreWaterGrid), the seepage force of eq. (2) and buoyancy (submerged weight).
#include <vector>

#include "core/integration/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"
#include "core/water/SeepageForce.hpp"

namespace liqdem {

struct PoreWaterCouplingOptions {
  // The BedVolume form caps the porosity at the grid's skeleton_porosity_cap().
  SeepageForceForm form = SeepageForceForm::BedVolume;
};

class PoreWaterCoupling : public StepModel {
 public:
  explicit PoreWaterCoupling(PoreWaterGrid grid, const PoreWaterCouplingOptions& options = {});

  std::string name() const override { return "pore_water"; }

  // While the grid has no pore volumes yet (neither reset nor restored): takes the current ones
  // as reference (no pressure change). Otherwise advances the water by ctx.dt to the particles'
  // positions. Then adds to every particle
  //   seepage  -gradP(x_p) * sum_c v_pc factor_c  (v_pc: its exact volume in cell c), and
  //   buoyancy -rho_w * (its volume in the grid) * g, rho_w = gamma_w / |g|.
  void add_forces(StepContext& ctx) override;

  // Upper bound of the stiffness the water couples to a particle, undrained (no flow):
  // k_p = 12 (1 + r) V_p f Ew h / PV_min, an infinity-norm bound of the force response to
  // particle displacements (f the seepage factor, r the water carried per unit solid flux;
  // docs/water.md). Returned as m_min * max(k_p / m_p) over moving particles, which is what the
  // stable step (omega^2 = k / m_min) needs. Ew is the current stage's: query again after
  // set_parameters.
  double added_stiffness(const ParticleArrays& particles) const override;

  PoreWaterGrid& grid() { return grid_; }
  const PoreWaterGrid& grid() const { return grid_; }
  const PoreWaterCouplingOptions& options() const { return options_; }
  void set_options(const PoreWaterCouplingOptions& options) { options_ = options; }

 private:
  PoreWaterGrid grid_;
  PoreWaterCouplingOptions options_;
  // Pressure gradient at x: component d linear along d between the two face gradients of the
  // cell holding x, bilinear across d between cell centres. Continuous, exact for a linear P,
  // and, unlike a cell-centred central difference, not blind to odd-even pressure modes.
  Vec3 gradient_at(const Vec3& x) const;
  // The face gradients of component d on its own staggered grid, laid out so that gradient_at
  // needs no clamp or wrap: face planes along d fastest (n_d + 1, the last a copy of plane 0 on a
  // periodic axis), then the cell centres across, with one ghost layer on each side (a copy of
  // the edge centre, or the centre across a periodic axis).
  void stagger_face_gradients();

  std::vector<Vec3> low_, high_;  // scratch: face pressure gradients per cell
  std::vector<double> face_gradient_[3];
  std::size_t across_stride_[3][2] = {};  // component d: step in face_gradient_[d] to the next centre along e1, e2
  std::vector<double> factor_;    // scratch: seepage factor per cell
};

}  // namespace liqdem
