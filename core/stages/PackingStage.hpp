#pragma once
#include <optional>

#include "core/stages/Stage.hpp"
#include "core/stages/StageResults.hpp"

namespace liqdem {

// Paper stage 1: the elements fall under gravity into the water-filled domain until the bed has
// settled (kinetic-energy criterion) or the stage time is up. A packing friction other than the
// material's controls the density (high friction: loose, zero friction: dense).
class PackingStage {
 public:
  PackingStage(StageRun& run, const StageSpec& spec, const PackingLoading& loading);
  SeriesProbe probe() { return {}; }
  // The settling checks, every check_interval from min_time.
  bool due(double stage_time) const { return settle_ && stage_time >= next_check_; }
  bool after_step(double stage_time);
  // Throws std::runtime_error when the packed porosity lies outside the expected range.
  PackingResult finish(double ran);

 private:
  StageRun& run_;
  const StageSpec& spec_;
  const PackingLoading& loading_;
  ContactParameters material_;  // restored at the end
  const std::optional<SettlingCriterion>& settle_;
  double next_check_ = 0;
  int quiet_checks_ = 0;
  bool settled_ = false;
};

}  // namespace liqdem
