// Gravity packing benchmark on the peers' reference case (../shared/peers): N log-normal spheres
// (median 1 mm, sigma 0.25, clip [0.6, 1.6] mm, 2650 kg/m3) deposited in a box Lx = Ly =
// 20 mm sqrt(N / 1000), periodic in x, walls in y, floor at z = 0; then timed steps on the
// settled bed at 1 and 2 threads. With --peers it runs LAMMPS and LIGGGHTS on the same case and
// prints the ratios.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/geometry/LatticePacking.hpp"
#include "core/integration/Simulation.hpp"

using namespace liqdem;

namespace {

constexpr double kDensity = 2650, kTimeStep = 3e-6, kSettledVrms = 1e-3;

// The peers' contact: LIGGGHTS hooke gives kn = 2 x 4.0e6 Pa x R* for pairs and kt = kn; with
// wave-theory stiffness kn = (2 pi / 3) E R*, so E = 8e6 x 3 / (2 pi), and ks / kn = 1 needs
// nu = -0.5. Restitution 0.5, friction 0.5 everywhere.
ContactParameters peer_contact() {
  ContactParameters c;
  c.source = StiffnessSource::WaveTheory;
  c.young_modulus = 8e6 * 3 / (2 * M_PI);
  c.poisson_ratio = -0.5;
  c.damping_ratio = ContactParameters::damping_ratio_for_restitution(0.5);
  c.friction = 0.5;
  c.wall_friction = 0.5;
  return c;
}

struct Bed {
  Domain domain;
  ParticleArrays particles;
};

Simulation make_simulation(const Bed& bed, int threads) {
  SimulationSettings s;
  s.threads = threads;
  s.time_step = kTimeStep;
  s.neighbour_skin = 0.4e-3;  // the peers' skin: 0.2 x median diameter
  const Vec3 lo = bed.domain.lo, hi = bed.domain.hi;
  std::vector<PlaneWall> walls{PlaneWall("y_lo", lo, Vec3::UnitY()),
                               PlaneWall("y_hi", hi, -Vec3::UnitY()),
                               PlaneWall("base", lo, Vec3::UnitZ())};
  return Simulation(bed.domain, bed.particles, peer_contact(), std::move(walls), s);
}

double rms_speed(const ParticleArrays& p) {
  double m = 0, e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i];
    e += p.mass[i] * p.velocity[i].squaredNorm();
  }
  return std::sqrt(e / m);
}

// Elements at lattice corners, as in the paper, filling the box from the floor up.
Bed loose_column(std::size_t n, std::uint64_t seed) {
  const double L = 0.02 * std::sqrt(n / 1000.0);
  const LogNormalRadii radii{1e-3, 0.25, 0.6e-3, 1.6e-3};
  LatticePacking lattice;
  const double spacing = 2.4 * radii.max;
  lattice.spacing = Vec3::Constant(spacing);
  lattice.jitter = 0.05;
  const int across = static_cast<int>(std::floor(L / spacing));
  lattice.counts = {across, across, static_cast<int>((n + across * across - 1) / (across * across))};
  lattice.origin = Vec3::Constant(0.5 * spacing);
  ParticleArrays all = lattice.generate(radii, kDensity, seed);
  Bed bed;
  for (std::size_t i = 0; i < n; ++i) bed.particles.add(all.position[i], all.radius[i], kDensity);
  const double top = spacing * (lattice.counts[2] + 1);
  bed.domain = Domain{Vec3::Zero(), Vec3(L, L, top), true};
  return bed;
}

void save(const Bed& bed, const std::filesystem::path& file) {
  std::ofstream out(file, std::ios::binary);
  const std::size_t n = bed.particles.size();
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(bed.domain.hi.data()), 3 * sizeof(double));
  for (std::size_t i = 0; i < n; ++i) {
    out.write(reinterpret_cast<const char*>(bed.particles.position[i].data()), 3 * sizeof(double));
    out.write(reinterpret_cast<const char*>(&bed.particles.radius[i]), sizeof(double));
  }
}

bool load(Bed& bed, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::size_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  Vec3 hi;
  in.read(reinterpret_cast<char*>(hi.data()), 3 * sizeof(double));
  bed.domain = Domain{Vec3::Zero(), hi, true};
  bed.particles = ParticleArrays{};
  for (std::size_t i = 0; i < n && in; ++i) {
    Vec3 x;
    double r;
    in.read(reinterpret_cast<char*>(x.data()), 3 * sizeof(double));
    in.read(reinterpret_cast<char*>(&r), sizeof r);
    bed.particles.add(x, r, kDensity);
  }
  return static_cast<bool>(in) && bed.particles.size() == n;
}

// Deposits until the rms speed falls below 1e-3 m/s (the peers' criterion), checked every 5000
// steps; the settled bed is cached so later runs time the same bed without depositing again.
Bed settled_bed(std::size_t n, const std::filesystem::path& cache_dir) {
  const auto file = cache_dir / ("settled_bed_" + std::to_string(n) + ".bin");
  Bed bed;
  if (load(bed, file)) {
    std::printf("N=%zu: settled bed from %s\n", n, file.c_str());
    return bed;
  }
  bed = loose_column(n, 1);
  Simulation sim = make_simulation(bed, 0);
  const auto start = std::chrono::steady_clock::now();
  double vrms = 1;
  for (int chunk = 0; chunk < 100 && vrms >= kSettledVrms; ++chunk) {
    sim.run(5000);
    vrms = rms_speed(sim.particles());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("N=%zu: deposited in %lld steps (%.3f s simulated, %.1f s wall), v_rms %.2e m/s\n", n,
              sim.steps_done(), sim.time(), wall, vrms);
  bed.particles = sim.particles();
  for (Vec3& v : bed.particles.velocity) v.setZero();
  std::filesystem::create_directories(cache_dir);
  save(bed, file);
  return bed;
}

struct Timing {
  double psps;      // particle-steps per second of wall time
  double cpu_psps;  // per second of CPU time summed over threads: the figure load hardly moves
  std::size_t builds;  // neighbour-list builds during the timed steps
};

Timing time_steps(const Bed& bed, int threads, long long steps) {
  Simulation sim = make_simulation(bed, threads);
  sim.run(200);  // lists built, history warmed, caches hot
  const std::size_t builds = sim.neighbours().builds();
  const std::clock_t cpu_start = std::clock();
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double particle_steps = static_cast<double>(bed.particles.size()) * steps;
  return {particle_steps / s, particle_steps / cpu, sim.neighbours().builds() - builds};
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
  app.add_option("--sizes", sizes, "particle counts")->delimiter(',');
  app.add_option("--threads", thread_counts, "thread counts to time; the speed-up is against the first")
      ->delimiter(',');
  app.add_option("--steps", steps, "timed steps per run")->check(CLI::PositiveNumber);
  app.add_option("--cache", cache, "folder for settled beds");
  app.add_option("--peers", peers_script, "run this peer script (bench/peers/run_peers.sh) too");
  CLI11_PARSE(app, argc, argv);

  std::printf("%8s %8s %14s %10s %14s %8s\n", "N", "threads", "psps", "speed-up", "cpu-psps",
              "builds");
  std::map<std::size_t, std::map<int, double>> ours;
  for (std::size_t n : sizes) {
    const Bed bed = settled_bed(n, cache);
    for (int threads : thread_counts) {
      const Timing t = time_steps(bed, threads, steps);
      ours[n][threads] = t.psps;
      std::printf("%8zu %8d %14.3e %10.2f %14.3e %8zu\n", n, threads, t.psps,
                  t.psps / ours[n][thread_counts.front()], t.cpu_psps, t.builds);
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
