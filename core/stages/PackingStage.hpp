#pragma once
#include "core/stages/StageRun.hpp"

namespace liqdem {

// Paper stage 1: the elements fall under gravity into the water-filled domain until the bed has
// settled (kinetic-energy criterion) or the stage time is up. A packing friction other than the
// material's controls the density (high friction: loose, zero friction: dense).
void run_packing_stage(StageRun& run, const StageSpec& stage, const PackingLoading& loading);

// A stage that only lets time pass (with the scene's loading and records).
void run_hold_stage(StageRun& run, const StageSpec& stage);

}  // namespace liqdem
