#include "core/stages/TorsionShearStage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/boundaries/ConfiningPressure.hpp"
#include "core/stages/ElementTyping.hpp"
#include "core/stages/SpecimenDiagnostics.hpp"
#include "core/water/CapPressure.hpp"
#include "core/water/MembranePressure.hpp"
#include "core/water/MembraneSurface.hpp"
#include "core/water/SkeletonBulkModulus.hpp"

namespace liqdem {

namespace {

// Pore-volume weighted mean excess pressure of the sealed specimen: the cell layers below the cap.
double specimen_pore_pressure(const PoreWaterGrid& grid, int cap) {
  double sum = 0, volume = 0;
  const CellGrid& cells = grid.cells();
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    if (cells.ijk(c)[2] >= cap) continue;
    sum += grid.pressure(c) * grid.pore_volume(c);
    volume += grid.pore_volume(c);
  }
  return volume > 0 ? sum / volume : 0.0;
}

// The stage types its base and plate from the bed it is handed. A bed still falling (packed too
// briefly, in water most of all) makes a plate of its top grains that sinks into the cloud under
// sigma_v, squeezing grains up past it and the membrane in through whole cells. So the start must
// meet the packing's own criterion of rest, the settling criterion's default kinetic-energy ratio.
double require_bed_at_rest(const Simulation& sim, const std::string& stage) {
  const double ratio = settling_measure(sim), limit = SettlingCriterion{}.kinetic_energy_ratio;
  if (ratio <= limit) return ratio;
  const ParticleArrays& p = sim.particles();
  double speed = 0, fall = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    speed += p.velocity[i].norm();
    fall += p.velocity[i].z();
  }
  const double n = static_cast<double>(p.size());
  std::ostringstream msg;
  msg << "stage '" << stage << "': the bed is still moving when the torsion stage starts: its kinetic-energy ratio "
      << "KE / sum(m |g| 2 r) is " << ratio << ", above the limit " << limit
      << " (the settling criterion's default kinetic_energy_ratio, fixed whatever the packing's own "
         "end.settling asks); the grains' mean speed is "
      << speed / n << " m/s, their mean vertical velocity " << fall / n
      << " m/s. A plate typed from a moving bed sinks into it; pack until this limit is met (end.settling "
         "on the packing stage with kinetic_energy_ratio at most "
      << limit << " and an end.time long enough to reach it)";
  throw std::invalid_argument(msg.str());
}

}  // namespace

