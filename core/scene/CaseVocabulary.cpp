#include "core/scene/CaseVocabulary.hpp"

#include <string>

#include "core/scene/VerificationCatalogue.hpp"

namespace liqdem {

using namespace case_vocabulary;

std::string_view face_name(DomainFace f) { return name_of<DomainFace>(kFaces, f); }
std::string_view stage_type_name(StageType t) { return name_of<StageType>(kStageTypes, t); }
std::string_view series_name(Series s) { return name_of<Series>(kSeries, s); }
std::string_view cell_series_name(CellSeries s) { return name_of<CellSeries>(kCellSeries, s); }

const std::vector<CaseObjectKind>& case_object_kinds() {
  static const std::vector<CaseObjectKind> kinds = {
      {"case",
       {"format_version", "name", "description", "verification", "scene", "start_from", "stages"}},
      {"verification", {"case", "resolution"}},
      {"start_from", {"result", "job"}},
      {"scene",
       {"domain", "particles", "material", "contact", "water", "walls", "gravity", "time_step",
        "threads"}},
      {"domain", {"size", "cell_size", "cell_counts", "periodic_x"}},
      {"particles", {"density", "lattice", "radius", "seed"}},
      {"lattice", {"counts", "spacing", "origin", "jitter"}},
      {"radius", {"median", "log_std", "clip"}},
      {"material",
       {"young_modulus", "poisson_ratio", "normal_stiffness", "shear_stiffness", "damping_ratio",
        "restitution", "friction", "wall_friction"}},
      {"contact", {"neighbour_skin"}},
      {"water",
       {"unit_weight", "bulk_modulus", "permeability", "permeability_law", "update", "seepage_force",
        "drained_faces", "coupling_interval", "sources", "record_cells"}},
      {"permeability_law", {"law", "reference_porosity", "max_permeability"}},
      {"cell_source", {"cell", "inflow_rate", "pressure", "start_time", "end_time"}},
      {"wall_plane", {"point", "normal"}},
      {"time_step", {"value", "safety_factor"}},
      {"stage_packing",
       {"type", "name", "water", "end", "records", "friction", "expected_porosity"}},
      {"stage_torsion_shear",
       {"type", "name", "water", "records", "vertical_stress", "confining_pressure", "plate_level",
        "touch_tolerance", "consolidation_time", "consolidation_strain_rate", "consolidation_creep_strain", "control", "drainage", "sides", "wall_friction", "undrained_load_step",
        "liquefaction"}},
      {"stage_boiling", {"type", "name", "water", "end", "records", "source"}},
      {"stage_hold", {"type", "name", "water", "end", "records"}},
      {"stage_water", {"unit_weight", "bulk_modulus", "permeability", "drained_faces", "coupling_interval"}},
      {"end_condition", {"time", "settling"}},
      {"settling", {"kinetic_energy_ratio", "check_interval", "min_time"}},
      {"records", {"interval", "series", "cell_series", "cells", "snapshots"}},
      {"snapshots", {"times", "interval", "cells"}},
      {"porosity_range", {"min", "max"}},
      {"cyclic_control", {"mode", "amplitude", "cyclic_stress_ratio", "frequency", "cycles"}},
      {"liquefaction", {"pore_pressure_ratio", "double_amplitude_strain", "stop"}},
  };
  return kinds;
}

namespace {
template <class E>
CaseEnumeration enumeration(std::string_view name, NamedValues<E> table) {
  return {name, names_of(table)};
}

// The catalogue's names; its entries live as long as the program, as the views need.
CaseEnumeration verification_case_names() {
  std::vector<std::string_view> names;
  for (const auto& c : verification_catalogue()) names.push_back(c.name);
  return {"verification_case", names};
}
}  // namespace

const std::vector<CaseEnumeration>& case_enumerations() {
  static const std::vector<CaseEnumeration> enums = {
      enumeration<DomainFace>("face", kFaces),
      enumeration<StageType>("stage_type", kStageTypes),
      enumeration<WaterUpdate>("water_update", kWaterUpdates),
      enumeration<PermeabilityLaw>("permeability_law_name", kPermeabilityLaws),
      enumeration<SeepageForce>("seepage_force", kSeepageForces),
      enumeration<Drainage>("drainage", kDrainages),
      enumeration<Sides>("sides", kSides),
      enumeration<ControlMode>("control_mode", kControlModes),
      enumeration<Series>("series", kSeries),
      enumeration<CellSeries>("cell_series", kCellSeries),
      verification_case_names(),
  };
  return enums;
}

}  // namespace liqdem
