#include "core/stages/TorsionShearStage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/boundaries/ConfiningPressure.hpp"
#include "core/stages/SpecimenDiagnostics.hpp"
#include "core/water/CapPressure.hpp"
#include "core/water/MembranePressure.hpp"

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

}  // namespace

TorsionShearStage::TorsionShearStage(StageRun& run, const StageSpec& spec, const TorsionShearLoading& load)
    : run_(run),
      spec_(spec),
      load_(load),
      specimen_(type_torsion_specimen(run.sim, run.water ? &run.water->grid().cells() : nullptr, load, spec.name)),
      area_(run.sim.domain().size().x() * run.sim.domain().size().y()),
      detector_(load.liquefaction),
      sigma0_(load.vertical_stress),
      sigma_eff_(load.vertical_stress),
      window_(load.consolidation_time / 20) {
  Simulation& sim = run.sim;
  // Membrane sides are loaded by the cell pressure; in water the membrane also holds the pore
  // water in (SpecimenInMembrane), which pushes the side grains back (MembranePressure). The y
  // walls of packing stay as stops at the packed width. With wall sides (and at constant volume)
  // the walls are the sides: the specimen keeps its width.
  if (load.sides == Sides::Membrane) {
    std::vector<double> sorted(sim.particles().radius);
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double column = std::sqrt(std::numbers::pi) * sorted[sorted.size() / 2];
    auto confining = std::make_unique<ConfiningPressure>(0.0, column);
    cell_pressure_ = confining.get();
    stage_models_.push_back(sim.add_model(std::move(confining)));
    if (run.water) {
      run.water->grid().enclose_in_membrane();
      auto membrane = std::make_unique<MembranePressure>(run.water->grid(), column);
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

double TorsionShearStage::soil_vertical_stress() const {
  const RigidGroup& g = run_.sim.groups()[plate_group_];
  return (g.member_force.z() - plate_mass_ * run_.sim.gravity().z()) / area_;
}

void TorsionShearStage::start_cycles() {
  Simulation& sim = run_.sim;
  cycling_ = true;
  if (load_.drainage != Drainage::Undrained) {
    RigidGroup& g = sim.groups()[plate_group_];
    g.prescribed_velocity[2] = [](double) { return 0.0; };
    sigma0_ = soil_vertical_stress();
  }
  ConsolidationResult c;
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
  consolidation_ = c;
  displacement_ = 0;
}

void TorsionShearStage::measure() {
  const RigidGroup& g = run_.sim.groups()[plate_group_];
  tau_ = -g.member_force.x() / area_;
  if (run_.water) {
    const double u = specimen_pore_pressure(run_.water->grid(), specimen_.cap);
    sigma_eff_ = load_.vertical_stress - u;
    ru_ = cycling_ ? (u - u0_) / sigma0_ : 0.0;
  } else {
    sigma_eff_ = soil_vertical_stress();
    ru_ = cycling_ ? 1.0 - sigma_eff_ / sigma0_ : 0.0;
  }
}

// A window, not the instant: the plate rings on the bed's contacts.
bool TorsionShearStage::settled(double t) {
  if (!load_.consolidation_strain_rate || !ramp_.complete(t)) return false;
  if (window_start_ && t < *window_start_ + window_) return false;
  const bool slow = window_start_ && std::abs(plate_dz_ - *window_dz_) / (window_ * specimen_.specimen_height) <
                                         *load_.consolidation_strain_rate;
  window_start_ = t;
  window_dz_ = plate_dz_;
  return slow;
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
  g.external_force.z() = -fraction * load_.vertical_stress * area_;
  if (cell_pressure_) cell_pressure_->set_pressure(fraction * load_.confining_pressure);
  if (!cycling_ && settled(sim.time())) control_->start_at(sim.time());
  if (!cycling_ && sim.time() >= control_->start()) start_cycles();
  if (!control_->strain_controlled() && cycling_)
    sim.groups()[plate_group_].external_force.x() = control_->plate_force(sim.time(), area_);
  measure();
  if (cell_pressure_ && !envelope_start_)
    envelope_start_.emplace(cell_pressure_->envelope_lo(), cell_pressure_->envelope_hi());
  if (!cycling_) return false;
  if (cell_pressure_ && load_.confining_pressure > 0) {
    double side_force = 0;
    for (std::size_t w : side_walls_) side_force += std::abs(sim.walls()[w].force_on_wall.y());
    wall_load_sum_ += side_force / (2 * load_.confining_pressure * sim.domain().size().x() * specimen_.specimen_height);
    ++wall_load_steps_;
  }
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
  if (envelope_start_) {
    // How far in the sides moved over the stage, by the envelopes and, in water, by the volume
    // the membrane displaced over the side area. The envelope is a median over a rough
    // surface's columns and moves as its grains rearrange: a rough check on the membrane's
    // travel, not a measure of volume (docs/water.md, "Membrane sides").
    const double side_area = 2 * sim.domain().size().x() * specimen_.specimen_height;
    r.side_envelope_inward_travel = 0.5 * ((cell_pressure_->envelope_lo() - envelope_start_->first) +
                                           (envelope_start_->second - cell_pressure_->envelope_hi()));
    if (membrane_pressure_) {
      const PoreWaterGrid& grid = run_.water->grid();
      double outside = 0;
      for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) outside += grid.outside_membrane(c);
      r.membrane_inward_travel = outside / side_area;
    }
  }
  // The stage's boundary models end with it; a later stage declares its own.
  for (ModelHandle m : stage_models_) sim.remove_model(m);
  if (run_.water) {
    run_.water->grid().clear_seals();
    for (std::size_t c : reservoir_) run_.water->grid().clear_prescribed_pressure(c);
  }
  r.time = ran;
  r.consolidation = consolidation_;
  r.liquefaction = detector_.result();
  r.specimen_height = specimen_.specimen_height;
  if (wall_load_steps_ > 0) r.side_wall_load_fraction = wall_load_sum_ / wall_load_steps_;
  r.plate_elements = specimen_.typed.plate.size();
  r.base_elements = specimen_.typed.base.size();
  r.consolidated_specimen = consolidated_specimen_;
  wall_friction_.reset();
  return r;
}

}  // namespace liqdem
