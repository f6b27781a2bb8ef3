#pragma once
// Pore water acting on the particles each DEM step: eq. (1) and Darcy flow on the cells
// (PoreWaterGrid), the seepage force of eq. (2) and buoyancy (submerged weight).
#include <vector>

#include "core/step/StepModel.hpp"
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
  StepPhase phase() const override { return StepPhase::PoreWater; }

  // While the grid has no pore volumes yet (neither reset nor restored): takes the current ones
  // as reference (no pressure change) and adds the force of the current pressures. Otherwise,
  // on the last step of a coupling interval, advances the water over the interval to the
  // particles' positions and adds to every particle the interval's impulse as a force,
  // steps x (seepage + buoyancy):
  //   seepage  -gradP(x_p) * sum_c v_pc factor_c  (v_pc: its exact volume in cell c), and
  //   buoyancy -rho_w * (its volume in the grid) * g, rho_w = gamma_w / |g|.
  // On the interval's other steps it only sums the grains' velocities (their mean gives the
  // water they carry).
  void add_forces(StepContext& ctx) override;
  bool adds_forces_this_step() const override {
    const int n = interval_ > 0 ? interval_ : requested_interval_;  // 0: to be chosen, may be 1
    return !grid_.has_pore_volume() || n == 0 || pending_steps_ + 1 >= n;
  }

  // Coupling interval in DEM steps (CouplingInterval.hpp): 0, the default, picks it at the next
  // step by automatic_coupling_interval; n >= 1 is checked then (check_coupling_interval) and
  // kept. Either way the choice holds until the next call or close_interval().
  void set_coupling_interval(int steps);
  // The interval in effect; 0 until the first step after set_coupling_interval/close_interval.
  int coupling_interval() const { return interval_; }
  // The water's fastest undrained mode, sqrt(added_stiffness / m_min) over moving particles.
  double undrained_frequency(const ParticleArrays& particles) const;
  // Ends the interval under way (a stage's end): advances the water over its steps so that
  // pressures and pore volumes belong to the particles' positions; the impulse of those steps,
  // fewer than one interval's, is not applied. The next step starts a fresh interval and chooses
  // it again (a new stage may change Ew, k or the step).
  void close_interval(const ParticleArrays& particles);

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
  void add_water_force(StepContext& ctx, double steps);  // the water's force, times steps
  void advance_over_interval(const ParticleArrays& particles);
  int choose_interval(const ParticleArrays& particles, double dt) const;

  PoreWaterGrid grid_;
  PoreWaterCouplingOptions options_;
  int requested_interval_ = 0;  // 0: automatic
  int interval_ = 0;            // in effect; 0: to be chosen at the next step
  int pending_steps_ = 0;       // steps since the last water update
  double pending_time_ = 0;     // their length [s]
  std::vector<Vec3> velocity_sum_;  // per particle, over the pending steps
  // Pressure gradient at x: component d linear along d between the two face gradients of the
  // cell holding x, bilinear across d between cell centres. Exact for a linear P, and, unlike a
  // cell-centred central difference, not blind to odd-even pressure modes. Continuous between
  // cells of equal permeability; across a face between unequal ones it jumps, as the true
  // gradient does where the same Darcy flux passes a different k.
  Vec3 gradient_at(const Vec3& x) const;
  // The face gradients of component d on its own staggered grid, laid out so that gradient_at
  // needs no clamp or wrap: along d fastest each cell's low then high face (the two sides of a
  // face differ where the cells' permeabilities do), then the cell centres across, with one ghost
  // layer on each side (a copy of the edge centre, or the centre across a periodic axis).
  void stagger_face_gradients();

  std::vector<Vec3> low_, high_;  // scratch: face pressure gradients per cell
  std::vector<double> face_gradient_[3];
  std::size_t across_stride_[3][2] = {};  // component d: step in face_gradient_[d] to the next centre along e1, e2
  std::vector<std::size_t> face_source_[3];  // component d: the cell each low/high pair of face_gradient_[d] copies
  std::vector<double> factor_;    // scratch: seepage factor per cell
};

}  // namespace liqdem