TorsionShearStage::TorsionShearStage(StageRun& run, const StageSpec& spec, const TorsionShearLoading& load)
    : run_(run),
      load_(load),
      start_motion_(require_bed_at_rest(run.sim, spec.name)),
      specimen_(type_torsion_specimen(run.sim, run.water ? &run.water->grid().cells() : nullptr, load, spec.name)),
      area_(run.sim.domain().size().x() * run.sim.domain().size().y()),
      detector_(load.liquefaction),
      sigma0_(load.vertical_stress),
      sigma_eff_(load.vertical_stress),
      consolidation_windows_(load.consolidation_time / 20, specimen_.specimen_height, 1.0 / load.control.frequency,
                             load.consolidation_strain_rate, load.consolidation_creep_strain) {
  Simulation& sim = run.sim;
  // Membrane sides are loaded by the cell pressure. Dry, it pushes each side element (types 3/4,
  // picked by ConfiningPressure) with eq. (3)'s Pc pi r^2. In water the membrane is a surface
  // draped over the grains that holds the pore water in (MembraneSurface) and carries both
  // pressures on the whole side area (MembranePressure); ConfiningPressure then only picks the
  // side elements. The y walls of packing stay as stops at the packed width. With wall sides
  // (and at constant volume) the walls are the sides: the specimen keeps its width.
  if (load.sides == Sides::Membrane) {
    std::vector<double> sorted(sim.particles().radius);
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median_radius = sorted[sorted.size() / 2];
    const double column = std::sqrt(std::numbers::pi) * median_radius;
    auto confining = std::make_unique<ConfiningPressure>(0.0, column);
    cell_pressure_ = confining.get();
    stage_models_.push_back(sim.add_model(std::move(confining)));
    if (run.water) {
      PoreWaterGrid& grid = run.water->grid();
      grid.enclose_in_membrane(sim.particles(), specimen_.cap, median_radius, specimen_.largest_diameter);
      auto membrane = std::make_unique<MembranePressure>(grid);
      membrane_pressure_ = membrane.get();
      stage_models_.push_back(sim.add_model(std::move(membrane)));
    }
  }

  wall_friction_.emplace(sim, load.wall_friction);
  sim.remove_groups();
  sim.add_group(RigidGroup::fixed("base", specimen_.typed.base));
  RigidGroup plate;
  plate.name = "loading_plate";
  plate.members = specimen_.typed.plate;
  // The stresses rise over the first half of the consolidation; the cycles start at its end, or
  // earlier once the plate has settled.
  ramp_ = {sim.time(), 0.5 * load.consolidation_time};
  control_ = std::make_shared<CyclicShearControl>(load.control, load.vertical_stress, specimen_.specimen_height,
                                                  sim.time() + load.consolidation_time);
  plate.prescribed_velocity[1] = [](double) { return 0.0; };
  if (control_->strain_controlled())
    plate.prescribed_velocity[0] = [control = control_](double t) { return control->plate_velocity(t); };
  plate_group_ = sim.add_group(std::move(plate));

  for (std::uint32_t i : specimen_.typed.plate) {
    plate_mass_ += sim.particles().mass[i];
    plate_start_ += sim.particles().mass[i] * sim.particles().position[i];
  }
  plate_start_ /= plate_mass_;

  // Consolidation drains through the top, as a laboratory specimen does before its valves close.
  // Then the specimen is sealed at the cap; the water above it is held at zero excess pressure.
  if (run.water) {
    // The cap's piston force and the membrane read the pressures every step, and the cap with the
    // water below is a stiff spring: a force from pressures a few steps old would pump energy into it.
    run.water->set_coupling_interval(1);
    run.water->grid().set_drained(DomainFace::ZHigh, true);
    auto model = std::make_unique<CapPressure>(run.water->grid(), specimen_.cap, specimen_.typed.plate);
    cap_pressure_ = model.get();
    stage_models_.push_back(sim.add_model(std::move(model)));
  }

  // With membrane sides the y walls are stops: how much of Pc they take over the cycles tells
  // whether the membrane or the stops held the specimen.
  for (std::size_t w = 0; w < sim.walls().size(); ++w)
    if (std::abs(sim.walls()[w].normal.y()) > 0.5) side_walls_.push_back(w);
  state_series_ = spec.name + "/specimen_state";
  run.out.declare_series(state_series_, {{"cycle", "1"}, {"interior_porosity", "1"}, {"coordination_number", "1"},
                                         {"fabric_anisotropy", "1"}});
  // The step for the stage, with its models in place: the plate's motion integrates with it.
  sim.prepare();
  dt_ = sim.time_step();
}

std::optional<SpecimenState> TorsionShearStage::record_specimen_state(double cycle) {
  const Domain& d = run_.sim.domain();
  const double y_lo = cell_pressure_ ? cell_pressure_->envelope_lo() : d.lo.y();
  const double y_hi = cell_pressure_ ? cell_pressure_->envelope_hi() : d.hi.y();
  const std::optional<SpecimenState> state =
      measure_torsion_specimen(run_.sim, specimen_.base_z, specimen_.plate_level + plate_dz_, y_lo, y_hi);
  if (!state) return state;
  const double row[] = {cycle, state->interior.porosity, state->coordination_number, state->fabric.anisotropy};
  // The stage's end adds a row unless a cycle's end just did.
  if (cycle == 0 || cycle > static_cast<double>(cycles_recorded_) + 1e-3)
    run_.out.append_series(state_series_, run_.sim.time(), row);
  return state;
}

// The plate's member force less the membrane's on its grains: the grains' load on the plate.
// The membrane's share moves the plate (it is the reciprocal of the water it sweeps round the
// plate's flanks) but is no stress the specimen carries.
Vec3 TorsionShearStage::plate_grain_load() const {
  const Vec3 membrane = membrane_pressure_ ? membrane_pressure_->plate_force() : Vec3::Zero();
  return run_.sim.groups()[plate_group_].member_force - membrane;
}

double TorsionShearStage::soil_vertical_stress() const {
  return (plate_grain_load().z() - plate_mass_ * run_.sim.gravity().z()) / area_;
}

