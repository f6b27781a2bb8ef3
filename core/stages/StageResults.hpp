#pragma once
// What each stage type reports when it finishes, typed. StageDiagnostics.cpp turns them into the
// result file's /diagnostics (the one place that names those attributes); the run reads them
// directly (was any specimen liquefied?).
#include <cstddef>
#include <optional>
#include <string>
#include <variant>

#include "core/specimen/SpecimenState.hpp"

namespace liqdem {

struct PackingResult {
  double time = 0;        // s the stage ran
  bool settled = false;   // ended by the settling criterion
  double bed_height = 0;  // m, highest particle top above the base
  double porosity = 0;    // of the bed up to bed_height
  std::optional<SpecimenState> specimen;  // absent when the bed has no interior box
};

struct HoldResult {
  double time = 0;  // s
};

// The torsion specimen when its cycles start.
struct ConsolidationResult {
  std::optional<double> pore_pressure = {};  // Pa, the back pressure ru counts from (in water)
  double settlement = 0;                     // m, the plate's fall since the stage start
  double time = 0;                           // s under the loads before the cycles
  double end_strain_rate = 0;                // 1/s, the plate's settling rate at the end
  std::optional<double> end_creep_strain = {};  // the plate's strain over the last loading period
  double vertical_stress = 0;                // Pa, sigma'_v0 the cycles count ru from
  std::optional<double> grain_vertical_stress = {};  // Pa, the plate's grain load over the last window
};

struct LiquefactionResult {
  bool liquefied = false;
  double cycles_to_liquefaction = -1;  // cycles since their start; -1: not liquefied
  double max_pore_pressure_ratio = 0;
  double max_double_amplitude_strain = 0;
};

struct TorsionShearResult {
  double time = 0;  // s
  double start_kinetic_energy_ratio = 0;  // the bed's settling measure at the stage's start (at most 1e-5)
  std::optional<ConsolidationResult> consolidation;  // absent when the cycles never started
  LiquefactionResult liquefaction;
  double specimen_height = 0;  // m, base to the plate level
  std::size_t plate_elements = 0, base_elements = 0;
  double plate_weight_stress = 0;  // Pa, the plate's weight over its area
  std::optional<double> side_wall_load_fraction;       // membrane sides: of Pc the y stops took
  std::optional<double> loaded_area_ratio;             // membrane sides: sum(pi r^2) of types 3/4 over the side area
  std::optional<double> membrane_lateral_force_ratio;  // membrane sides in water: its y force over (Pc - u) A
  // Membrane sides in water: its vertical force on the plate's grains over sigma_v A (left out of sigma_v).
  std::optional<double> membrane_plate_vertical_force_ratio;
  // Membrane sides: how far in the sides moved [m], over the stage and over the cycles alone.
  struct SideTravel {
    double median_envelope = 0;            // the columns' median outer extent (ConfiningPressure)
    double mean_envelope = 0;              // the same columns' mean outer extent
    std::optional<double> membrane;        // in water: the surface's mean depth (outside volume over its area)
    std::optional<double> grain_surface;   // in water: the grains' outer surface along the tiles' lines
  };
  std::optional<SideTravel> side_travel_stage, side_travel_cycles;
  std::optional<double> membrane_unsupported_fraction;  // in water: of the membrane's tiles, those on no grain at the end
  std::optional<long> grain_surface_missed_tiles;       // in water: tiles whose line met no grain at the end
  // The B check (undrained_load_step): du / dsigma against 1 / (1 + n K / Ew).
  struct LoadStep {
    double increment = 0;               // Pa, on sigma_v and Pc
    double pore_pressure_rise = 0;      // Pa, du: the raised hold's u over the mean of the holds before and after
    double unbaselined_rise = 0;        // Pa, the raised hold's u over the hold before alone (drift included)
    double drift = 0;                   // Pa, u of the hold after the fall over the hold before the rise
    std::optional<double> interior_porosity;  // n when sealed; none on a specimen with no interior
    double skeleton_bulk_modulus = 0;   // Pa, K when sealed (SkeletonBulkModulus)
    double water_bulk_modulus = 0;      // Pa, Ew
  };
  std::optional<LoadStep> load_step;
  std::optional<SpecimenState> consolidated_specimen;  // when the cycles start
  std::optional<SpecimenState> final_specimen;         // at the stage's end, when it cycled
};

struct BoilingResult {
  double time = 0;               // s
  double injected_volume = 0;    // m^3 through the source over the stage
  double source_void_ratio_before = 0, source_void_ratio_after = 0;
  double source_peak_excess_pressure = 0;     // Pa
  double source_mean_driving_pressure = 0;    // Pa, source minus bed surface, mean over steps
  double critical_gradient = 0;               // Terzaghi's (Gs - 1)(1 - n) of the bed
  double critical_pressure = 0;               // Pa that lifts the column above the source
  double bed_surface = 0;                     // m
  std::size_t column_particles = 0;           // centred in the source's column
  double column_rise = 0;                     // m, their mean rise
};

using StageResult = std::variant<PackingResult, TorsionShearResult, BoilingResult, HoldResult>;

// The pore water after a stage of a wet case.
struct StageWaterResult {
  int coupling_interval = 0;  // DEM steps per water update at the stage's end
  double skempton_B = 0;      // of the bed, from its porosity and skeleton modulus
  double skeleton_bulk_modulus = 0;  // Pa
  double water_bulk_modulus = 0;     // Pa
  double bed_porosity = 0;
};

struct StageOutcome {
  std::string stage;  // the stage's name
  StageResult result;
  std::optional<StageWaterResult> water;  // absent for a dry case
};

}  // namespace liqdem
