#pragma once
// Refusals a case gets before its first step, when it would break a limit of the method
// (docs/verification.md, "Stability"): each throws std::invalid_argument naming the limit.
#include "core/scene/CaseDescription.hpp"
#include "core/stages/SceneBuild.hpp"

namespace liqdem {

// Steps a run may take. Past this the stable step is absurdly small for the case's length
// (stiff grains, a wide radius range: dt ~ sqrt(m_min / kn_max)) and the run would take days.
inline constexpr double kMaxRunSteps = 1e7;
// Static overlap the confining pressure may give a median side element, as a fraction of its
// radius: Pc pi r^2 / (kn r). A fifth of HealthCheck's kMaxOverlapRatio, since force chains
// carry several times the mean contact force.
inline constexpr double kMaxStaticOverlapRatio = 0.1;
// The loading plate is rigid and the bed's surface rough by about a radius, so the plate can rest
// on a single grain while its load rises: sigma_v A / (kn r) of a median grain. Refused when that
// grain would be pressed by a whole radius. (Measured before the undrained-cap change to the
// torsion stage: at 1e5 Pa on the 288-element bed, E 5e7 Pa, the estimate is 0.58 and the run
// blew up at an overlap of 0.59 under the plate; the service's chained-shear test case, 0.56,
// runs since that change. The limit sits above both: it refuses only loads no bed can carry.)
inline constexpr double kMaxPlateOverlapRatio = 1.0;
// Lowest porosity a bed reaches by packing (random close packing of polydisperse spheres,
// ~0.36 for equal ones): the explicit water's limit shrinks with the pore volume.
inline constexpr double kDensestPorosity = 0.3;
// A bed forms only as fast as water leaves its pores. Refused: a packing stage whose bed's
// consolidation time H^2 n gamma_w / (k Ew) (n = kDensestPorosity, H the height of the grains'
// column) exceeds this fraction of their fall time over it, sqrt(2 H / g). In such water the
// grains stay suspended and touch nothing, so no contact damps their undrained oscillation with
// the water. Measured on the 288-element bed in Ew 2.2e8 Pa (docs/stability.md): k 1e-7 m/s,
// ratio 2.4, blew up at 0.045 s; k 1e-6, 0.24, settled 1.4 mm in 0.3 s and threw a grain out of
// the water; k 1e-4, 0.0024, ran stably. Every shipped packing is below 0.002.
inline constexpr double kMaxUndrainedPackingRatio = 0.01;

// Checks, stage by stage: the step count (duration / dt), the stresses against the contact
// stiffness, that a packing stage's water drains while its grains fall, and that the explicit water update keeps within its sub-step limit at the DEM step
// with the bed compacted to kDensestPorosity and the top face drained. Leaves the scene's water
// parameters as the case starts them.
void refuse_beyond_limits(const CaseDescription& c, RunnableScene& scene);

}  // namespace liqdem
