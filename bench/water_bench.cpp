// Pore-water benchmark (issue 3): the coupled step against the dry step on the same settled bed
// (bench/SettledBed: periodic x, walls in y, floor; by default four copies of the 5,000-grain bed,
// see bench/SettledBed.hpp tiled_bed), water cells of about five median diameters
// over the bed, for the explicit and the implicit water update, each with the water updated every
// step and at the default, automatic coupling interval (core/water/CouplingInterval.hpp). Prints
// particle-steps per second and the coupled / dry cost ratios (goal: at most 1.3). All runs take
// the same step, the coupled run's default (half its stable limit, which includes the water's
// added stiffness).
// Runs are interleaved and repeated; the best of each is kept (the machine is shared), by wall time
// and by CPU time (which others' load hardly moves).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>

#include "bench/SettledBed.hpp"
#include "core/water/PoreWaterCoupling.hpp"

using namespace liqdem;
using namespace liqdem::bench;

namespace {

constexpr double kMedianDiameter = 2e-3;  // m, the peers' bed

struct WaterSetup {
  Domain domain;  // the bed's x-y extent, from the floor to one cell above the highest grain
  double cell = 0;
  WaterParameters parameters;
};

WaterSetup water_over(const Bed& bed, double cell_diameters, double Ew, double k) {
  WaterSetup w;
  const Vec3 size = bed.domain.size();
  const int across = std::max(1, static_cast<int>(std::lround(size.x() / (cell_diameters * kMedianDiameter))));
  w.cell = size.x() / across;
  double top = bed.domain.lo.z();
  for (std::size_t i = 0; i < bed.particles.size(); ++i)
    top = std::max(top, bed.particles.position[i].z() + bed.particles.radius[i]);
  const int up = static_cast<int>(std::ceil((top - bed.domain.lo.z()) / w.cell)) + 1;
  w.domain = Domain{bed.domain.lo, Vec3(bed.domain.hi.x(), bed.domain.hi.y(), bed.domain.lo.z() + up * w.cell),
                    bed.domain.periodic_x};
  w.parameters = {Ew, k, 9810.0};
  return w;
}

struct Run {
  const char* name;
  bool water;
  WaterUpdate update;
  int coupling_interval;  // 0: automatic
};
constexpr Run kRuns[] = {{"dry", false, WaterUpdate::Implicit, 0},
                         {"explicit-every", true, WaterUpdate::Explicit, 1},
                         {"implicit-every", true, WaterUpdate::Implicit, 1},
                         {"explicit-auto", true, WaterUpdate::Explicit, 0},
                         {"implicit-auto", true, WaterUpdate::Implicit, 0}};
constexpr int kRunCount = sizeof(kRuns) / sizeof(kRuns[0]);

Simulation make_run(const Bed& bed, const WaterSetup& w, const Run& run, int threads, double dt) {
  Simulation sim = make_simulation(bed, threads);
  if (run.water) {
    PoreWaterGrid grid(w.domain, w.cell, w.parameters, run.update);
    grid.set_drained(DomainFace::ZHigh);
    auto coupling = std::make_unique<PoreWaterCoupling>(std::move(grid));
    coupling->set_coupling_interval(run.coupling_interval);
    sim.add_model(std::move(coupling));
  }
  sim.set_time_step(dt);
  return sim;
}

struct Rate {
  double wall;  // particle-steps per second
  double cpu;   // per second of CPU time summed over threads: the figure load on a shared machine hardly moves
};

Rate particle_steps_per_second(Simulation& sim, long long warm, long long steps) {
  sim.run(warm);  // lists built, history warmed, water started, caches hot
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  sim.run(steps);
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double particle_steps = static_cast<double>(sim.particles().size()) * steps;
  return {particle_steps / s, particle_steps / cpu};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liqdem pore-water benchmark: coupled against dry step on a settled bed"};
  std::size_t n = 20000;
  long long steps = 1000, warm = 200;
  int repeats = 3, threads = 1, tiles = 2;
  double cell_diameters = 5, Ew = 2e6, k = 0.1;
  std::string cache = "bench-cache";
  app.add_option("--particles", n, "particles in the settled bed");
  app.add_option("--steps", steps, "timed steps per run")->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "interleaved repeats (best kept)")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "threads")->check(CLI::PositiveNumber);
  app.add_option("--cell", cell_diameters, "water cell edge in median diameters")->check(CLI::PositiveNumber);
  app.add_option("--ew", Ew, "water bulk modulus Ew [Pa]")->check(CLI::PositiveNumber);
  app.add_option("--k", k, "permeability [m/s]")->check(CLI::NonNegativeNumber);
  app.add_option("--tiles", tiles, "the bed is tiles x tiles copies of a settled bed of particles / tiles^2")
      ->check(CLI::PositiveNumber);
  app.add_option("--cache", cache, "folder for settled beds");
  CLI11_PARSE(app, argc, argv);

  const Bed bed = tiles == 1 ? settled_bed(n, cache) : tiled_bed(n, tiles, cache);
  const WaterSetup w = water_over(bed, cell_diameters, Ew, k);
  double dt = 0;
  int substeps = 0, interval[2] = {};  // explicit, implicit
  for (int u = 0; u < 2; ++u) {  // kRuns[3] and kRuns[4], the automatic runs, choose the intervals
    Simulation probe = make_run(bed, w, kRuns[3 + u], threads, 0.0);
    dt = probe.time_step();
    probe.step();
    probe.step();
    const auto& water = dynamic_cast<const PoreWaterCoupling&>(*probe.models().front());
    interval[u] = water.coupling_interval();
    if (u == 0) substeps = water.grid().explicit_substeps(dt);
    if (u == 1)
      std::printf("water's undrained mode omega_w dt = %.3f\n", water.undrained_frequency(probe.particles()) * dt);
  }
  PoreWaterGrid shape(w.domain, w.cell, w.parameters);
  const auto cells = shape.cells().n;
  std::printf("N=%zu, %d thread(s), cells %d x %d x %d of %.3g mm (%.2f median diameters), Ew %.3g Pa, k %.3g m/s\n",
              bed.particles.size(), threads, cells[0], cells[1], cells[2], 1e3 * w.cell, w.cell / kMedianDiameter, Ew,
              k);
  std::printf("dt %.3g s for all runs (the coupled default; dry alone would take %.3g s); "
              "explicit sub-steps %d per DEM step\n",
              dt, kTimeStep, substeps);
  std::printf("automatic coupling interval: explicit %d, implicit %d DEM steps per water update\n", interval[0],
              interval[1]);

  Rate best[kRunCount] = {};
  for (int r = 0; r < repeats; ++r)
    for (int run = 0; run < kRunCount; ++run) {
      Simulation sim = make_run(bed, w, kRuns[run], threads, dt);
      const Rate rate = particle_steps_per_second(sim, warm, steps);
      best[run].wall = std::max(best[run].wall, rate.wall);
      best[run].cpu = std::max(best[run].cpu, rate.cpu);
      std::printf("  repeat %d %-15s %12.4e particle-steps/s, %12.4e per CPU second\n", r + 1, kRuns[run].name,
                  rate.wall, rate.cpu);
    }
  std::printf("\n%-15s %14s %14s %14s %14s\n", "run", "psps (best)", "cost / dry", "cpu-psps", "cpu cost / dry");
  for (int run = 0; run < kRunCount; ++run)
    std::printf("%-15s %14.4e %14.3f %14.4e %14.3f\n", kRuns[run].name, best[run].wall, best[0].wall / best[run].wall,
                best[run].cpu, best[0].cpu / best[run].cpu);
  return 0;
}
