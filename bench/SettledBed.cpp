#include "bench/SettledBed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/geometry/LatticePacking.hpp"

namespace liqdem::bench {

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

Simulation make_simulation(const Bed& bed, int threads, long long reorder_interval) {
  SimulationSettings s;
  s.threads = threads;
  s.reorder_interval = reorder_interval;
  s.time_step = kTimeStep;
  s.neighbour_skin = kNeighbourSkin;
  const Vec3 lo = bed.domain.lo, hi = bed.domain.hi;
  std::vector<PlaneWall> walls{PlaneWall("y_lo", lo, Vec3::UnitY()),
                               PlaneWall("y_hi", hi, -Vec3::UnitY()),
                               PlaneWall("base", lo, Vec3::UnitZ())};
  Simulation sim(bed.domain, bed.particles, peer_contact(), std::move(walls), s);
  sim.prepare();
  return sim;
}

BedTiming time_steps(const Bed& bed, int threads, long long steps, long long reorder_interval,
                     const std::function<void(const Simulation&)>& after_timing) {
  Simulation sim = make_simulation(bed, threads, reorder_interval);
  sim.run(kWarmUpSteps);
  const std::size_t builds = sim.neighbours().builds();
  const std::clock_t cpu_start = std::clock();
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double particle_steps = static_cast<double>(bed.particles.size()) * steps;
  if (after_timing) after_timing(sim);
  return {particle_steps / s, particle_steps / cpu, sim.neighbours().builds() - builds};
}

void shuffle_order(Bed& bed, std::uint64_t seed) {
  ParticleArrays& p = bed.particles;
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  ParticleArrays shuffled;
  for (std::uint32_t i : order) shuffled.add(p.position[i], p.radius[i], kDensity, p.velocity[i]);
  p = std::move(shuffled);
}

namespace {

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

}  // namespace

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

Bed tiled_bed(std::size_t n, int tiles, const std::filesystem::path& cache_dir) {
  const std::size_t per_tile = n / (static_cast<std::size_t>(tiles) * tiles);
  if (tiles < 1 || per_tile * tiles * tiles != n)
    throw std::invalid_argument(std::to_string(n) + " particles do not divide into tiles^2 = " +
                                std::to_string(tiles * tiles) + " copies");
  const Bed tile = settled_bed(per_tile, cache_dir);
  const Vec3 size = tile.domain.size();
  Bed bed;
  bed.domain = Domain{tile.domain.lo, tile.domain.lo + Vec3(tiles * size.x(), tiles * size.y(), size.z()), true};
  // Grain p of every copy before grain p + 1: the bed keeps a deposited bed's bottom-up order,
  // which the step's thread ranges rely on for short reaches.
  for (std::size_t p = 0; p < tile.particles.size(); ++p)
    for (int j = 0; j < tiles; ++j)
      for (int i = 0; i < tiles; ++i)
        bed.particles.add(tile.particles.position[p] + Vec3(i * size.x(), j * size.y(), 0), tile.particles.radius[p],
                          kDensity);
  return bed;
}

}  // namespace liqdem::bench
