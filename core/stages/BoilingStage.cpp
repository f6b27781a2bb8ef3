#include "core/stages/BoilingStage.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/stages/CaseScene.hpp"
#include "core/stages/ElementTyping.hpp"
#include "core/water/CriticalGradient.hpp"

namespace liqdem {

namespace {

// The bed above the source cell at the stage start, and the pressure it takes to lift it.
struct Overburden {
  double surface_z;           // bed surface (median column top), m
  double porosity;            // bed porosity below the surface
  double critical_gradient;   // Terzaghi's (Gs - 1)(1 - n)
  double critical_pressure;   // i_c gamma_w (surface - source centre): lifts the column above
  std::vector<std::size_t> column;  // particles centred in the source's column, at or above it
};

Overburden overburden_above(const StageRun& run, const CellIndex& source) {
  const ParticleArrays& p = run.sim.particles();
  const Domain& d = run.sim.domain();
  const CellGrid& cells = run.water->grid().cells();
  const double h = cells.h;
  Overburden o;
  o.surface_z = d.lo.z() + bed_surface_height(p, d.lo.z(), h);
  double solid = 0, mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    solid += p.volume(i);
    mass += p.mass[i];
    const auto c = cells.ijk(cells.cell_containing(Vec3(d.wrap_x(p.position[i].x()), p.position[i].y(), p.position[i].z())));
    if (c[0] == source[0] && c[1] == source[1] && c[2] >= source[2]) o.column.push_back(i);
  }
  const Vec3 size = d.size();
  o.porosity = 1.0 - solid / (size.x() * size.y() * (o.surface_z - d.lo.z()));
  const WaterParameters& w = run.water->grid().parameters();
  // Gs = rho_s g / gamma_w; without gravity the grains weigh nothing and any gradient lifts them.
  const double g = run.sim.gravity().norm();
  o.critical_gradient = g > 0 ? critical_hydraulic_gradient(mass / solid * g / w.unit_weight, o.porosity) : 0.0;
  const double source_z = d.lo.z() + (source[2] + 0.5) * h;
  o.critical_pressure = o.critical_gradient * w.unit_weight * std::max(o.surface_z - source_z, 0.0);
  return o;
}

// Excess pressure in the source's column at height z, linear between the cell centres. Taken at
// the bed surface: that much of the source's pressure is held by the water above the bed and
// lifts no grain.
double column_pressure_at(const PoreWaterGrid& grid, const CellIndex& source, double z) {
  const CellGrid& cells = grid.cells();
  const double u = std::clamp((z - cells.lo[2]) / cells.h - 0.5, 0.0, cells.n[2] - 1.0);
  const int below = std::max(0, std::min(static_cast<int>(u), cells.n[2] - 2));
  const double t = std::clamp(u - below, 0.0, 1.0);
  const double lo = grid.pressure(cells.index(source[0], source[1], below));
  const double hi = grid.pressure(cells.index(source[0], source[1], std::min(below + 1, cells.n[2] - 1)));
  return (1 - t) * lo + t * hi;
}

double mean_height(const ParticleArrays& p, const std::vector<std::size_t>& subset) {
  double z = 0;
  for (std::size_t i : subset) z += p.position[i].z();
  return subset.empty() ? 0.0 : z / subset.size();
}

}  // namespace

void run_boiling_stage(StageRun& run, const StageSpec& stage, const BoilingLoading& loading) {
  if (!run.water) throw std::invalid_argument("stage '" + stage.name + "': boiling needs pore water");
  const CellSource& source = loading.source;
  const PoreWaterGrid& grid = run.water->grid();
  const std::size_t cell = grid.cells().index(source.cell[0], source.cell[1], source.cell[2]);
  const double void_ratio_before = grid.void_ratio(cell);
  const double injected_before = grid.balance().injected;
  const Overburden over = overburden_above(run, source.cell);
  const double column_z_before = mean_height(run.sim.particles(), over.column);
  // The driving pressure, source minus bed surface, averaged over the steps: its peak would be
  // the moment the source switches on, before the pressure has spread to the surface.
  double peak = grid.pressure(cell), driving_sum = 0;
  long long steps = 0;
  run.sources.push_back({{source}, run.sim.time()});
  StageRecorder recorder(run, stage);
  const double ran = run_stage_steps(run, recorder, stage.end.time, [&](double) {
    peak = std::max(peak, grid.pressure(cell));
    driving_sum += grid.pressure(cell) - column_pressure_at(grid, source.cell, over.surface_z);
    ++steps;
    return false;
  });
  // Switch the source off for whatever follows.
  apply_water_sources(*run.water, {source}, -1.0);
  run.sources.pop_back();
  const std::string s = stage.name + "/";
  run.diagnostics[s + "time_s"] = ran;
  run.diagnostics[s + "injected_volume_m3"] = grid.balance().injected - injected_before;
  run.diagnostics[s + "source_void_ratio_before"] = void_ratio_before;
  run.diagnostics[s + "source_void_ratio_after"] = grid.void_ratio(cell);
  run.diagnostics[s + "source_peak_excess_pressure_pa"] = peak;
  run.diagnostics[s + "source_mean_driving_pressure_pa"] = steps > 0 ? driving_sum / steps : 0.0;
  run.diagnostics[s + "critical_gradient"] = over.critical_gradient;
  run.diagnostics[s + "critical_pressure_pa"] = over.critical_pressure;
  run.diagnostics[s + "bed_surface_m"] = over.surface_z;
  run.diagnostics[s + "column_particles"] = static_cast<std::int64_t>(over.column.size());
  run.diagnostics[s + "column_rise_m"] = mean_height(run.sim.particles(), over.column) - column_z_before;
}

}  // namespace liqdem
