#include "core/stages/BoilingStage.hpp"

#include <stdexcept>

#include "core/stages/CaseScene.hpp"

namespace liqdem {

void run_boiling_stage(StageRun& run, const StageSpec& stage, const BoilingLoading& loading) {
  if (!run.water) throw std::invalid_argument("stage '" + stage.name + "': boiling needs pore water");
  const CellSource& source = loading.source;
  const std::size_t cell = run.water->grid().cells().index(source.cell[0], source.cell[1], source.cell[2]);
  const double void_ratio_before = run.water->grid().void_ratio(cell);
  const double injected_before = run.water->grid().balance().injected;
  run.sources.push_back({{source}, run.sim.time()});
  StageRecorder recorder(run, stage);
  const double ran = run_stage_steps(run, recorder, stage.end.time);
  // Switch the source off for whatever follows.
  apply_water_sources(*run.water, {source}, -1.0);
  run.sources.pop_back();
  run.diagnostics[stage.name + "/time_s"] = ran;
  run.diagnostics[stage.name + "/injected_volume_m3"] = run.water->grid().balance().injected - injected_before;
  run.diagnostics[stage.name + "/source_void_ratio_before"] = void_ratio_before;
  run.diagnostics[stage.name + "/source_void_ratio_after"] = run.water->grid().void_ratio(cell);
}

}  // namespace liqdem
