#include "core/stages/RunLimits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <variant>

#include "core/stages/StageTable.hpp"

namespace liqdem {

namespace {

void refuse_stress(const StageSpec& stage, const TorsionShearLoading& load, const Simulation& sim) {
  const ParticleArrays& p = sim.particles();
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto mid = order.begin() + order.size() / 2;
  std::nth_element(order.begin(), mid, order.end(), [&](std::size_t a, std::size_t b) { return p.radius[a] < p.radius[b]; });
  const std::size_t i = *mid;
  const double r = p.radius[i];
  const double kn = sim.contact_law().normal_stiffness(i, i);
  const double E = sim.contact_law().parameters().young_modulus;
  const double area = sim.domain().size().x() * sim.domain().size().y();
  auto refuse = [&](const char* what, double stress, double ratio, double limit, const char* why) {
    std::ostringstream msg;
    msg << "refused before the run: stage '" << stage.name << "': the " << what << " of " << stress << " Pa would press "
        << why << " (median grain r = " << r << " m, kn = " << kn << " N/m) by " << ratio << " of its radius, beyond the limit "
        << limit << "; stiffen the grains (young_modulus above " << E * ratio / limit << " Pa) or lower the "
        << what << " below " << stress * limit / ratio << " Pa";
    throw std::invalid_argument(msg.str());
  };
  const double plate = load.vertical_stress * area / (kn * r);
  if (plate > kMaxPlateOverlapRatio)
    refuse("vertical_stress", load.vertical_stress, plate, kMaxPlateOverlapRatio,
           "the whole plate load onto the single grain the rigid plate may rest on");
  const double side = load.confining_pressure * M_PI * r * r / (kn * r);
  if (side > kMaxStaticOverlapRatio)
    refuse("confining_pressure", load.confining_pressure, side, kMaxStaticOverlapRatio, "a side element");
}

void refuse_explicit_water(const StageSpec& stage, const WaterSpec& w, Simulation& sim, const Domain& box,
                           double cell_size) {
  PoreWaterGrid probe(box, cell_size, {w.bulk_modulus, w.permeability, w.unit_weight}, WaterUpdate::Explicit);
  probe.set_permeability_law(w.permeability_law);
  for (DomainFace face : w.drained_faces) probe.set_drained(face);
  probe.set_drained(DomainFace::ZHigh);  // torsion consolidation drains the top
  probe.reset_pore_volume(sim.particles());
  double porosity = 1;
  for (std::size_t c = 0; c < probe.cells().cell_count(); ++c)
    if (probe.solid_volume(c) > 0) porosity = std::min(porosity, probe.porosity(c));
  // A given coupling interval makes one water step span that many DEM steps (a torsion stage
  // couples every step; the automatic interval keeps within the sub-steps by itself).
  const bool torsion = std::holds_alternative<TorsionShearLoading>(stage.loading);
  const int steps = torsion ? 1 : std::max(1, w.coupling_interval);
  const double dt = sim.time_step();
  const double compaction = std::max(1.0, porosity / kDensestPorosity);
  try {
    probe.explicit_substeps(steps * dt * compaction);
  } catch (const std::runtime_error& e) {
    std::ostringstream msg;
    msg << "refused before the run: stage '" << stage.name << "' (Ew = " << w.bulk_modulus << " Pa, k = " << w.permeability
        << " m/s" << (steps > 1 ? ", coupling_interval " + std::to_string(steps) + " steps" : std::string())
        << "): with the bed compacted to porosity " << kDensestPorosity << ", " << e.what();
    throw std::invalid_argument(msg.str());
  }
}

void refuse_undrained_packing(const StageSpec& stage, const WaterSpec& w, const Simulation& sim) {
  const double g = sim.gravity().norm();
  const ParticleArrays& p = sim.particles();
  if (!(g > 0) || p.size() == 0) return;  // nothing falls
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
  const double height = top - sim.domain().lo.z();
  if (!(height > 0)) return;
  const double consolidation = height * height * kDensestPorosity * w.unit_weight / (w.permeability * w.bulk_modulus);
  const double fall = std::sqrt(2 * height / g);
  const double ratio = consolidation / fall;
  if (ratio <= kMaxUndrainedPackingRatio) return;
  std::ostringstream msg;
  msg << "refused before the run: packing stage '" << stage.name << "': its water cannot drain while the grains settle: "
      << "the bed's consolidation time H^2 n gamma_w / (k Ew) = " << consolidation << " s (H = " << height
      << " m, n = " << kDensestPorosity << ", k = " << w.permeability << " m/s, Ew = " << w.bulk_modulus
      << " Pa) is " << ratio << " of the grains' fall time sqrt(2 H / g) = " << fall << " s, beyond the limit "
      << kMaxUndrainedPackingRatio << "; the grains would stay suspended, undamped, in locked water. Pack in "
      << "drained water (the stage's water: permeability above "
      << w.permeability * ratio / kMaxUndrainedPackingRatio << " m/s or bulk_modulus below "
      << w.bulk_modulus * kMaxUndrainedPackingRatio / ratio << " Pa, as the paper's packing water)";
  throw std::invalid_argument(msg.str());
}

}  // namespace

void refuse_beyond_limits(const CaseDescription& c, RunnableScene& scene) {
  Simulation& sim = *scene.sim;
  double steps = 0;
  for (const StageSpec& stage : c.stages) {
    const std::optional<WaterSpec> w = scene.water ? stage_water(c, stage) : std::nullopt;
    if (w) {
      apply_stage_water(*scene.water, *w);
      sim.model_parameters_changed();
    }
    sim.prepare();
    const double dt = sim.time_step();
    steps += stage.end.time / dt;
    if (steps > kMaxRunSteps) {
      std::ostringstream msg;
      msg << "refused before the run: up to stage '" << stage.name << "' the case needs " << steps
          << " steps, more than the " << kMaxRunSteps << " a run may take; the time step is " << dt
          << " s (stable limit " << sim.stable_time_step()
          << " s from the lightest particle and the stiffest contact): shorten the stages, narrow the radius "
             "range or soften the grains";
      throw std::invalid_argument(msg.str());
    }
    if (const auto* t = std::get_if<TorsionShearLoading>(&stage.loading)) refuse_stress(stage, *t, sim);
    if (w && std::holds_alternative<PackingLoading>(stage.loading)) refuse_undrained_packing(stage, *w, sim);
    if (w && w->update == WaterUpdate::Explicit)
      refuse_explicit_water(stage, *w, sim, c.scene.domain.box, c.scene.domain.cells->cell_size);
  }
  if (scene.water) {
    apply_stage_water(*scene.water, *c.scene.water);
    sim.model_parameters_changed();
  }
}

}  // namespace liqdem
