// Gravity packing benchmark on the peers' reference case (../shared/peers): N log-normal spheres
// (median 1 mm, sigma 0.25, clip [0.6, 1.6] mm, 2650 kg/m3) deposited in a box Lx = Ly =
// 20 mm sqrt(N / 1000), periodic in x, walls in y, floor at z = 0; then timed steps on the
// settled bed at 1 and 2 threads (--tiles builds a large bed from copies of a small one). With
// --peers it runs LAMMPS and LIGGGHTS on the same case and prints the ratios.
#include <CLI/CLI.hpp>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/SettledBed.hpp"
#include "core/integration/SpatialOrder.hpp"
#include "core/output/ResultWriter.hpp"

using namespace liqdem;
using namespace liqdem::bench;

namespace {

double peak_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss);
}

// A snapshot and a final state of the simulation's particles, in id order as a run writes them,
// while the simulation is alive; prints what the writer adds to the process's peak memory.
void write_result(const Simulation& sim, const std::string& file) {
  const double before = peak_rss_kb();
  {
    RestartState state;
    state.time = sim.time();
    state.step = sim.steps_done();
    state.particles = sim.particles();
    apply_order(state.particles, id_order(state.particles));
    ResultWriter out(file);
    out.write_snapshot(sim.time(), state.particles);
    out.write_final_state(state);
    out.close();
  }
  const double n = static_cast<double>(sim.particles().size());
  std::printf("result writer (%s): peak RSS %.3f -> %.3f KB per particle\n", file.c_str(), before / n,
              peak_rss_kb() / n);
}

// Runs bench/peers/run_peers.sh and collects its "peer=<code> N=<n> threads=<p> psps=<v>" lines.
std::map<std::string, double> run_peers(const std::string& script, std::size_t n) {
  std::map<std::string, double> psps;
  const std::string cmd = script + " " + std::to_string(n) + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return psps;
  char line[1024];
  while (fgets(line, sizeof line, pipe)) {
    std::string peer;
    std::size_t got_n = 0;
    int threads = 0;
    double value = 0;
    char name[64];
    if (std::sscanf(line, "peer=%63s N=%zu threads=%d psps=%lf", name, &got_n, &threads, &value) == 4 &&
        got_n == n)
      psps[std::string(name) + "/" + std::to_string(threads)] = value;
    else
      std::fputs(line, stderr);
  }
  pclose(pipe);
  return psps;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"liqdem packing benchmark: particle-steps per second on a settled bed"};
  std::vector<std::size_t> sizes{5000, 20000, 50000};
  std::vector<int> thread_counts{1, 2};
  long long steps = 5000;
  std::string cache = "bench-cache";
  std::string peers_script;
  int tiles = 1;
  std::uint64_t shuffle_seed = 0;
  long long reorder = 0;
  std::string result_file;
  app.add_option("--sizes", sizes, "particle counts")->delimiter(',');
  app.add_option("--threads", thread_counts, "thread counts to time; the speed-up is against the first")
      ->delimiter(',');
  app.add_option("--steps", steps, "timed steps per run")->check(CLI::PositiveNumber);
  app.add_option("--cache", cache, "folder for settled beds");
  app.add_option("--tiles", tiles, "each bed is tiles x tiles copies of a settled bed of N / tiles^2 (bench/SettledBed.hpp)")
      ->check(CLI::PositiveNumber);
  app.add_option("--shuffle", shuffle_seed,
                 "shuffle the bed's particle order with this seed before timing (0: keep the deposited order)");
  app.add_option("--reorder", reorder,
                 "reorder the particles in space every this many steps (SimulationSettings::reorder_interval; 0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--result", result_file,
                 "after each timing, write a snapshot and a final state to this result file and print the "
                 "peak memory before and after");
  app.add_option("--peers", peers_script, "run this peer script (bench/peers/run_peers.sh) too");
  CLI11_PARSE(app, argc, argv);

  std::printf("order: %s, reorder every %lld steps\n",
              shuffle_seed ? ("shuffled (seed " + std::to_string(shuffle_seed) + ")").c_str() : "as deposited", reorder);
  std::printf("%8s %8s %14s %10s %14s %8s %12s\n", "N", "threads", "psps", "speed-up", "cpu-psps",
              "builds", "peakRSS-KB/N");
  std::map<std::size_t, std::map<int, double>> ours;
  for (std::size_t n : sizes) {
    Bed bed = tiles == 1 ? settled_bed(n, cache) : tiled_bed(n, tiles, cache);
    if (shuffle_seed) shuffle_order(bed, shuffle_seed);
    for (int threads : thread_counts) {
      const BedTiming t = time_steps(bed, threads, steps, reorder, [&](const Simulation& sim) {
        if (!result_file.empty()) write_result(sim, result_file);
      });
      ours[n][threads] = t.psps;
      // The process's peak so far: the figure of the largest bed when it runs alone or first.
      std::printf("%8zu %8d %14.3e %10.2f %14.3e %8zu %12.3f\n", n, threads, t.psps,
                  t.psps / ours[n][thread_counts.front()], t.cpu_psps, t.builds,
                  peak_rss_kb() / static_cast<double>(n));
      std::fflush(stdout);
    }
  }
  if (peers_script.empty()) return 0;
  std::printf("\n%8s %-14s %14s %14s %10s\n", "N", "peer/threads", "peer psps", "liqdem psps",
              "ratio");
  for (std::size_t n : sizes) {
    for (const auto& [peer, value] : run_peers(peers_script, n)) {
      const int threads = std::stoi(peer.substr(peer.find('/') + 1));
      std::printf("%8zu %-14s %14.3e %14.3e %10.2f\n", n, peer.c_str(), value, ours[n][threads],
                  ours[n][threads] / value);
    }
  }
  return 0;
}
