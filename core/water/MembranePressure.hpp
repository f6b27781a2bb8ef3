#pragma once
#include "core/step/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"

namespace liqdem {

// The membrane's load on the grains it rests on: F_i = sum_t (Pc - u_t) dV_t / dx_i over the tiles
// t resting on grain i (MembraneSurface), V_t the tile's volume outside the specimen and u_t the
// excess pressure of the cell the surface is in there. The cell pressure Pc pushes the membrane
// in, the pore water pushes it out, each on the whole side area: F . dx is the work both pay
// as the surface sweeps dV, so the coupling with eq. (1) is symmetric, as the cap's is. Its y part
// is (Pc - u_t) a^2 per tile; a tile on the flank of its grain also pushes the grain along x and z
// (a^2 (x_i - x_t) / R). It has no floor: where u exceeds Pc the water pushes the surface, and the
// grain under it, out. Run it after the water's update in the same step, which drapes the surface.
// The surface rests on the base's and the plate's grains too (sealed over the pedestal's and the
// cap's sides): their forces go to their rigid groups like any member force, the fixed base's to
// nothing, the plate's into its motion, and plate_force() says how much of the plate's member
// force is the membrane's, so that the plate's grain load (sigma_v, tau) can leave it out.
class MembranePressure : public StepModel {
 public:
  explicit MembranePressure(const PoreWaterGrid& grid);
  std::string name() const override { return "membrane_pressure"; }
  StepPhase phase() const override { return StepPhase::WaterOnBoundary; }
  bool runs_inside_parallel_region() const override { return true; }
  // The cell pressure Pc on the membrane's outside [Pa].
  void set_cell_pressure(double pressure);
  double cell_pressure() const { return cell_pressure_; }
  void add_forces(StepContext& ctx) override;
  // The y force the membrane put on the grains at the last add_forces, summed over both sides
  // with the inward direction positive [N].
  double lateral_force() const { return lateral_force_; }
  // The force the membrane put on the loading plate's grains (ParticleType::LoadingPlate) at the
  // last add_forces [N].
  const Vec3& plate_force() const { return plate_force_; }
  // The undrained spring of a grain under the surface of a cell moving with all the cell's
  // tiles: Ew A_g h^2 / PV_min, A_g the most tile area a grain can carry.
  double added_stiffness(const ParticleArrays& particles) const override;

 private:
  const PoreWaterGrid& grid_;
  double cell_pressure_ = 0;
  double lateral_force_ = 0;
  Vec3 plate_force_ = Vec3::Zero();
};

}  // namespace liqdem
