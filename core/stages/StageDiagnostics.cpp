#include "core/stages/StageDiagnostics.hpp"

#include <cstdint>
#include <variant>

#include "core/stages/SpecimenDiagnostics.hpp"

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
  if (r.consolidation) {
    if (r.consolidation->pore_pressure) a("pore_pressure_at_cycle_start_pa", *r.consolidation->pore_pressure);
    a("consolidation_settlement_m", r.consolidation->settlement);
    a("consolidation_time_s", r.consolidation->time);
    a("consolidation_end_strain_rate_per_s", r.consolidation->end_strain_rate);
    if (r.consolidation->end_creep_strain) a("consolidation_end_creep_strain", *r.consolidation->end_creep_strain);
    a("effective_vertical_stress_at_cycle_start_pa", r.consolidation->vertical_stress);
  }
  if (r.side_envelope_inward_travel) a("side_envelope_inward_travel_m", *r.side_envelope_inward_travel);
  if (r.membrane_inward_travel) a("membrane_inward_travel_m", *r.membrane_inward_travel);
  a("time_s", r.time);
  a.flag("liquefied", r.liquefaction.liquefied);
  a("cycles_to_liquefaction", r.liquefaction.cycles_to_liquefaction);
  a("max_pore_pressure_ratio", r.liquefaction.max_pore_pressure_ratio);
  a("max_double_amplitude_strain", r.liquefaction.max_double_amplitude_strain);
  a("specimen_height_m", r.specimen_height);
  if (r.side_wall_load_fraction) a("side_wall_load_fraction", *r.side_wall_load_fraction);
  if (r.loaded_area_ratio) a("loaded_area_ratio", *r.loaded_area_ratio);
  if (r.membrane_lateral_force_ratio) a("membrane_lateral_force_ratio", *r.membrane_lateral_force_ratio);
  a.count("plate_elements", static_cast<std::int64_t>(r.plate_elements));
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
