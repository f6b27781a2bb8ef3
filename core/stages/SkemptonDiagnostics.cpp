#include "core/stages/SkemptonDiagnostics.hpp"

#include "core/stages/ElementTyping.hpp"
#include "core/water/SkeletonBulkModulus.hpp"
#include "core/water/SkemptonB.hpp"

namespace liqdem {

void record_skempton_B(StageRun& run, const std::string& stage_name) {
  const Simulation& sim = run.sim;
  const Domain& d = sim.domain();
  const double base_z = d.lo.z();
  const double volume = d.size().x() * d.size().y() * bed_height(sim.particles(), base_z);
  const double K = skeleton_bulk_modulus(sim.particles(), sim.neighbours(), sim.contact_law(), d.length_x(), volume);
  const double n = bed_porosity(sim, base_z);
  const double Ew = run.water->grid().parameters().bulk_modulus;
  run.diagnostics[stage_name + "/skempton_B"] = skempton_B(n, K, Ew);
  run.diagnostics[stage_name + "/skeleton_bulk_modulus_pa"] = K;
  run.diagnostics[stage_name + "/water_bulk_modulus_pa"] = Ew;
  run.diagnostics[stage_name + "/bed_porosity"] = n;
}

}  // namespace liqdem
