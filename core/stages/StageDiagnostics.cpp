#include "core/stages/StageDiagnostics.hpp"

#include <cstdint>
#include <variant>

#include "core/stages/SpecimenDiagnostics.hpp"
#include "core/water/SkemptonB.hpp"

namespace liqdem {

namespace {

// Writes attributes under one stage's prefix.
class StageAttributes {
 public:
  StageAttributes(const std::string& stage, std::map<std::string, AttributeValue>& d) : prefix_(stage + "/"), d_(d) {}
  void operator()(const std::string& name, double value) { d_[prefix_ + name] = value; }
  void count(const std::string& name, std::int64_t value) { d_[prefix_ + name] = value; }
  void flag(const std::string& name, bool value) { d_[prefix_ + name] = std::int64_t{value}; }
  void specimen(const std::string& prefix, const SpecimenState& s) { report_specimen_state(d_, prefix_ + prefix, s); }

 private:
  std::string prefix_;
  std::map<std::string, AttributeValue>& d_;
};

void add(StageAttributes& a, const PackingResult& r) {
  a.flag("settled", r.settled);
  a("time_s", r.time);
  a("bed_height_m", r.bed_height);
  a("porosity", r.porosity);
  a("void_ratio", r.porosity / (1 - r.porosity));
  if (r.specimen) a.specimen("", *r.specimen);
}

void add(StageAttributes& a, const HoldResult& r) { a("time_s", r.time); }

void add(StageAttributes& a, const TorsionShearResult& r) {
  a("start_kinetic_energy_ratio", r.start_kinetic_energy_ratio);
  if (r.consolidation) {
    if (r.consolidation->pore_pressure) a("pore_pressure_at_cycle_start_pa", *r.consolidation->pore_pressure);
    a("consolidation_settlement_m", r.consolidation->settlement);
    a("consolidation_time_s", r.consolidation->time);
    a("consolidation_end_strain_rate_per_s", r.consolidation->end_strain_rate);
    if (r.consolidation->end_creep_strain) a("consolidation_end_creep_strain", *r.consolidation->end_creep_strain);
    a("effective_vertical_stress_at_cycle_start_pa", r.consolidation->vertical_stress);
    if (r.consolidation->grain_vertical_stress)
      a("consolidation_grain_vertical_stress_pa", *r.consolidation->grain_vertical_stress);
  }
  auto travel = [&a](const std::string& prefix, const TorsionShearResult::SideTravel& t) {
    a(prefix + "side_envelope_inward_travel_m", t.median_envelope);
    a(prefix + "side_mean_envelope_inward_travel_m", t.mean_envelope);
    if (t.membrane) a(prefix + "membrane_inward_travel_m", *t.membrane);
    if (t.grain_surface) a(prefix + "grain_surface_inward_travel_m", *t.grain_surface);
  };
  if (r.side_travel_stage) travel("", *r.side_travel_stage);
  if (r.side_travel_cycles) travel("cycles_", *r.side_travel_cycles);
  if (r.load_step) {
    const TorsionShearResult::LoadStep& s = *r.load_step;
    a("load_step_increment_pa", s.increment);
    a("load_step_pore_pressure_rise_pa", s.pore_pressure_rise);
    a("load_step_unbaselined_rise_pa", s.unbaselined_rise);
    a("load_step_drift_pa", s.drift);
    a("load_step_B", s.pore_pressure_rise / s.increment);
    a("load_step_skeleton_bulk_modulus_pa", s.skeleton_bulk_modulus);
    if (s.interior_porosity) {
      a("load_step_interior_porosity", *s.interior_porosity);
      a("load_step_expected_B", skempton_B(*s.interior_porosity, s.skeleton_bulk_modulus, s.water_bulk_modulus));
    }
  }
  if (r.membrane_unsupported_fraction) a("membrane_unsupported_tile_fraction", *r.membrane_unsupported_fraction);
  if (r.grain_surface_missed_tiles) a.count("grain_surface_missed_tiles", *r.grain_surface_missed_tiles);
  a("time_s", r.time);
  a.flag("liquefied", r.liquefaction.liquefied);
  a("cycles_to_liquefaction", r.liquefaction.cycles_to_liquefaction);
  a("max_pore_pressure_ratio", r.liquefaction.max_pore_pressure_ratio);
  a("max_double_amplitude_strain", r.liquefaction.max_double_amplitude_strain);
  a("specimen_height_m", r.specimen_height);
  if (r.side_wall_load_fraction) a("side_wall_load_fraction", *r.side_wall_load_fraction);
  if (r.loaded_area_ratio) a("loaded_area_ratio", *r.loaded_area_ratio);
  if (r.membrane_lateral_force_ratio) a("membrane_lateral_force_ratio", *r.membrane_lateral_force_ratio);
  if (r.membrane_plate_vertical_force_ratio)
    a("membrane_plate_vertical_force_ratio", *r.membrane_plate_vertical_force_ratio);
  a.count("plate_elements", static_cast<std::int64_t>(r.plate_elements));
  a("plate_weight_stress_pa", r.plate_weight_stress);
  a.count("base_elements", static_cast<std::int64_t>(r.base_elements));
  if (r.consolidated_specimen) a.specimen("consolidated_", *r.consolidated_specimen);
  if (r.final_specimen) a.specimen("final_", *r.final_specimen);
}

void add(StageAttributes& a, const BoilingResult& r) {
  a("time_s", r.time);
  a("injected_volume_m3", r.injected_volume);
  a("source_void_ratio_before", r.source_void_ratio_before);
  a("source_void_ratio_after", r.source_void_ratio_after);
  a("source_peak_excess_pressure_pa", r.source_peak_excess_pressure);
  a("source_mean_driving_pressure_pa", r.source_mean_driving_pressure);
  a("critical_gradient", r.critical_gradient);
  a("critical_pressure_pa", r.critical_pressure);
  a("bed_surface_m", r.bed_surface);
  a.count("column_particles", static_cast<std::int64_t>(r.column_particles));
  a("column_rise_m", r.column_rise);
}

void add(StageAttributes& a, const StageWaterResult& w) {
  a.count("water_coupling_interval", w.coupling_interval);
  a("skempton_B", w.skempton_B);
  a("skeleton_bulk_modulus_pa", w.skeleton_bulk_modulus);
  a("water_bulk_modulus_pa", w.water_bulk_modulus);
  a("bed_porosity", w.bed_porosity);
}

}  // namespace

void add_stage_diagnostics(const StageOutcome& outcome, std::map<std::string, AttributeValue>& diagnostics) {
  StageAttributes a(outcome.stage, diagnostics);
  // One add() per stage type: a result type without one does not compile.
  std::visit([&](const auto& r) { add(a, r); }, outcome.result);
  if (outcome.water) add(a, *outcome.water);
}

}  // namespace liqdem
