#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <variant>

#include "core/scene/CaseParsing.hpp"

namespace liqdem::case_parsing {

using namespace case_json;
using case_vocabulary::ControlMode;
using case_vocabulary::kCellSeries;
using case_vocabulary::kControlModes;
using case_vocabulary::kDrainages;
using case_vocabulary::kSides;
using case_vocabulary::kSeries;
using case_vocabulary::kStageTypes;

namespace {

// What a stage's parts need to know about the scene and the stage itself.
struct StageContext {
  const SceneSpec& scene;
  const SceneFacts& facts;
  std::string path;
  StageType type;
  CaseErrors& errors;
  bool has_water() const { return scene.water.has_value(); }
  // Checks about water are skipped when the water block itself was invalid.
  bool water_known() const { return facts.water_declared == scene.water.has_value(); }
};

bool torsion_only(Series s) {
  switch (s) {
    case Series::PlatePosition:
    case Series::ShearDisplacement:
    case Series::ShearStrain:
    case Series::ShearStress:
    case Series::PorePressureRatio:
    case Series::EffectiveNormalStress:
      return true;
    default:
      return false;
  }
}

bool valid_stage_name(const std::string& n) {
  return !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

StageWater parse_stage_water(const json& v, const std::string& path, const StageContext& ctx) {
  ObjectReader r(v, path, "stage_water", ctx.errors);
  StageWater w;
  w.unit_weight = r.number("unit_weight", positive("N/m^3"), Need::Optional, "");
  w.bulk_modulus = r.number("bulk_modulus", positive("Pa"), Need::Optional, "");
  w.permeability = r.number("permeability", positive("m/s"), Need::Optional, "");
  if (w.permeability && ctx.scene.water) {
    const double k_max = ctx.scene.water->permeability_law.max_permeability;
    if (*w.permeability > k_max)  // false for NaN: the default cap scales with k
      r.error("permeability", "expected at most /scene/water/permeability_law/max_permeability " +
                                  format_number(k_max) + " m/s, got " + format_number(*w.permeability));
  }
  w.coupling_interval = parse_coupling_interval(r);
  if (const json* f = r.take("drained_faces"))
    w.drained_faces =
        parse_faces(*f, r.path_of("drained_faces"), ctx.scene.domain.box.periodic_x, ctx.errors);
  if (r.is_object() && !ctx.facts.water_declared)
    r.error_here("the scene has no water: add /scene/water or remove this block");
  return w;
}

EndCondition parse_end(const json& v, const std::string& path, const StageContext& ctx) {
  ObjectReader r(v, path, "end_condition", ctx.errors);
  EndCondition end;
  end.time = r.number("time", positive("s"), Need::Required, "the longest time the stage runs")
                 .value_or(0.0);
  if (const json* s = r.take("settling")) {
    ObjectReader sr(*s, r.path_of("settling"), "settling", ctx.errors);
    SettlingCriterion c;
    c.kinetic_energy_ratio =
        sr.number("kinetic_energy_ratio", positive(), Need::Optional, "").value_or(c.kinetic_energy_ratio);
    c.check_interval =
        sr.number("check_interval", positive("s"), Need::Optional, "").value_or(c.check_interval);
    c.min_time = sr.number("min_time", non_negative("s"), Need::Optional, "").value_or(c.min_time);
    if (ctx.type != StageType::Packing && ctx.type != StageType::Hold)
      r.error("settling", "a settling criterion ends only packing and hold stages");
    else if (ctx.scene.gravity.norm() == 0)
      r.error("settling",
              "the settling criterion compares kinetic energy with weight, and "
              "/scene/gravity is zero");
    else if (sr.is_object())
      end.settling = c;
  }
  return end;
}

PorosityRange parse_porosity_range(const json& v, const std::string& path, CaseErrors& errors) {
  ObjectReader r(v, path, "porosity_range", errors);
  const Range porosity = interval(0.0, false, 1.0, false);
  PorosityRange p;
  const auto lo = r.number("min", porosity, Need::Required, "lowest acceptable packed porosity");
  const auto hi = r.number("max", porosity, Need::Required, "highest acceptable packed porosity");
  if (lo && hi && *lo >= *hi)
    r.error("max", "expected max > min (" + format_number(*lo) + "), got " + format_number(*hi));
  p.min = lo.value_or(0.0);
  p.max = hi.value_or(1.0);
  return p;
}

PackingLoading parse_packing(ObjectReader& r) {
  PackingLoading p;
  p.friction = r.number("friction", non_negative(), Need::Optional, "");
  if (const json* e = r.take("expected_porosity"))
    p.expected_porosity = parse_porosity_range(*e, r.path_of("expected_porosity"), r.errors());
  return p;
}

CyclicControl parse_control(const json& v, const std::string& path, CaseErrors& errors) {
  ObjectReader r(v, path, "cyclic_control", errors);
  CyclicControl c;
  const auto mode = r.enumeration<ControlMode>("mode", kControlModes, Need::Required,
                                               "the control mode, \"strain\" or \"stress\"");
  const auto amplitude = r.number("amplitude", interval(0.0, false, 1.0, true), Need::Optional, "");
  const auto csr =
      r.number("cyclic_stress_ratio", interval(0.0, false, 1.0, false), Need::Optional, "");
  c.frequency =
      r.number("frequency", positive("Hz"), Need::Required, "loading frequency").value_or(0.0);
  c.cycles = static_cast<int>(
      r.integer("cycles", 1, 100000, Need::Required, "number of loading cycles").value_or(0));
  if (mode == ControlMode::Strain) {
    if (r.has("cyclic_stress_ratio"))
      r.error("cyclic_stress_ratio", "not used in strain control (use amplitude)");
    if (!r.has("amplitude"))
      r.error("amplitude",
              "required: single-amplitude shear strain in strain control, a number "
              "in (0, 1]");
    c.mode = StrainControl{amplitude.value_or(0.0)};
  } else if (mode == ControlMode::Stress) {
    if (r.has("amplitude"))
      r.error("amplitude", "not used in stress control (use cyclic_stress_ratio)");
    if (!r.has("cyclic_stress_ratio"))
      r.error("cyclic_stress_ratio",
              "required: shear stress amplitude / vertical_stress in "
              "stress control, a number in (0, 1)");
    c.mode = StressControl{csr.value_or(0.0)};
  }
  return c;
}

LiquefactionCriteria parse_liquefaction(const json& v, const std::string& path,
                                        CaseErrors& errors) {
  ObjectReader r(v, path, "liquefaction", errors);
  LiquefactionCriteria l;
  l.pore_pressure_ratio =
      r.number("pore_pressure_ratio", interval(0.0, false, 1.0, true), Need::Optional, "")
          .value_or(l.pore_pressure_ratio);
  l.double_amplitude_strain =
      r.number("double_amplitude_strain", positive(), Need::Optional, "").value_or(l.double_amplitude_strain);
  l.stop = r.boolean("stop", Need::Optional, "").value_or(l.stop);
  return l;
}

TorsionShearLoading parse_torsion(ObjectReader& r, const StageContext& ctx) {
  TorsionShearLoading t;
  t.vertical_stress = r.number("vertical_stress", positive("Pa"), Need::Required,
                               "vertical stress carried by the loading plate")
                          .value_or(0.0);
  const bool confining = r.has("confining_pressure");
  t.confining_pressure = r.number("confining_pressure", non_negative("Pa"), Need::Optional, "").value_or(0.0);
  t.plate_level =
      r.number("plate_level", interval(0.0, false, 1.0, false), Need::Optional, "").value_or(t.plate_level);
  t.touch_tolerance = r.number("touch_tolerance", non_negative(), Need::Optional, "").value_or(t.touch_tolerance);
  t.consolidation_time =
      r.number("consolidation_time", non_negative("s"), Need::Optional, "").value_or(t.consolidation_time);
  t.consolidation_strain_rate = r.number("consolidation_strain_rate", positive("1/s"), Need::Optional, "");
  t.consolidation_creep_strain = r.number("consolidation_creep_strain", positive(), Need::Optional, "");
  if (const json* c = r.take("control", Need::Required, "the cyclic loading (an object)"))
    t.control = parse_control(*c, r.path_of("control"), ctx.errors);
  const auto drainage = r.enumeration<Drainage>("drainage", kDrainages, Need::Required,
                                                "\"undrained\" or \"constant_volume\"");
  if (drainage) t.drainage = *drainage;
  const auto sides = r.enumeration<Sides>("sides", kSides, Need::Optional, "");
  t.sides = sides.value_or(t.drainage == Drainage::ConstantVolume ? Sides::Walls : Sides::Membrane);
  t.wall_friction = r.number("wall_friction", non_negative(), Need::Optional, "");
  t.undrained_load_step = r.number("undrained_load_step", positive("Pa"), Need::Optional, "");
  if (const json* l = r.take("liquefaction"))
    t.liquefaction = parse_liquefaction(*l, r.path_of("liquefaction"), ctx.errors);

  const Domain& box = ctx.scene.domain.box;
  if (ctx.facts.domain_valid && !box.periodic_x)
    ctx.errors.add("/scene/domain/periodic_x", "torsion_shear stage " + ctx.path +
                                                   " needs periodic_x: true (the strip is "
                                                   "periodic along the shear direction x)");
  if (ctx.facts.walls_valid) {
    for (DomainFace f : {DomainFace::ZLow, DomainFace::YLow, DomainFace::YHigh}) {
      const auto& w = ctx.scene.walls;
      if (std::none_of(w.begin(), w.end(), [&](const WallSpec& s) { return s.face == f; }))
        ctx.errors.add("/scene/walls", "torsion_shear stage " + ctx.path + " needs the wall \"" +
                                           std::string(face_name(f)) +
                                           "\" (base elements touch the base; the y walls mark "
                                           "the sides, held by them or by Pc)");
    }
  }
  if (t.consolidation_creep_strain && !(t.consolidation_time > 0))
    r.error("consolidation_creep_strain",
            "the creep criterion needs a consolidation_time > 0 s, the longest the consolidation may take");
  if (t.consolidation_strain_rate && !(t.consolidation_time > 0))
    r.error("consolidation_strain_rate",
            "the settling criterion needs a consolidation_time > 0 s, the longest the consolidation may take");
  if (t.undrained_load_step && (drainage != Drainage::Undrained || t.sides != Sides::Membrane))
    r.error("undrained_load_step",
            "the B check raises sigma_v and Pc together on the sealed specimen: it needs \"undrained\" drainage "
            "and \"membrane\" sides");
  if (drainage == Drainage::ConstantVolume && t.sides == Sides::Membrane)
    r.error("sides", "constant_volume keeps the rigid y walls: use \"walls\", or \"undrained\" drainage");
  if (drainage == Drainage::Undrained && t.sides == Sides::Membrane && !confining)
    r.error("confining_pressure",
            "undrained shear loads the sides with the confining pressure Pc: give it in Pa");
  if (drainage == Drainage::Undrained && t.sides == Sides::Walls && confining)
    r.error("confining_pressure",
            "with sides \"walls\" the rigid y walls carry the lateral stress: remove confining_pressure, or use "
            "\"membrane\" sides");
  if (drainage == Drainage::ConstantVolume && confining)
    r.error("confining_pressure",
            "constant_volume keeps the rigid y walls (the specimen keeps its width): remove "
            "confining_pressure, or use \"undrained\"");
  if (drainage && ctx.water_known()) {
    if (*drainage == Drainage::Undrained && !ctx.has_water())
      r.error("drainage",
              "undrained shear needs pore water: add /scene/water, or use "
              "\"constant_volume\" for a dry specimen");
    if (*drainage == Drainage::ConstantVolume && ctx.has_water())
      r.error("drainage",
              "constant_volume shears a dry specimen at fixed plate height: remove "
              "/scene/water, or use \"undrained\"");
  }
  return t;
}

BoilingLoading parse_boiling(ObjectReader& r, const StageContext& ctx, double stage_time) {
  BoilingLoading b;
  if (const json* s = r.take("source", Need::Required, "the water source (an object)")) {
    if (auto src = parse_cell_source(*s, r.path_of("source"), ctx.scene.domain.cells,
                                     ctx.facts.domain_valid, stage_time, ctx.errors)) {
      b.source = *src;
      if (b.source.start_time >= stage_time)
        ctx.errors.add(
            r.path_of("source") + "/start_time",
            "the source starts at or after the stage ends (" + format_number(stage_time) + " s)");
    }
  }
  if (ctx.water_known() && !ctx.has_water())
    ctx.errors.add(ctx.path + "/type", "a boiling stage injects pore water: add /scene/water");
  return b;
}

std::vector<double> parse_snapshot_times(const json& v, const std::string& path, double duration,
                                         CaseErrors& errors) {
  std::vector<double> times;
  if (!expect_array(v, path, errors)) return times;
  if (v.empty()) errors.add(path, "expected at least one time");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = child_pointer(path, i);
    const auto t = read_number(v[i], p, interval(0.0, true, duration, true, "s"), errors);
    if (!t) continue;
    if (!times.empty() && *t <= times.back())
      errors.add(p, "snapshot times must increase, got " + format_number(*t) + " s after " +
                        format_number(times.back()) + " s");
    else
      times.push_back(*t);
  }
  return times;
}

SnapshotSpec parse_snapshots(const json& v, const std::string& path, const StageContext& ctx,
                             double duration) {
  ObjectReader r(v, path, "snapshots", ctx.errors);
  SnapshotSpec s;
  if (const json* t = r.take("times"))
    s.times = parse_snapshot_times(*t, r.path_of("times"), duration, ctx.errors);
  s.interval = r.number("interval", positive("s"), Need::Optional, "");
  if (const json* c = r.take("cells"))
    s.cells = parse_cells(*c, r.path_of("cells"), ctx.scene.domain.cells, ctx.facts.domain_valid,
                          ctx.errors);
  if (r.is_object() && r.has("times") == r.has("interval"))
    r.error_here("give exactly one of times (s from the stage start) or interval (s)");
  return s;
}

RecordSpec parse_records(const json& v, const std::string& path, const StageContext& ctx,
                         double duration) {
  ObjectReader r(v, path, "records", ctx.errors);
  RecordSpec rec;
  rec.interval = r.number("interval", positive("s"), Need::Optional, "").value_or(rec.interval);
  if (const json* s = r.take("series"); s && expect_array(*s, r.path_of("series"), ctx.errors)) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      const std::string p = child_pointer(r.path_of("series"), i);
      const auto name = read_enum<Series>((*s)[i], p, kSeries, ctx.errors);
      if (!name) continue;
      if (torsion_only(*name) && ctx.type != StageType::TorsionShear)
        ctx.errors.add(p, "\"" + std::string(series_name(*name)) +
                              "\" is recorded only in torsion_shear stages");
      else if (std::find(rec.series.begin(), rec.series.end(), *name) != rec.series.end())
        ctx.errors.add(p, "series listed twice");
      else
        rec.series.push_back(*name);
    }
  }
  if (const json* s = r.take("cell_series");
      s && expect_array(*s, r.path_of("cell_series"), ctx.errors)) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      const std::string p = child_pointer(r.path_of("cell_series"), i);
      const auto name = read_enum<CellSeries>((*s)[i], p, kCellSeries, ctx.errors);
      if (!name) continue;
      if (*name == CellSeries::ExcessPorePressure && ctx.water_known() && !ctx.has_water())
        ctx.errors.add(p, "excess_pore_pressure needs pore water: add /scene/water");
      else if (std::find(rec.cell_series.begin(), rec.cell_series.end(), *name) !=
               rec.cell_series.end())
        ctx.errors.add(p, "cell series listed twice");
      else
        rec.cell_series.push_back(*name);
    }
  }
  if (const json* c = r.take("cells"))
    rec.cells = parse_cells(*c, r.path_of("cells"), ctx.scene.domain.cells, ctx.facts.domain_valid,
                            ctx.errors);
  else if (ctx.scene.water)
    rec.cells = ctx.scene.water->record_cells;
  if (r.is_object()) {
    if (r.has("cells") && !r.has("cell_series"))
      r.error("cells", "cells listed but no cell_series to record in them");
    if (!rec.cell_series.empty() && rec.cells.empty() && !r.has("cells") &&
        ctx.facts.domain_valid && ctx.water_known())
      r.error("cells",
              "required: the cells [[ix, iy, iz], ...] to record cell_series in (or "
              "/scene/water/record_cells)");
  }
  if (const json* s = r.take("snapshots"))
    rec.snapshots = parse_snapshots(*s, r.path_of("snapshots"), ctx, duration);
  return rec;
}

