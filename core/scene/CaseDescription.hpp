#pragma once
// The typed form of a JSON case (docs/case-format.md, schema/case.schema.json). parse_case checks
// every field and every cross-field rule and returns this, so the runner never reads raw JSON
// and never meets a value the format does not allow.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/contact/ContactLaw.hpp"
#include "core/geometry/Domain.hpp"
#include "core/geometry/LatticePacking.hpp"
#include "core/geometry/LogNormalRadii.hpp"
#include "core/geometry/Vec3.hpp"
#include "core/integration/StableTimeStep.hpp"
#include "core/scene/CaseValidation.hpp"
#include "core/water/PoreWaterGrid.hpp"  // DomainFace (JSON: x_lo ... base, top), WaterUpdate

namespace liqdem {

// Cell index [ix, iy, iz], 0-based along x, y, z (z up). The paper's 1-based cell (j, k, l) is
// [j - 1, k - 1, l - 1]; its injection cell (4, 4, 2) is [3, 3, 1].
using CellIndex = std::array<int, 3>;

struct CellGridSpec {
  double cell_size = 0.0;       // m, edge of a cubic cell
  std::array<int, 3> counts{};  // cells along x, y, z
  bool contains(const CellIndex& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= counts[a]) return false;
    return true;
  }
};

struct DomainSpec {
  Domain box;                         // lo = 0, hi = size
  std::optional<CellGridSpec> cells;  // absent: the case needs no cell grid (dry, no cell records)
};

// Elements on the corners of a 3-D lattice (the paper's initial grid).
struct ParticleGeneration {
  LatticePacking lattice;
  LogNormalRadii radius;
  std::uint64_t seed = 1;
};

struct ParticleSpec {
  double density = 0.0;                          // kg/m^3, grain density
  std::optional<ParticleGeneration> generation;  // absent when the case starts from a result
};

enum class SeepageForce { Consistent, Paper };

struct InflowRate {
  double value = 0.0;  // m^3/s of water into the cell
};
struct PrescribedPressure {
  double value = 0.0;  // Pa, excess pore pressure held in the cell
};

struct CellSource {
  CellIndex cell{};
  std::variant<InflowRate, PrescribedPressure> drive;
  double start_time = 0.0;                                    // s
  double end_time = std::numeric_limits<double>::infinity();  // s
};

struct WaterSpec {
  double unit_weight = 9810.0;  // N/m^3, gamma_w
  double bulk_modulus = 2.2e9;  // Pa, Ew
  double permeability = 0.0;    // m/s, Darcy's k (required); k_ref of a porosity law
  CellPermeability permeability_law;  // constant unless the case asks for Kozeny-Carman
  WaterUpdate update = WaterUpdate::Implicit;
  SeepageForce seepage_force = SeepageForce::Consistent;
  std::vector<DomainFace> drained_faces;  // P = 0 there; every other face is impermeable
  int coupling_interval = 0;              // DEM steps per water update; 0: "auto" (CouplingInterval.hpp)
  std::vector<CellSource> sources;        // times from the start of the case's first stage
  std::vector<CellIndex> record_cells;    // cells of a stage's cell_series unless it lists its own
};

struct WallSpec {
  std::string name;                // the face name, or "wall_<index>" for a general plane
  std::optional<DomainFace> face;  // set for a named domain face
  Vec3 point = Vec3::Zero();       // m
  Vec3 normal = Vec3::UnitZ();     // unit, pointing into the domain
};

struct TimeStepSpec {
  std::optional<double> value;  // s; refused by the run when above the stable limit
  double safety_factor = kDefaultTimeStepSafety;  // used when value is absent: dt = safety_factor x stable limit
};

struct SceneSpec {
  DomainSpec domain;
  ParticleSpec particles;
  ContactParameters contact;  // stiffness, damping ratio (restitution converted), friction
  std::optional<double> neighbour_skin;  // m; absent: the engine's 0.2 x mean diameter
  std::optional<WaterSpec> water;        // absent: a dry case, no water grid is built
  std::vector<WallSpec> walls;
  Vec3 gravity{0.0, 0.0, -9.81};  // m/s^2
  TimeStepSpec time_step;
  int threads = 0;  // 0: OpenMP's default; RunOptions::threads overrides
};

