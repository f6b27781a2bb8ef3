#include "core/stages/StageRun.hpp"

#include <algorithm>
#include <cmath>

#include "core/integration/HealthCheck.hpp"
#include "core/stages/SceneBuild.hpp"
#include "core/stages/ElementTyping.hpp"

namespace liqdem {

namespace {

constexpr long long kHealthCheckInterval = 100;  // steps; a blow-up grows over many steps

std::vector<SeriesColumn> series_columns(Series s) {
  switch (s) {
    case Series::KineticEnergy: return {{"kinetic_energy", "J"}};
    case Series::BedHeight: return {{"bed_height", "m"}};
    case Series::Porosity: return {{"porosity", "1"}};
    case Series::PlatePosition: return {{"x", "m"}, {"z", "m"}};
    case Series::ShearDisplacement: return {{"shear_displacement", "m"}};
    case Series::ShearStrain: return {{"shear_strain", "1"}};
    case Series::ShearStress: return {{"shear_stress", "Pa"}};
    case Series::PorePressureRatio: return {{"ru", "1"}};
    case Series::EffectiveNormalStress: return {{"effective_normal_stress", "Pa"}};
  }
  return {};
}

std::string stage_path(const StageSpec& stage, std::string_view name) {
  return stage.name + "/" + std::string(name);
}

}  // namespace

double kinetic_energy(const ParticleArrays& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
  return e;
}

double settling_measure(const Simulation& sim) {
  const ParticleArrays& p = sim.particles();
  const double g = sim.gravity().norm();
  double lift = 0;
  for (std::size_t i = 0; i < p.size(); ++i) lift += p.mass[i] * g * 2 * p.radius[i];
  return lift > 0 ? kinetic_energy(p) / lift : 0.0;
}

double bed_porosity(const Simulation& sim, double base_z) {
  const ParticleArrays& p = sim.particles();
  const Vec3 size = sim.domain().size();
  const double height = bed_height(p, base_z);
  double solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) solid += p.volume(i);
  return 1.0 - solid / (size.x() * size.y() * height);
}

StageRecorder::StageRecorder(StageRun& run, const StageSpec& stage, SeriesProbe stage_probe)
    : run_(run), stage_(stage), stage_probe_(std::move(stage_probe)) {
  const RecordSpec& rec = stage_.records;
  for (Series s : rec.series) run_.out.declare_series(stage_path(stage_, series_name(s)), series_columns(s));
  if (!rec.cell_series.empty()) {
    if (!run_.water)
      throw std::invalid_argument("stage '" + stage_.name + "': cell series need the pore-water grid");
    const CellGrid& grid = run_.water->grid().cells();
    std::vector<CellIndex> cells;
    for (const auto& c : rec.cells) {
      cell_index_.push_back(grid.index(c[0], c[1], c[2]));
      cells.push_back({c[0], c[1], c[2]});
    }
    for (CellSeries s : rec.cell_series)
      run_.out.declare_cell_series(stage_path(stage_, cell_series_name(s)), cells,
                                   s == CellSeries::ExcessPorePressure ? "Pa" : "1");
  }
  if (rec.snapshots && !rec.snapshots->cells.empty()) {
    // Fig. 7 (c): follow the particles whose centres lie in the chosen cells at the stage start.
    const SnapshotSpec& snap = *rec.snapshots;
    const ParticleArrays& p = run_.sim.particles();
    const Domain& d = run_.sim.domain();
    const double h = run_.description.scene.domain.cells->cell_size;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 x(d.wrap_x(p.position[i].x()), p.position[i].y(), p.position[i].z());
      const Vec3 cell = ((x - d.lo) / h).array().floor();
      for (const auto& c : snap.cells)
        if (cell.x() == c[0] && cell.y() == c[1] && cell.z() == c[2]) snapshot_subset_.push_back(i);
    }
  }
}

std::vector<double> StageRecorder::series_value(Series s) const {
  if (stage_probe_)
    if (auto v = stage_probe_(s)) return *v;
  const double base_z = run_.sim.domain().lo.z();
  switch (s) {
    case Series::KineticEnergy: return {kinetic_energy(run_.sim.particles())};
    case Series::BedHeight: return {bed_height(run_.sim.particles(), base_z)};
    case Series::Porosity: return {bed_porosity(run_.sim, base_z)};
    default:
      throw std::invalid_argument("stage '" + stage_.name + "': series '" +
                                  std::string(series_name(s)) + "' is not recorded by a " +
                                  std::string(stage_type_name(stage_.type())) + " stage");
  }
}