void TorsionShearStage::seal() {
  Simulation& sim = run_.sim;
  sealed_ = true;
  if (load_.drainage != Drainage::Undrained) {
    RigidGroup& g = sim.groups()[plate_group_];
    g.prescribed_velocity[2] = [](double) { return 0.0; };
    // The plate rings on the bed's contacts: one sample of its stress is not sigma_v0.
    sigma0_ = consolidation_windows_.mean_stress().value_or(soil_vertical_stress());
  }
  ConsolidationResult c;
  c.grain_vertical_stress = consolidation_windows_.mean_stress();
  if (run_.water) {
    // What is left of the consolidation's excess pressure is the back pressure the cycles start
    // from, as in a laboratory test: ru counts the rise above it.
    // Above the cap the water is the drainage line's, free to follow the plate: held at zero
    // excess pressure. Left to Darcy flow through the plate's grains, the water the moving plate
    // leaves behind would pull it on into the specimen, a negative stiffness beside the cap's.
    PoreWaterGrid& grid = run_.water->grid();
    std::vector<char> in_cap(sim.particles().size(), 0);
    for (std::uint32_t i : specimen_.typed.plate) in_cap[i] = 1;
    grid.hold_specimen_under_cap(specimen_.cap, std::move(in_cap));
    for (std::size_t cell = 0; cell < grid.cells().cell_count(); ++cell)
      if (grid.cells().ijk(cell)[2] >= specimen_.cap) {
        grid.set_prescribed_pressure(cell, 0.0);
        reservoir_.push_back(cell);
      }
    cap_pressure_->engage();
    u0_ = specimen_pore_pressure(grid, specimen_.cap);
    sigma0_ = load_.vertical_stress - u0_;
    c.pore_pressure = u0_;
  }
  consolidated_specimen_ = record_specimen_state(0);
  c.settlement = -plate_dz_;
  c.time = sim.time() - ramp_.start;
  // Still settling when the cycles start means the consolidation was too short: a loose
  // specimen then collapses away from a plate held at constant volume.
  c.end_strain_rate = -sim.groups()[plate_group_].velocity.z() / specimen_.specimen_height;
  c.end_creep_strain = consolidation_windows_.creep_strain();
  c.vertical_stress = sigma0_;
  consolidation_ = c;
  displacement_ = 0;
  if (!load_.undrained_load_step) {
    start_cycles();
    return;
  }
  // The B check: K over the bed between the membrane's envelopes, n the interior's.
  LoadStepRun step;
  step.step = UndrainedLoadStep(sim.time(), load_.control.frequency, *load_.undrained_load_step);
  step.result.increment = *load_.undrained_load_step;
  if (consolidated_specimen_) step.result.interior_porosity = consolidated_specimen_->interior.porosity;
  const double volume = sim.domain().size().x() * (cell_pressure_->envelope_hi() - cell_pressure_->envelope_lo()) *
                        bed_height(sim.particles(), specimen_.base_z);
  step.result.skeleton_bulk_modulus =
      skeleton_bulk_modulus(sim.particles(), sim.neighbours(), sim.contact_law(), sim.domain().length_x(), volume);
  step.result.water_bulk_modulus = run_.water->grid().parameters().bulk_modulus;
  load_step_ = step;
  control_->start_at(step.step.end());
}

double TorsionShearStage::load_step_rise(double t) const { return load_step_ ? load_step_->step.rise(t) : 0.0; }

void TorsionShearStage::observe_load_step() {
  const double t = run_.sim.time();
  const double u = specimen_pore_pressure(run_.water->grid(), specimen_.cap);
  UndrainedLoadStep& step = load_step_->step;
  step.observe(t, u);
  if (t < control_->start()) return;
  load_step_->result.pore_pressure_rise = step.pore_pressure_rise();
  load_step_->result.unbaselined_rise = step.unbaselined_rise();
  load_step_->result.drift = step.drift();
  // The cycles count ru from the pressure they start at, the loads back where they were sealed.
  u0_ = u;
  sigma0_ = load_.vertical_stress - u0_;
  consolidation_->pore_pressure = u0_;
  consolidation_->vertical_stress = sigma0_;
  start_cycles();
}

void TorsionShearStage::start_cycles() {
  cycling_ = true;
  if (cell_pressure_) sides_at_cycles_ = side_positions();
}