enum class StageType { Packing, TorsionShear, Boiling, Hold };

// Settled: kinetic energy / sum(m |g| 2 r) below kinetic_energy_ratio at two consecutive checks
// check_interval apart, both after min_time.
struct SettlingCriterion {
  double kinetic_energy_ratio = 1e-5;
  double check_interval = 0.01;  // s
  double min_time = 0.0;         // s
};

struct EndCondition {
  double time = 0.0;  // s, longest the stage runs (torsion: its loading)
  std::optional<SettlingCriterion> settling;
};

// A stage's replacements for the scene's water parameters; absent fields keep the scene's.
struct StageWater {
  std::optional<double> unit_weight;
  std::optional<double> bulk_modulus;
  std::optional<double> permeability;
  std::optional<std::vector<DomainFace>> drained_faces;
  std::optional<int> coupling_interval;
};

enum class Series {
  KineticEnergy,          // J
  BedHeight,              // m, highest top (z + r) of a particle touching a particle or wall
  Porosity,               // -, particle volume over the bed volume, subtracted from 1
  PlatePosition,          // m, x and z of the loading plate's centroid (Fig. 5a)
  ShearDisplacement,      // m, imposed plate displacement along x (Fig. 5b)
  ShearStrain,            // -, plate displacement / plate height above the base
  ShearStress,            // Pa, x force on the plate / plate area (Fig. 5d, e)
  PorePressureRatio,      // -, ru (Fig. 5c)
  EffectiveNormalStress,  // Pa (Fig. 5f)
};
enum class CellSeries {
  ExcessPorePressure,  // Pa (Fig. 3a, 7a)
  VoidRatio,           // - (Fig. 3b, 7b)
};

struct SnapshotSpec {
  std::vector<double> times;       // s from the stage start, increasing; or
  std::optional<double> interval;  // s between snapshots
  std::vector<CellIndex> cells;    // empty: every particle; else those whose centres lie in these
                                   // cells at the stage start (Fig. 7c)
};

struct RecordSpec {
  double interval = 1e-3;  // s between samples of series and cell series
  std::vector<Series> series;
  std::vector<CellSeries> cell_series;
  std::vector<CellIndex> cells;  // resolved: the stage's own or the water's record_cells
  std::optional<SnapshotSpec> snapshots;
};

struct PorosityRange {
  double min = 0.0;
  double max = 1.0;
};

struct PackingLoading {
  std::optional<double> friction;                  // particle friction while packing
  std::optional<PorosityRange> expected_porosity;  // the run fails when the packed bed is outside
};

struct StrainControl {
  double amplitude = 0.0;  // single-amplitude shear strain
};
struct StressControl {
  double cyclic_stress_ratio = 0.0;  // shear stress amplitude / vertical_stress
};

struct CyclicControl {
  std::variant<StrainControl, StressControl> mode;
  double frequency = 0.0;  // Hz
  int cycles = 0;
};

enum class Drainage { Undrained, ConstantVolume };

// What holds the specimen's y sides in torsion shear.
enum class Sides {
  Membrane,  // the paper's: Pc on the side elements; in water a membrane surface carrying Pc - u; the y walls only as stops
  Walls,     // the rigid y walls: the cells then see every volume change (x periodic, base, cap)
};

struct LiquefactionCriteria {
  double pore_pressure_ratio = 0.95;      // ru at or above this
  double double_amplitude_strain = 0.05;  // or peak-to-peak shear strain in one cycle at or above
  bool stop = false;                      // end the stage at liquefaction
};

