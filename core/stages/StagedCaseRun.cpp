#include "core/stages/StagedCaseRun.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/integration/EnergyBalance.hpp"
#include "core/output/ResultReader.hpp"
#include "core/stages/SceneBuild.hpp"
#include "core/stages/RunLimits.hpp"
#include "core/stages/StageDiagnostics.hpp"
#include "core/stages/StageTable.hpp"
#include "core/stages/StageWaterEnd.hpp"

namespace liqdem {

namespace {

// One stage with the water it declares, and what the water shows at its end.
StageOutcome run_stage_with_water(StageRun& run, const StageSpec& stage) {
  if (run.water)
    if (auto w = stage_water(run.description, stage)) {
      apply_stage_water(*run.water, *w);
      run.sim.model_parameters_changed();
    }
  StageOutcome outcome{stage.name, run_stage(run, stage), std::nullopt};
  if (run.water) outcome.water = end_stage_water(run);
  return outcome;
}

}  // namespace

RunSummary run_staged_case(const CaseDescription& c, const nlohmann::json& case_json, const RunOptions& options) {
  std::optional<std::filesystem::path> start_file = options.start_from;
  if (!start_file && c.start_from) {
    if (const auto* file = std::get_if<ResultFileStart>(&*c.start_from)) start_file = file->path;
    else
      throw std::invalid_argument("/start_from/job: a job id is resolved by the daemon; run locally with "
                                  "start_from.result naming the result file");
  }
  std::optional<RestartState> start;
  if (start_file) {
    ResultReader reader(*start_file);
    if (!reader.has_final_state())
      throw std::invalid_argument("start_from: " + start_file->string() + " has no final state");
    start = reader.final_state();
  }
  const auto wall_start = std::chrono::steady_clock::now();
  RunnableScene scene = build_scene(c, start ? &*start : nullptr, options.threads);
  Simulation& sim = *scene.sim;
  refuse_beyond_limits(c, scene);
  const long long steps_before = sim.steps_done();

  // A result named into a folder that does not exist yet gets the folder (results/x.h5).
  if (options.result_file.has_parent_path()) std::filesystem::create_directories(options.result_file.parent_path());
  ResultWriter out(options.result_file);
  out.write_case(case_json.dump(2));
  double total = 0;
  for (const StageSpec& s : c.stages) total += s.end.time;
  RunProgressTracker progress(options, total);
  StageRun run{sim, scene.water, out, progress, c, {}};
  if (scene.water && !c.scene.water->sources.empty()) run.sources.push_back({c.scene.water->sources, sim.time()});

  std::map<std::string, AttributeValue> diagnostics;
  bool liquefied = false;
  std::vector<StageTiming> timings;
  for (const StageSpec& stage : c.stages) {
    progress.begin_stage(stage.name, stage.end.time);
    const auto stage_start = std::chrono::steady_clock::now();
    const long long stage_steps = sim.steps_done();
    const StageOutcome outcome = run_stage_with_water(run, stage);
    timings.push_back({stage.name, sim.steps_done() - stage_steps,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count(),
                       sim.particles().size()});
    progress.end_stage();
    out.flush();
    add_stage_diagnostics(outcome, diagnostics);
    if (const auto* torsion = std::get_if<TorsionShearResult>(&outcome.result))
      liquefied = liquefied || torsion->liquefaction.liquefied;
  }

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  RunSummary summary;
  summary.wall_seconds = wall;
  summary.steps = sim.steps_done() - steps_before;
  summary.particle_steps_per_second = wall > 0 ? summary.steps * static_cast<double>(sim.particles().size()) / wall : 0;
  summary.liquefied = liquefied;
  summary.stages = std::move(timings);
  progress.finish(sim.steps_done(), sim.particles().size());

  out.write_final_state(final_state(sim, scene.water));
  diagnostics["wall_time_s"] = wall;
  diagnostics["steps"] = static_cast<std::int64_t>(summary.steps);
  diagnostics["particles"] = static_cast<std::int64_t>(sim.particles().size());
  diagnostics["particle_steps_per_second"] = summary.particle_steps_per_second;
  diagnostics["threads"] = static_cast<std::int64_t>(sim.threads());
  // The step of the scene as the last stage left it (a torsion stage takes its models with it).
  sim.prepare();
  diagnostics["dt_s"] = sim.time_step();
  diagnostics["dt_limit_s"] = sim.stable_time_step();
  diagnostics["simulated_time_s"] = sim.time();
  diagnostics["max_overlap_ratio"] = sim.max_overlap_ratio();
  diagnostics["neighbour_builds"] = static_cast<std::int64_t>(sim.neighbours().builds());
  {
    const ParticleArrays& p = sim.particles();
    Vec3 lo = p.position.front(), hi = lo;
    for (const Vec3& x : p.position) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    diagnostics["particles_y_min_m"] = lo.y();
    diagnostics["particles_y_max_m"] = hi.y();
    diagnostics["particles_z_max_m"] = hi.z();
  }
  const EnergyBudget e = sim.energy();
  diagnostics["energy_kinetic_j"] = e.translational + e.rotational;
  diagnostics["energy_elastic_j"] = e.elastic;
  const EnergyBalance balance = energy_balance(sim);
  diagnostics["external_work_j"] = balance.work;
  diagnostics["energy_residual"] = balance.relative();
  if (scene.water) {
    const WaterVolumeBalance& b = scene.water->grid().balance();
    diagnostics["water_injected_m3"] = b.injected;
    diagnostics["water_drained_m3"] = b.drained;
    diagnostics["water_stored_m3"] = b.stored;
    diagnostics["water_residual_m3"] = b.residual();
  }
  out.write_diagnostics(diagnostics);
  out.close();
  return summary;
}

}  // namespace liqdem