void TorsionShearStage::measure() {
  tau_ = -plate_grain_load().x() / area_;
  if (run_.water) {
    const double u = specimen_pore_pressure(run_.water->grid(), specimen_.cap);
    sigma_eff_ = load_.vertical_stress + load_step_rise(run_.sim.time()) - u;
    ru_ = cycling_ ? (u - u0_) / sigma0_ : 0.0;
  } else {
    sigma_eff_ = soil_vertical_stress();
    ru_ = cycling_ ? 1.0 - sigma_eff_ / sigma0_ : 0.0;
  }
}

// Over the cycles: the stops' y force over Pc times the side area; eq. (3)'s loaded area
// sum(pi r^2) of the side elements over the side area; in water, the membrane's y force against
// (Pc - u) times the side area, u the specimen's mean excess pressure.
void TorsionShearStage::measure_sides() {
  const Simulation& sim = run_.sim;
  const double side_area = 2 * sim.domain().size().x() * specimen_.specimen_height;
  double stops = 0;
  for (std::size_t w : side_walls_) stops += std::abs(sim.walls()[w].force_on_wall.y());
  sides_.stops += stops / (load_.confining_pressure * side_area);
  sides_.loaded_area += side_loaded_area(sim.particles()) / side_area;
  if (membrane_pressure_) {
    sides_.membrane_force += membrane_pressure_->lateral_force();
    const double u = specimen_pore_pressure(run_.water->grid(), specimen_.cap);
    sides_.net_pressure_force += (membrane_pressure_->cell_pressure() - u) * run_.water->grid().membrane()->side_area();
    sides_.plate_membrane_force += membrane_pressure_->plate_force().z() / (load_.vertical_stress * area_);
  }
  ++sides_.steps;
}

// The envelopes' inward position is half the width they lost, (lo - hi) / 2; the membrane's the
// mean of both sides' depths in from the grid's y boundaries, the grain surface's per tile. Only
// their changes are compared: the envelopes and the grain surface sit on the grains' outer points, the
// membrane bridges the hollows between them.
TorsionShearStage::SidePositions TorsionShearStage::side_positions() const {
  SidePositions s;
  s.median_envelope = 0.5 * (cell_pressure_->envelope_lo() - cell_pressure_->envelope_hi());
  s.mean_envelope = 0.5 * (cell_pressure_->mean_envelope_lo() - cell_pressure_->mean_envelope_hi());
  if (membrane_pressure_) {
    const MembraneSurface& m = *run_.water->grid().membrane();
    s.membrane = 0.5 * (m.mean_depth(0) + m.mean_depth(1));
    s.grain_surface = m.grain_surface(run_.sim.particles());
  }
  return s;
}

TorsionShearResult::SideTravel TorsionShearStage::side_travel(const SidePositions& from, const SidePositions& now) {
  TorsionShearResult::SideTravel t;
  t.median_envelope = now.median_envelope - from.median_envelope;
  t.mean_envelope = now.mean_envelope - from.mean_envelope;
  if (now.membrane) t.membrane = *now.membrane - *from.membrane;
  // The grain surface's travel: the mean change over the tiles whose line met a grain both times.
  double moved = 0;
  long tiles = 0;
  for (std::size_t k = 0; k < now.grain_surface.size(); ++k)
    if (std::isfinite(now.grain_surface[k]) && std::isfinite(from.grain_surface[k])) {
      moved += now.grain_surface[k] - from.grain_surface[k];
      ++tiles;
    }
  if (tiles > 0) t.grain_surface = moved / static_cast<double>(tiles);
  return t;
}

SeriesProbe TorsionShearStage::probe() {
  const double height = specimen_.specimen_height;
  return [this, height](Series s) -> std::optional<std::vector<double>> {
    switch (s) {
      case Series::PlatePosition:
        return std::vector<double>{plate_start_.x() + displacement_, plate_start_.z() + plate_dz_};
      case Series::ShearDisplacement: return std::vector<double>{displacement_};
      case Series::ShearStrain: return std::vector<double>{displacement_ / height};
      case Series::ShearStress: return std::vector<double>{tau_};
      case Series::PorePressureRatio: return std::vector<double>{ru_};
      case Series::EffectiveNormalStress: return std::vector<double>{sigma_eff_};
      default: return std::nullopt;
    }
  };
}

