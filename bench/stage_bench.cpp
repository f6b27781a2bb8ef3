// Real stages as a user runs them (run_case), beside the packing bench's rate (bench/SettledBed).
//
// By default the shipped examples: dry packing and dry constant-volume torsion
// (examples/torsion_quick.json), packing in water and wet undrained torsion with membrane sides
// (examples/torsion_quick_wet.json), each stage's particle-steps per second and its ratio to the
// bench's on a settled bed of the same N. --cycles, --pack-time and --consolidation-time shorten
// the stages so that repeated, interleaved runs fit a loaded machine (a rate needs no whole stage).
//
// With --bed, the bench's own settled bed run as a case: the same particles, material, walls,
// step, skin and threads, started from the bed as the bench's warm-up leaves it, so that a dry
// hold and a dry packing stage step exactly the steps the bench times, through the stage driver
// (records, health checks, progress). The ratio then measures the driver alone.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "bench/SettledBed.hpp"
#include "core/output/ResultReader.hpp"
#include "core/run/RunCase.hpp"
#include "core/stages/SceneBuild.hpp"

using namespace liqdem;
using namespace liqdem::bench;

namespace {

struct TimedStage {
  const char* example;
  const char* stage;
  const char* label;
};

constexpr TimedStage kStages[] = {
    {"torsion_quick.json", "pack", "dry packing"},
    {"torsion_quick.json", "shear", "dry constant-volume torsion"},
    {"torsion_quick_wet.json", "pack", "packing in water"},
    {"torsion_quick_wet.json", "shear", "wet undrained torsion, membrane sides"},
};

struct Shortening {
  int cycles = 1;                 // of the torsion stages; 0: as shipped
  double pack_time = 0;           // s, the packing stages' longest time; 0: as shipped
  double consolidation_time = 0;  // s, of the torsion stages; 0: as shipped
};

nlohmann::json read_example(const std::filesystem::path& file, const Shortening& cut, int threads) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  nlohmann::json c = nlohmann::json::parse(in);
  c["scene"]["threads"] = threads;
  for (auto& s : c["stages"]) {
    if (s["type"] == "torsion_shear") {
      if (cut.cycles > 0) s["control"]["cycles"] = cut.cycles;
      if (cut.consolidation_time > 0) s["consolidation_time"] = cut.consolidation_time;
    }
    if (s["type"] == "packing" && cut.pack_time > 0) {
      s["end"]["time"] = cut.pack_time;
      // Snapshots after the shortened end are refused by the parser.
      if (s["records"].contains("snapshots")) s["records"].erase("snapshots");
    }
  }
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The one-minute load average, printed beside the rates: a loaded figure is a lower bound.
double load_average() {
  double load = 0;
  return getloadavg(&load, 1) == 1 ? load : -1;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

struct Settings {
  std::vector<int> threads{1};
  int repeats = 3;
  long long bench_steps = 5000;
  std::string cache = "bench-cache";
};

int run_examples(const Settings& set, const std::string& examples, const Shortening& cut) {
  std::map<std::string, std::vector<double>> stage_psps, stage_step_us;
  std::map<std::pair<std::size_t, int>, std::vector<double>> bed_psps;
  std::map<std::string, std::size_t> particles;
  const std::filesystem::path result = std::filesystem::temp_directory_path() / "liqdem_stage_bench.h5";
  const auto key_of = [](const char* example, const std::string& stage, int threads) {
    return std::string(example) + "/" + stage + "/" + std::to_string(threads);
  };
  for (int r = 0; r < set.repeats; ++r) {
    for (int threads : set.threads) {
      for (const char* example : {"torsion_quick.json", "torsion_quick_wet.json"}) {
        RunOptions options;
        options.result_file = result;
        options.threads = threads;
        const RunSummary s =
            run_case(read_example(std::filesystem::path(examples) / example, cut, threads), options);
        for (const StageTiming& t : s.stages) {
          const std::string key = key_of(example, t.name, threads);
          stage_psps[key].push_back(t.particle_steps_per_second());
          stage_step_us[key].push_back(1e6 * t.wall_seconds / static_cast<double>(t.steps));
          particles[key] = t.particles;
        }
      }
      for (const auto& [key, n] : particles)
        if (auto& b = bed_psps[{n, threads}]; b.size() == static_cast<std::size_t>(r))
          b.push_back(time_steps(settled_bed(n, set.cache), threads, set.bench_steps).psps);
    }
  }
  std::filesystem::remove(result);

  std::printf("median of %d interleaved runs; torsion cycles %d, consolidation %g s, packing %g s (0: as "
              "shipped); load %.1f at the end\n",
              set.repeats, cut.cycles, cut.consolidation_time, cut.pack_time, load_average());
  std::printf("%-40s %7s %6s %12s %10s %12s %8s\n", "stage", "threads", "N", "psps", "us/step", "bench psps", "ratio");
  for (int threads : set.threads)
    for (const TimedStage& t : kStages) {
      const std::string key = key_of(t.example, t.stage, threads);
      if (!stage_psps.count(key)) continue;
      const std::size_t n = particles[key];
      const double psps = median(stage_psps[key]), bench = median(bed_psps[{n, threads}]);
      std::printf("%-40s %7d %6zu %12.3e %10.1f %12.3e %8.2f\n", t.label, threads, n, psps,
                  median(stage_step_us[key]), bench, psps / bench);
    }
  for (int threads : set.threads) {
    const std::string dry = key_of("torsion_quick.json", "shear", threads);
    const std::string wet = key_of("torsion_quick_wet.json", "shear", threads);
    if (stage_step_us.count(dry) && stage_step_us.count(wet))
      std::printf("threads %d: wet undrained torsion step / dry torsion step: %.2f\n", threads,
                  median(stage_step_us[wet]) / median(stage_step_us[dry]));
  }
  return 0;
}

// The settled bed as a case: make_simulation's box, walls, material, step and skin, and the
// particles and contact springs of `start`'s final state.
nlohmann::json bed_case(const Bed& bed, int threads, const std::filesystem::path& start, const nlohmann::json& stage) {
  if (!bed.domain.lo.isZero())
    throw std::logic_error("a case's domain starts at the origin; the bed's starts elsewhere");
  const ContactParameters c = peer_contact();
  const Vec3 size = bed.domain.size();
  return {{"name", "settled_bed"},
          {"scene",
           {{"domain", {{"size", {size.x(), size.y(), size.z()}}, {"periodic_x", bed.domain.periodic_x}}},
            {"particles", {{"density", kDensity}}},
            {"material",
             {{"young_modulus", c.young_modulus},
              {"poisson_ratio", c.poisson_ratio},
              {"damping_ratio", c.damping_ratio},
              {"friction", c.friction},
              {"wall_friction", c.wall_friction}}},
            {"contact", {{"neighbour_skin", kNeighbourSkin}}},
            {"walls", {"y_lo", "y_hi", "base"}},
            {"time_step", {{"value", kTimeStep}}},
            {"threads", threads}}},
          {"stages", nlohmann::json::array({stage})},
          {"start_from", {{"result", start.string()}}}};
}

// The two dry stages timed on the bed: a hold (the driver alone: health checks and progress) and
// a packing stage with the records of the shipped packing (examples/torsion_quick.json: three
// series every 5 ms) and a settling check every 10 ms, which cannot end it before 20 ms (two quiet
// checks), so it runs its whole time when the bench's steps are fewer than 6,666.
struct BedStage {
  const char* name;
  nlohmann::json (*spec)(double duration);
};

constexpr BedStage kBedStages[] = {
    {"hold", [](double duration) -> nlohmann::json {
       return {{"type", "hold"}, {"name", "hold"}, {"end", {{"time", duration}}}};
     }},
    {"packing", [](double duration) -> nlohmann::json {
       return {{"type", "packing"},
               {"name", "pack"},
               {"end", {{"time", duration}, {"settling", {{"kinetic_energy_ratio", 1e-5}, {"check_interval", 0.01}}}}},
               {"records",
                {{"interval", 0.005}, {"series", {"kinetic_energy", "bed_height", "porosity"}}}}};
     }},
};

// The bed as the bench's warm-up leaves it (positions, velocities, contact springs), written as a
// result's final state for start_from: a stage from it steps the steps the bench times.
void write_warmed_bed(const Bed& bed, int threads, const std::filesystem::path& file) {
  Simulation sim = make_simulation(bed, threads);
  sim.run(kWarmUpSteps);
  ResultWriter out(file);
  out.write_final_state(final_state(sim, nullptr));
  out.close();
}

double largest_gap(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double gap = 0;
  for (std::size_t i = 0; i < a.size(); ++i) gap = std::max(gap, (a[i] - b[i]).norm());
  return gap;
}

int run_bed(const Settings& set, const std::vector<std::size_t>& sizes, std::vector<int> tiles) {
  if (tiles.size() == 1) tiles.resize(sizes.size(), tiles.front());
  if (tiles.size() != sizes.size()) throw std::invalid_argument("--tiles: give one, or one per --bed size");
  const std::filesystem::path folder = std::filesystem::temp_directory_path();
  const std::filesystem::path start = folder / "liqdem_stage_bench_bed.h5", result = folder / "liqdem_stage_bench.h5";
  const double duration = static_cast<double>(set.bench_steps) * kTimeStep;
  struct Rates {
    std::vector<double> psps, cpu_psps;
    double gap = 0;       // largest distance of a grain from where the bench left it, m
    long long steps = 0;  // of the stage
  };
  std::map<std::tuple<std::size_t, int, std::string>, Rates> rates;  // N, threads, "bench" or the stage
  std::vector<Bed> beds;
  for (std::size_t i = 0; i < sizes.size(); ++i)
    beds.push_back(tiles[i] == 1 ? settled_bed(sizes[i], set.cache) : tiled_bed(sizes[i], tiles[i], set.cache));
  const double load_start = load_average();
  for (int r = 0; r < set.repeats; ++r)
    for (const Bed& bed : beds)
      for (int threads : set.threads) {
        const std::size_t n = bed.particles.size();
        std::vector<Vec3> bench_end;
        const BedTiming b = time_steps(bed, threads, set.bench_steps, 0,
                                       [&](const Simulation& sim) { bench_end = sim.particles().position; });
        Rates& bench = rates[{n, threads, "bench"}];
        bench.psps.push_back(b.psps);
        bench.cpu_psps.push_back(b.cpu_psps);
        write_warmed_bed(bed, threads, start);
        for (const BedStage& stage : kBedStages) {
          RunOptions options;
          options.result_file = result;
          options.threads = threads;
          const double cpu = cpu_seconds();
          const RunSummary s = run_case(bed_case(bed, threads, start, stage.spec(duration)), options);
          const double case_cpu = cpu_seconds() - cpu;
          Rates& t = rates[{n, threads, stage.name}];
          t.psps.push_back(s.stages.front().particle_steps_per_second());
          t.cpu_psps.push_back(static_cast<double>(s.steps) * static_cast<double>(n) / case_cpu);
          t.steps = s.steps;
          t.gap = std::max(t.gap, largest_gap(ResultReader(result).final_state().particles.position, bench_end));
        }
      }
  std::filesystem::remove(start);
  std::filesystem::remove(result);

  std::printf("the settled bed as a case, %lld steps from the bench's warm-up; %d interleaved runs; load %.1f at the "
              "start, %.1f at the end\n",
              set.bench_steps, set.repeats, load_start, load_average());
  std::printf("(psps: medians, the stage's own wall time; ratio: the median of each run's stage over the bench's of "
              "the same round, and their range; cpu: the whole case's CPU time, reading the start and writing the "
              "result included; gap: the largest distance of a grain from where the bench left it)\n");
  std::printf("%7s %7s %-8s %6s %11s %11s %7s %15s %11s %9s %8s\n", "N", "threads", "stage", "steps", "bench psps",
              "stage psps", "ratio", "ratio range", "bench cpu", "cpu ratio", "gap m");
  for (const Bed& bed : beds)
    for (int threads : set.threads) {
      const std::size_t n = bed.particles.size();
      const Rates& bench = rates[{n, threads, "bench"}];
      for (const BedStage& stage : kBedStages) {
        const Rates& t = rates[{n, threads, stage.name}];
        std::vector<double> ratio, cpu_ratio;
        for (std::size_t r = 0; r < t.psps.size(); ++r) {
          ratio.push_back(t.psps[r] / bench.psps[r]);
          cpu_ratio.push_back(t.cpu_psps[r] / bench.cpu_psps[r]);
        }
        const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
        std::printf("%7zu %7d %-8s %6lld %11.3e %11.3e %7.3f %7.3f-%-7.3f %11.3e %9.3f %8.1e\n", n, threads,
                    stage.name, t.steps, median(bench.psps), median(t.psps), median(ratio), *lo, *hi,
                    median(bench.cpu_psps), median(cpu_ratio), t.gap);
      }
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liqdem stage benchmark: real stages' particle-steps per second against the packing bench's"};
  Settings set;
  std::string examples = "examples";
  Shortening cut;
  std::vector<std::size_t> bed_sizes;
  std::vector<int> tiles{1};
  app.add_option("--examples", examples, "folder of the shipped examples");
  app.add_option("--cache", set.cache, "folder for settled beds");
  app.add_option("--threads", set.threads, "thread counts of the runs")->delimiter(',')->check(CLI::PositiveNumber);
  app.add_option("--cycles", cut.cycles, "cycles of the torsion stages (0: as shipped)")->check(CLI::NonNegativeNumber);
  app.add_option("--pack-time", cut.pack_time, "longest time of the packing stages [s] (0: as shipped)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--consolidation-time", cut.consolidation_time, "consolidation of the torsion stages [s] (0: as shipped)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--repeats", set.repeats, "interleaved runs of each; the medians are printed")
      ->check(CLI::PositiveNumber);
  app.add_option("--bench-steps", set.bench_steps, "timed steps of the packing bench, and of the --bed stages")
      ->check(CLI::PositiveNumber);
  app.add_option("--bed", bed_sizes,
                 "run the bench's settled bed of each N as a case (hold and packing stages) instead of the examples")
      ->delimiter(',');
  app.add_option("--tiles", tiles,
                 "with --bed: each bed is tiles x tiles copies of a settled bed of N / tiles^2 (one for all sizes, "
                 "or one per size)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    return bed_sizes.empty() ? run_examples(set, examples, cut) : run_bed(set, bed_sizes, tiles);
  } catch (const std::exception& e) {
    // A stage the physics refuses (a shortened packing that has not settled) is the run's answer.
    std::fprintf(stderr, "liqdem_stage_bench: %s\n", e.what());
    return 1;
  }
}
