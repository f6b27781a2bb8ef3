#pragma once
#include "core/stages/Stage.hpp"
#include "core/stages/StageResults.hpp"

namespace liqdem {

// A stage that only lets time pass, with the scene's loading and the stage's records.
class HoldStage {
 public:
  HoldStage(StageRun&, const StageSpec&, const HoldLoading&) {}
  SeriesProbe probe() { return {}; }
  bool due(double) const { return false; }
  bool after_step(double) { return false; }
  HoldResult finish(double ran) { return {ran}; }
};

}  // namespace liqdem
