#pragma once
#include "core/stages/StageRun.hpp"

namespace liqdem {

// How undrained the stage really was, at its end: Skempton's B = 1 / (1 + n K / Ew) for the
// stage's water modulus Ew, the bed porosity n and the skeleton bulk modulus K measured from the
// contact network (skeleton_bulk_modulus over the bed: domain x-y times the bed height). Writes
// <stage>/skempton_B, <stage>/skeleton_bulk_modulus_pa, <stage>/water_bulk_modulus_pa and
// <stage>/bed_porosity into run.diagnostics. Needs run.water.
void record_skempton_B(StageRun& run, const std::string& stage_name);

}  // namespace liqdem
