#pragma once
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/stages/ConsolidationWindows.hpp"
#include "core/stages/CyclicShearControl.hpp"
#include "core/stages/LiquefactionDetector.hpp"
#include "core/stages/LoadRamp.hpp"
#include "core/stages/SideWallFriction.hpp"
#include "core/stages/Stage.hpp"
#include "core/stages/StageResults.hpp"
#include "core/stages/TorsionSpecimen.hpp"
#include "core/stages/UndrainedLoadStep.hpp"

namespace liqdem {

class CapPressure;
class ConfiningPressure;
class MembranePressure;

// Paper Figs. 1, 4, 5: a strip of a hollow-cylinder torsion specimen. From the packed bed the
// elements are typed (1 base, fixed; 2 loading plate; 3/4 outermost on each y side), the y walls
// give way to Fc = Pc pi r^2 on types 3/4, the plate carries the vertical stress, the specimen
// consolidates under it, and then the plate imposes the cyclic shear: a displacement history
// (strain control) or a force history (stress control, by cyclic stress ratio). The bed must be
// at rest when the stage starts (the settling criterion's kinetic-energy ratio), or it is refused.
class TorsionShearStage {
 public:
  TorsionShearStage(StageRun& run, const StageSpec& spec, const TorsionShearLoading& loading);
  SeriesProbe probe();
  // Every step: the plate's travel and the loads' ramps are integrated step by step, and the
  // liquefaction detector and the stops' load fraction look at every step of the cycles.
  bool due(double) const { return true; }
  bool after_step(double stage_time);
  TorsionShearResult finish(double ran);

 private:
  Vec3 plate_grain_load() const;
  double soil_vertical_stress() const;
  // The consolidation's end: the specimen sealed (in water) and sigma_v0 taken; the cycles start
  // then, or after the B check's load step.
  void seal();
  void start_cycles();
  // The B check's rise on sigma_v and Pc at t [Pa] (UndrainedLoadStep), 0 without it.
  double load_step_rise(double t) const;
  void observe_load_step();
  void measure();
  void measure_sides();
  // The specimen between base, cap and sides (the membrane's envelopes, or the rigid walls),
  // written as a row of <stage>/specimen_state at `cycle`.
  std::optional<SpecimenState> record_specimen_state(double cycle);

  StageRun& run_;
  const TorsionShearLoading& load_;
  double start_motion_;  // the bed's settling measure when handed to the stage, checked before typing
  TorsionSpecimen specimen_;
  std::optional<SideWallFriction> wall_friction_;  // restores the walls' friction with the stage
  double area_;  // m^2, the plate's (the domain's x-y)
  ConfiningPressure* cell_pressure_ = nullptr;
  MembranePressure* membrane_pressure_ = nullptr;
  CapPressure* cap_pressure_ = nullptr;
  std::vector<ModelHandle> stage_models_;  // the three above that exist, removed at the finish
  std::size_t plate_group_ = 0;
  double plate_mass_ = 0;
  Vec3 plate_start_ = Vec3::Zero();
  LoadRamp ramp_;
  // Shared with the plate's prescribed velocity, which may outlive the stage.
  std::shared_ptr<CyclicShearControl> control_;
  LiquefactionDetector detector_;
  std::vector<std::size_t> reservoir_;   // the cells above the cap while it is sealed
  std::vector<std::size_t> side_walls_;  // the y walls (stops with membrane sides)
  // Sums over the cycles' steps (measure_sides).
  struct SideLoads {
    double stops = 0, loaded_area = 0, membrane_force = 0, net_pressure_force = 0, plate_membrane_force = 0;
    long steps = 0;
  } sides_;
  // How far in the sides are, by each measure of TorsionShearResult::SideTravel [m]: at the
  // stage's first step (after the first selection of side elements) and when the cycles start.
  struct SidePositions {
    double median_envelope = 0, mean_envelope = 0;
    std::optional<double> membrane;
    std::vector<double> grain_surface;  // in water: per tile (MembraneSurface::grain_surface)
  };
  SidePositions side_positions() const;
  static TorsionShearResult::SideTravel side_travel(const SidePositions& from, const SidePositions& now);
  std::optional<SidePositions> sides_at_start_, sides_at_cycles_;
  double displacement_ = 0, plate_dz_ = 0;  // plate motion since the stage start
  double sigma0_;                           // effective vertical stress when the cycles start
  double u0_ = 0;                           // pore pressure when the cycles start
  double ru_ = 0, tau_ = 0, sigma_eff_;
  bool sealed_ = false, cycling_ = false;
  // The B check under way: its schedule and windows, and the result it fills.
  struct LoadStepRun {
    UndrainedLoadStep step;
    TorsionShearResult::LoadStep result;
  };
  std::optional<LoadStepRun> load_step_;
  std::optional<ConsolidationResult> consolidation_;
  std::string state_series_;  // <stage>/specimen_state
  long cycles_recorded_ = 0;
  std::optional<SpecimenState> consolidated_specimen_;
  ConsolidationWindows consolidation_windows_;  // the consolidation's end and sigma_v0
  double dt_ = 0;
};

}  // namespace liqdem
