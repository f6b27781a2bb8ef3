#pragma once
#include "core/stages/StageRun.hpp"

namespace liqdem {

// Paper Figs. 6-7: water injected into one cell (an inflow rate or a held pressure) raises the
// excess pore pressure around it until the grains above lift: sand boiling.
void run_boiling_stage(StageRun& run, const StageSpec& stage, const BoilingLoading& loading);

}  // namespace liqdem