bool StageRecorder::series_due(double stage_time) const { return stage_time + 1e-12 >= next_sample_; }

bool StageRecorder::snapshot_due(double stage_time) const {
  if (!stage_.records.snapshots) return false;
  const SnapshotSpec& snap = *stage_.records.snapshots;
  if (snap.interval) return stage_time + 1e-12 >= next_snapshot_time_;
  return next_snapshot_ < snap.times.size() && stage_time + 1e-12 >= snap.times[next_snapshot_];
}

void StageRecorder::sample(double stage_time) {
  const RecordSpec& rec = stage_.records;
  const double t = run_.sim.time();
  if (series_due(stage_time)) {
    next_sample_ += rec.interval;
    for (Series s : rec.series) {
      const std::vector<double> v = series_value(s);
      run_.out.append_series(stage_path(stage_, series_name(s)), t, v);
    }
    if (!rec.cell_series.empty()) {
      const PoreWaterGrid& grid = run_.water->grid();
      std::vector<double> values(cell_index_.size());
      for (CellSeries s : rec.cell_series) {
        for (std::size_t c = 0; c < cell_index_.size(); ++c)
          values[c] = s == CellSeries::ExcessPorePressure ? grid.pressure(cell_index_[c])
                                                          : grid.void_ratio(cell_index_[c]);
        run_.out.append_cell_series(stage_path(stage_, cell_series_name(s)), t, values);
      }
    }
  }
  if (!snapshot_due(stage_time)) return;
  run_.out.write_snapshot(run_.sim.time(), run_.sim.particles(), snapshot_subset_, stage_.name);
  if (rec.snapshots->interval)
    next_snapshot_time_ += *rec.snapshots->interval;
  else
    ++next_snapshot_;
}

namespace {

// Whether each of the run's water sources is on at `time`.
std::vector<char> sources_on(const StageRun& run, double time) {
  std::vector<char> on;
  for (const StageRun::TimedSources& s : run.sources)
    for (const CellSource& c : s.sources) on.push_back(source_on(c, time - s.origin));
  return on;
}

}  // namespace

double run_stage_steps(StageRun& run, StageRecorder& recorder, double duration, const StageEvents& stage) {
  Simulation& sim = run.sim;
  sim.prepare();
  const double start = sim.time();
  const double dt = sim.time_step();
  recorder.sample(0.0);
  // Step counts rather than accumulated time decide the end, so a stage's length does not
  // depend on round-off in the sum of steps.
  const long long steps = static_cast<long long>(std::ceil(duration / dt - 1e-9));
  const auto due = [&](long long n, double elapsed) {
    return n == steps || n % kHealthCheckInterval == 0 || recorder.due(elapsed) || stage.due(elapsed);
  };
  for (long long n = 0; n < steps;) {
    // The steps up to the next one that something must see: a record, a health check, the
    // stage's after_step, the end, or (before it) a water source switching. The clock is summed
    // here as the simulation sums it (time += dt each step), so the events fall on the steps
    // they fell on when the stage stepped one at a time.
    const std::vector<char> on = run.water ? sources_on(run, sim.time()) : std::vector<char>{};
    if (run.water)
      for (const StageRun::TimedSources& s : run.sources)
        apply_water_sources(*run.water, s.sources, sim.time() - s.origin);
    long long k = 0;
    for (double t = sim.time();;) {
      if (k > 0 && run.water && sources_on(run, t) != on) break;
      ++k;
      t += dt;
      if (due(n + k, t - start)) break;
    }
    sim.run(k);
    n += k;
    const double elapsed = sim.time() - start;
    recorder.sample(elapsed);
    if (n % kHealthCheckInterval == 0) check_run_health(sim);
    run.progress.update(elapsed, sim.steps_done(), sim.particles().size());
    if (stage.due(elapsed) && stage.after_step(elapsed)) break;
  }
  check_run_health(sim);
  return sim.time() - start;
}

}  // namespace liqdem
