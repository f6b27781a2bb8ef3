#pragma once
#include "core/stages/StageRun.hpp"

namespace liqdem {

// Paper Figs. 1, 4, 5: a strip of a hollow-cylinder torsion specimen. From the packed bed the
// elements are typed (1 base, fixed; 2 loading plate; 3/4 outermost on each y side), the y walls
// give way to Fc = Pc pi r^2 on types 3/4, the plate carries the vertical stress, the specimen
// consolidates under it, and then the plate imposes the cyclic shear: a displacement history
// (strain control) or a force history (stress control, by cyclic stress ratio).
void run_torsion_shear_stage(StageRun& run, const StageSpec& stage, const TorsionShearLoading& loading);

// Simulated length of the stage: consolidation plus the loading cycles.
double torsion_shear_duration(const TorsionShearLoading& loading);

}  // namespace liqdem
