#include "core/stages/PackingStage.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/stages/ElementTyping.hpp"
#include "core/stages/SpecimenDiagnostics.hpp"

namespace liqdem {

PackingStage::PackingStage(StageRun& run, const StageSpec& spec, const PackingLoading& loading)
    : run_(run), spec_(spec), loading_(loading), material_(run.sim.contact_law().parameters()),
      settle_(spec.end.settling) {
  if (loading_.friction) {
    ContactParameters packing = material_;
    packing.friction = *loading_.friction;
    run_.sim.set_contact_parameters(packing);
  }
  next_check_ = settle_ ? std::max(settle_->min_time, settle_->check_interval) : 0;
}

bool PackingStage::after_step(double stage_time) {
  if (!due(stage_time)) return false;
  next_check_ += settle_->check_interval;
  quiet_checks_ = settling_measure(run_.sim) < settle_->kinetic_energy_ratio ? quiet_checks_ + 1 : 0;
  settled_ = quiet_checks_ >= 2;
  return settled_;
}

PackingResult PackingStage::finish(double ran) {
  Simulation& sim = run_.sim;
  if (loading_.friction) sim.set_contact_parameters(material_);
  const double base_z = sim.domain().lo.z();
  PackingResult r;
  r.time = ran;
  r.settled = settled_;
  r.bed_height = bed_height(sim.particles(), base_z);
  r.porosity = bed_porosity(sim, base_z);
  r.specimen = measure_packed_bed(sim, base_z);
  if (loading_.expected_porosity) {
    std::ostringstream msg;
    msg << "stage '" << spec_.name << "': ";
    if (!r.specimen) {
      msg << "the packed bed has no interior one largest diameter clear of its walls, base and surface, so its "
             "porosity cannot be checked against expected_porosity; pack a larger bed or remove the check";
      throw std::runtime_error(msg.str());
    }
    const double n = r.specimen->interior.porosity;
    if (n < loading_.expected_porosity->min || n > loading_.expected_porosity->max) {
      msg << "packed interior porosity " << n << " lies outside the expected [" << loading_.expected_porosity->min
          << ", " << loading_.expected_porosity->max << "]";
      throw std::runtime_error(msg.str());
    }
  }
  return r;
}

}  // namespace liqdem