// The stage's duration, or infinity while it is unknown because its own fields were invalid
// (so time checks against it add no second error).
double known_time(const StageSpec& stage) {
  return stage.end.time > 0 ? stage.end.time : std::numeric_limits<double>::infinity();
}

void read_end(ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  if (const json* e = r.take("end", Need::Required, "the end condition (an object with time)"))
    stage.end = parse_end(*e, r.path_of("end"), ctx);
}

// The loading of each stage type, and its end (which torsion_shear derives from its cycles). A
// loading of StageLoading without an overload here does not compile.
void read_loading(PackingLoading& loading, ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  read_end(r, ctx, stage);
  loading = parse_packing(r);
}
void read_loading(TorsionShearLoading& loading, ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  loading = parse_torsion(r, ctx);
  // The B check's holds, rise and fall take five loading periods before the cycles (UndrainedLoadStep).
  if (loading.control.frequency > 0)
    stage.end.time = loading.consolidation_time +
                     (loading.control.cycles + (loading.undrained_load_step ? 5 : 0)) / loading.control.frequency;
}
void read_loading(BoilingLoading& loading, ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  read_end(r, ctx, stage);
  loading = parse_boiling(r, ctx, known_time(stage));
}
void read_loading(HoldLoading&, ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  read_end(r, ctx, stage);
}