struct TorsionShearLoading {
  double vertical_stress = 0.0;     // Pa, carried by the loading plate (type 2)
  double confining_pressure = 0.0;  // Pa, Pc; Fc = Pc pi r^2 on types 3 and 4
  double plate_level = 0.85;        // plate: centres above plate_level x packed height
  double touch_tolerance = 0.1;     // touching a wall: gap <= touch_tolerance x radius
  double consolidation_time = 0.0;  // s under the stresses before the cycles start, at most
  // 1/s: the cycles start earlier, once the loads are up and the plate settles slower than this.
  std::optional<double> consolidation_strain_rate;
  // The cycles start only once the plate's vertical strain over the last loading period is below this.
  std::optional<double> consolidation_creep_strain;
  CyclicControl control;
  Drainage drainage = Drainage::Undrained;
  Sides sides = Sides::Membrane;    // constant volume: always walls
  // Coulomb coefficient of the rigid y walls while the stage runs; absent: material.wall_friction.
  std::optional<double> wall_friction;
  // Pa: the B check. Once sealed, sigma_v and Pc rise together by this over one loading period and
  // are held for one more before the cycles start; the result reports du / dsigma.
  std::optional<double> undrained_load_step;
  LiquefactionCriteria liquefaction;
};

struct BoilingLoading {
  CellSource source;  // times from the stage start
};

struct HoldLoading {};

using StageLoading = std::variant<PackingLoading, TorsionShearLoading, BoilingLoading, HoldLoading>;

// The stage type of each loading; a loading without one does not compile.
StageType type_of(const PackingLoading&);
StageType type_of(const TorsionShearLoading&);
StageType type_of(const BoilingLoading&);
StageType type_of(const HoldLoading&);

struct StageSpec {
  std::string name;
  StageLoading loading;
  StageWater water;
  EndCondition end;
  RecordSpec records;
  StageType type() const;
};

struct ResultFileStart {
  std::string path;  // HDF5 result whose final state seeds the case
};
struct JobStart {
  std::string job_id;  // the daemon resolves it to that job's result file
};
using StartFrom = std::variant<ResultFileStart, JobStart>;

// One of `liqdem verify`'s analytical cases (core/scene/VerificationCatalogue.hpp) at one
// point of its sweep, run in place of a scene and its stages.
struct VerificationSceneSpec {
  std::string case_name;
  double resolution = 0.0;  // one of the case's sweep values; default its finest
};

struct CaseDescription {
  int format_version = 1;
  std::string name;
  std::string description;
  std::optional<VerificationSceneSpec> verification;  // set: scene, start_from and stages are empty
  SceneSpec scene;
  std::optional<StartFrom> start_from;
  std::vector<StageSpec> stages;
};

// Every error found in a case, each with its JSON pointer and what was expected there.
class CaseInvalid : public std::invalid_argument {
 public:
  explicit CaseInvalid(std::vector<CaseError> errors);
  const std::vector<CaseError>& errors() const { return errors_; }

 private:
  std::vector<CaseError> errors_;
};

// Parses case text. Throws CaseInvalid for invalid JSON (the message gives line and column) and
// for a key repeated within one object (plain JSON parsers keep only the last, silently).
nlohmann::json read_case_text(std::string_view text);

// Checks the whole case and returns its typed form; throws CaseInvalid with all errors.
CaseDescription parse_case(const nlohmann::json& case_json, const CaseLimits& limits = {});

// The scene's water with the stage's replacements applied; nullopt for a dry case.
std::optional<WaterSpec> stage_water(const CaseDescription& c, const StageSpec& stage);

// Names used in the JSON for the enumerations above.
std::string_view face_name(DomainFace f);
std::string_view stage_type_name(StageType t);
std::string_view series_name(Series s);
std::string_view cell_series_name(CellSeries s);

// The format's vocabulary, for the schema cross-check and for tools: each object kind (a
// "$defs" entry of schema/case.schema.json) with the keys it accepts, and each enumeration
// with its values. The parser rejects every key not listed for its object.
struct CaseObjectKind {
  std::string_view name;
  std::vector<std::string_view> keys;
};
struct CaseEnumeration {
  std::string_view name;
  std::vector<std::string_view> values;
};
const std::vector<CaseObjectKind>& case_object_kinds();
const std::vector<CaseEnumeration>& case_enumerations();

}  // namespace liqdem
