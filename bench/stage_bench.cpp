// Real stages as a user runs them (run_case on shipped examples), beside the packing bench's rate
// on a settled bed of the same N (bench/SettledBed): each stage's particle-steps per second, and
// its ratio to the bench's. The stages: dry packing and dry constant-volume torsion
// (examples/torsion_quick.json), packing in water and wet undrained torsion with membrane sides
// (examples/torsion_quick_wet.json). --cycles, --pack-time and --consolidation-time shorten the
// stages so that repeated, interleaved runs fit a loaded machine (a rate needs no whole stage).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench/SettledBed.hpp"
#include "core/run/RunCase.hpp"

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liqdem stage benchmark: real stages' particle-steps per second against the packing bench's"};
  std::string examples = "examples";
  std::string cache = "bench-cache";
  int threads = 1;
  Shortening cut;
  int repeats = 3;
  long long bench_steps = 5000;
  app.add_option("--examples", examples, "folder of the shipped examples");
  app.add_option("--cache", cache, "folder for settled beds");
  app.add_option("--threads", threads, "threads of every run")->check(CLI::PositiveNumber);
  app.add_option("--cycles", cut.cycles, "cycles of the torsion stages (0: as shipped)")->check(CLI::NonNegativeNumber);
  app.add_option("--pack-time", cut.pack_time, "longest time of the packing stages [s] (0: as shipped)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--consolidation-time", cut.consolidation_time, "consolidation of the torsion stages [s] (0: as shipped)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--repeats", repeats, "interleaved runs of each; the medians are printed")->check(CLI::PositiveNumber);
  app.add_option("--bench-steps", bench_steps, "timed steps of the packing bench")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  std::map<std::string, std::vector<double>> stage_psps, stage_step_us;
  std::map<std::size_t, std::vector<double>> bed_psps;
  std::map<std::string, std::size_t> particles;
  const std::filesystem::path result = std::filesystem::temp_directory_path() / "liqdem_stage_bench.h5";
  for (int r = 0; r < repeats; ++r) {
    for (const char* example : {"torsion_quick.json", "torsion_quick_wet.json"}) {
      RunOptions options;
      options.result_file = result;
      options.threads = threads;
      const RunSummary s = run_case(read_example(std::filesystem::path(examples) / example, cut, threads), options);
      for (const StageTiming& t : s.stages) {
        const std::string key = std::string(example) + "/" + t.name;
        stage_psps[key].push_back(t.particle_steps_per_second());
        stage_step_us[key].push_back(1e6 * t.wall_seconds / static_cast<double>(t.steps));
        particles[key] = t.particles;
      }
    }
    for (const auto& [key, n] : particles)
      if (bed_psps[n].size() == static_cast<std::size_t>(r))
        bed_psps[n].push_back(time_steps(settled_bed(n, cache), threads, bench_steps).psps);
  }
  std::filesystem::remove(result);

  std::printf("threads %d, median of %d interleaved runs; torsion cycles %d, consolidation %g s, packing %g s (0: as "
              "shipped)\n",
              threads, repeats, cut.cycles, cut.consolidation_time, cut.pack_time);
  std::printf("%-40s %6s %12s %10s %12s %8s\n", "stage", "N", "psps", "us/step", "bench psps", "ratio");
  for (const TimedStage& t : kStages) {
    const std::string key = std::string(t.example) + "/" + t.stage;
    if (!stage_psps.count(key)) continue;
    const std::size_t n = particles[key];
    const double psps = median(stage_psps[key]), bench = median(bed_psps[n]);
    std::printf("%-40s %6zu %12.3e %10.1f %12.3e %8.2f\n", t.label, n, psps, median(stage_step_us[key]), bench,
                psps / bench);
  }
  const std::string dry = "torsion_quick.json/shear", wet = "torsion_quick_wet.json/shear";
  if (stage_step_us.count(dry) && stage_step_us.count(wet))
    std::printf("wet undrained torsion step / dry torsion step: %.2f\n",
                median(stage_step_us[wet]) / median(stage_step_us[dry]));
  return 0;
}