// Every stage type has exactly one loading: a name in kStageTypes without a loading, or a
// loading without a name, does not compile.
static_assert(std::variant_size_v<StageLoading> == std::size(kStageTypes),
              "each entry of kStageTypes needs its own alternative in StageLoading");

// The loading whose type_of is `type`, read from the stage object. Walks StageLoading's
// alternatives, so no stage type can fall through to another's loading; a type no alternative
// claims is an explicit error, not a hold.
template <std::size_t I = 0>
StageLoading read_loading_of_type(StageType type, ObjectReader& r, const StageContext& ctx, StageSpec& stage) {
  if constexpr (I == std::variant_size_v<StageLoading>) {
    throw std::logic_error("stage type \"" + std::string(stage_type_name(type)) +
                           "\" has no loading in StageLoading (core/scene/CaseDescription.hpp)");
  } else {
    using Loading = std::variant_alternative_t<I, StageLoading>;
    if (type_of(Loading{}) != type) return read_loading_of_type<I + 1>(type, r, ctx, stage);
    Loading loading;
    read_loading(loading, r, ctx, stage);
    return loading;
  }
}

std::optional<StageSpec> parse_stage(const json& v, const std::string& path, std::size_t index,
                                     const SceneSpec& scene, const SceneFacts& facts,
                                     bool starts_from_result, CaseErrors& errors) {
  if (!v.is_object()) {
    errors.add(path, std::string("expected a stage object, got ") + v.type_name());
    return std::nullopt;
  }
  const auto type_it = v.find("type");
  if (type_it == v.end()) {
    errors.add(path + "/type", "required: the stage type, one of " +
                                   quoted_list(case_vocabulary::names_of<StageType>(kStageTypes)));
    return std::nullopt;
  }
  const auto type = read_enum<StageType>(*type_it, path + "/type", kStageTypes, errors);
  if (!type) return std::nullopt;

  const std::string kind = "stage_" + std::string(stage_type_name(*type));
  ObjectReader r(v, path, kind, errors);
  r.take("type");
  StageContext ctx{scene, facts, path, *type, errors};
  StageSpec stage;
  if (const auto name = r.string("name", Need::Required, "the stage name (letters, digits, _ -)")) {
    if (valid_stage_name(*name))
      stage.name = *name;
    else
      r.error("name", "expected 1 to 64 letters, digits, '_' or '-', got \"" + *name + "\"");
  }
  if ((*type == StageType::TorsionShear || *type == StageType::Boiling) && index == 0 &&
      !starts_from_result)
    r.error("type", std::string(stage_type_name(*type)) +
                        " needs a packed specimen: put a packing stage before it or give "
                        "/start_from");

  stage.loading = read_loading_of_type(*type, r, ctx, stage);
  if (const json* w = r.take("water")) stage.water = parse_stage_water(*w, r.path_of("water"), ctx);
  if (*type == StageType::TorsionShear && stage.water.coupling_interval.value_or(1) != 1)
    r.error("water", "coupling_interval: a torsion_shear stage updates the water every step (its cap and "
                     "membrane forces read the pressures each step); give 1 or leave it out");

  if (const auto* t = std::get_if<TorsionShearLoading>(&stage.loading);
      t && t->drainage == Drainage::Undrained && scene.water) {
    const auto& faces =
        stage.water.drained_faces ? *stage.water.drained_faces : scene.water->drained_faces;
    if (!faces.empty())
      r.error("drainage", "undrained shear needs every face impermeable, but the stage drains \"" +
                              std::string(face_name(faces.front())) + "\" (set " + path +
                              "/water/drained_faces to [])");
  }
  if (const json* rec = r.take("records"))
    stage.records = parse_records(*rec, r.path_of("records"), ctx, known_time(stage));
  return stage;
}

}  // namespace

std::vector<StageSpec> parse_stages(const json& v, const std::string& path, const SceneSpec& scene,
                                    const SceneFacts& facts, bool starts_from_result,
                                    CaseErrors& errors) {
  std::vector<StageSpec> stages;
  if (!expect_array(v, path, errors)) return stages;
  if (v.empty()) errors.add(path, "expected at least one stage");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = child_pointer(path, i);
    auto stage = parse_stage(v[i], p, i, scene, facts, starts_from_result, errors);
    if (!stage) continue;
    const bool duplicate = !stage->name.empty() &&
                           std::any_of(stages.begin(), stages.end(),
                                       [&](const StageSpec& s) { return s.name == stage->name; });
    if (duplicate) errors.add(p + "/name", "stage name \"" + stage->name + "\" is used twice");
    stages.push_back(std::move(*stage));
  }
  return stages;
}

}  // namespace liqdem::case_parsing
