#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/integration/Simulation.hpp"
#include "core/output/ResultWriter.hpp"
#include "core/scene/CaseDescription.hpp"
#include "core/stages/RunProgressTracker.hpp"
#include "core/water/PoreWaterCoupling.hpp"

namespace liqdem {

// What every stage works on: the simulation, its pore water (null for a dry case), the result
// file and the progress of the whole case.
struct StageRun {
  Simulation& sim;
  PoreWaterCoupling* water;
  ResultWriter& out;
  RunProgressTracker& progress;
  const CaseDescription& description;
  // Water sources switched on and off by time since their origin (the case or the stage start).
  struct TimedSources {
    std::vector<CellSource> sources;
    double origin;
  };
  std::vector<TimedSources> sources;
};

// Values of one recorded series at the current state; a stage supplies those only it knows.
using SeriesProbe = std::function<std::optional<std::vector<double>>(Series)>;

// Samples a stage's records (series, cell series, snapshots) at their intervals, writing them
// under /series/<stage>/..., /cells/<stage>/... and /snapshots.
class StageRecorder {
 public:
  StageRecorder(StageRun& run, const StageSpec& stage, SeriesProbe stage_probe = {});
  void sample(double stage_time);  // records whatever is due at this stage time
  bool due(double stage_time) const { return series_due(stage_time) || snapshot_due(stage_time); }

 private:
  bool series_due(double stage_time) const;    // the series and cell series
  bool snapshot_due(double stage_time) const;
  std::vector<double> series_value(Series s) const;

  StageRun& run_;
  const StageSpec& stage_;
  SeriesProbe stage_probe_;
  std::vector<std::size_t> cell_index_;      // flat water-grid index of each recorded cell
  std::vector<std::size_t> snapshot_subset_;  // particles of a cell-selected snapshot
  double next_sample_ = 0;
  std::size_t next_snapshot_ = 0;  // into SnapshotSpec::times
  double next_snapshot_time_ = 0;  // for SnapshotSpec::interval
};

// What a stage sees of its steps: `due` says whether it must see the step that reaches a stage
// time (a check, a load change, a cycle's start), `after_step` sees it and returns true to end the
// stage early.
struct StageEvents {
  std::function<bool(double stage_time)> due;
  std::function<bool(double stage_time)> after_step;
};

// Prepares the simulation and steps it for at most `duration` of simulated time, sampling
// records, checking the run's health every 100 steps and reporting progress.
// Between the steps something must see, the simulation runs without stopping (Simulation::run).
// Returns the simulated time the stage ran.
double run_stage_steps(StageRun& run, StageRecorder& recorder, double duration, const StageEvents& stage);

// The series every stage can record.
double kinetic_energy(const ParticleArrays& p);
// Kinetic energy over the energy of lifting every grain by its diameter, KE / sum(m |g| 2 r): a
// dimensionless measure of motion that does not depend on the number or size of grains, the one
// the settling criterion (SettlingCriterion) compares with its kinetic_energy_ratio.
double settling_measure(const Simulation& sim);
double bed_porosity(const Simulation& sim, double base_z);

}  // namespace liqdem