bool TorsionShearStage::after_step(double) {
  Simulation& sim = run_.sim;
  RigidGroup& g = sim.groups()[plate_group_];
  displacement_ += g.velocity.x() * dt_;
  plate_dz_ += g.velocity.z() * dt_;
  const double fraction = ramp_.fraction(sim.time());
  const double rise = load_step_rise(sim.time());
  // The ram takes off the membrane's push on the plate's spherical flanks (a cap's flanks are
  // vertical, so a laboratory membrane puts no load on it), so the grains carry sigma_v; the
  // push is the last step's, one step behind.
  const Vec3 membrane_on_plate = membrane_pressure_ ? membrane_pressure_->plate_force() : Vec3::Zero();
  g.external_force.z() = -(fraction * load_.vertical_stress + rise) * area_ - membrane_on_plate.z();
  if (membrane_pressure_)
    membrane_pressure_->set_cell_pressure(fraction * load_.confining_pressure + rise);
  else if (cell_pressure_)
    cell_pressure_->set_pressure(fraction * load_.confining_pressure);
  if (!sealed_ && ramp_.complete(sim.time()) &&
      consolidation_windows_.observe(sim.time(), plate_dz_, soil_vertical_stress()))
    control_->start_at(sim.time());
  if (!sealed_ && sim.time() >= control_->start()) seal();
  if (!control_->strain_controlled())
    g.external_force.x() = (cycling_ ? control_->plate_force(sim.time(), area_) : 0.0) - membrane_on_plate.x();
  measure();
  if (sealed_ && !cycling_) observe_load_step();
  if (cell_pressure_ && !sides_at_start_) sides_at_start_ = side_positions();
  if (!cycling_) return false;
  if (cell_pressure_ && load_.confining_pressure > 0) measure_sides();
  const double cycles = control_->cycles(sim.time());
  if (static_cast<long>(std::floor(cycles)) > cycles_recorded_) {
    record_specimen_state(static_cast<double>(cycles_recorded_ + 1));
    ++cycles_recorded_;
  }
  detector_.observe(cycles, displacement_ / specimen_.specimen_height, ru_);
  // Settled early, the cycles end before the stage's longest time.
  return detector_.ends_stage() || cycles >= load_.control.cycles;
}

TorsionShearResult TorsionShearStage::finish(double ran) {
  Simulation& sim = run_.sim;
  TorsionShearResult r;
  if (cycling_) r.final_specimen = record_specimen_state(control_->cycles(sim.time()));
  if (sides_at_start_) {
    const SidePositions now = side_positions();
    r.side_travel_stage = side_travel(*sides_at_start_, now);
    if (sides_at_cycles_) r.side_travel_cycles = side_travel(*sides_at_cycles_, now);
    if (const MembraneSurface* m = membrane_pressure_ ? run_.water->grid().membrane() : nullptr) {
      r.membrane_unsupported_fraction = m->unsupported_tiles() * m->tile_area() / m->side_area();
      const std::vector<double>& g = now.grain_surface;
      r.grain_surface_missed_tiles = std::count_if(g.begin(), g.end(), [](double D) { return !std::isfinite(D); });
    }
  }
  // The stage's boundary models end with it; a later stage declares its own.
  for (ModelHandle m : stage_models_) sim.remove_model(m);
  if (run_.water) {
    run_.water->grid().clear_seals();
    for (std::size_t c : reservoir_) run_.water->grid().clear_prescribed_pressure(c);
  }
  r.time = ran;
  r.start_kinetic_energy_ratio = start_motion_;
  r.consolidation = consolidation_;
  r.liquefaction = detector_.result();
  r.specimen_height = specimen_.specimen_height;
  if (sides_.steps > 0) {
    r.side_wall_load_fraction = sides_.stops / sides_.steps;
    r.loaded_area_ratio = sides_.loaded_area / sides_.steps;
    if (membrane_pressure_) {
      r.membrane_lateral_force_ratio = sides_.membrane_force / sides_.net_pressure_force;
      r.membrane_plate_vertical_force_ratio = sides_.plate_membrane_force / sides_.steps;
    }
  }
  r.plate_elements = specimen_.typed.plate.size();
  r.plate_weight_stress = -plate_mass_ * run_.sim.gravity().z() / area_;
  r.base_elements = specimen_.typed.base.size();
  r.consolidated_specimen = consolidated_specimen_;
  if (load_step_ && cycling_) r.load_step = load_step_->result;
  wall_friction_.reset();
  return r;
}

}  // namespace liqdem
