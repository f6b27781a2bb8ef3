#pragma once
// The settled bed the benchmarks time: the peers' packing case (../shared/peers), N log-normal
// spheres (median 1 mm, sigma 0.25, clip [0.6, 1.6] mm, 2650 kg/m3) deposited in a box Lx = Ly =
// 20 mm sqrt(N / 1000), periodic in x, walls in y, floor at z = 0. Shared by liqdem_packing_bench,
// liqdem_water_bench and liqdem_kernels_bench.
#include <filesystem>
#include <functional>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"
#include "core/integration/Simulation.hpp"

namespace liqdem::bench {

inline constexpr double kDensity = 2650, kTimeStep = 3e-6, kSettledVrms = 1e-3;
inline constexpr double kNeighbourSkin = 0.4e-3;  // m, the peers' skin: 0.2 x median diameter
inline constexpr long long kWarmUpSteps = 200;    // before the timed steps: lists built, caches hot

struct Bed {
  Domain domain;
  ParticleArrays particles;
};

// The peers' contact parameters (restitution 0.5, friction 0.5, ks = kn).
ContactParameters peer_contact();

// The bed's box with walls y_lo, y_hi and base, the peers' step (kTimeStep) and skin, prepared; a
// spatial reorder of the particles every reorder_interval steps (0: never; SimulationSettings).
Simulation make_simulation(const Bed& bed, int threads, long long reorder_interval = 0);

// The bed's particles in a random order (seeded), as after long mixing or from another code.
void shuffle_order(Bed& bed, std::uint64_t seed);

struct BedTiming {
  double psps;         // particle-steps per second of wall time
  double cpu_psps;     // per second of CPU time summed over threads: the figure load hardly moves
  std::size_t builds;  // neighbour-list builds during the timed steps
};

// The packing bench's figure: `steps` timed steps on the bed after kWarmUpSteps;
// `after_timing` sees the simulation once the clock has stopped (the bench writes a result there).
BedTiming time_steps(const Bed& bed, int threads, long long steps, long long reorder_interval = 0,
                     const std::function<void(const Simulation&)>& after_timing = {});

// Deposited until the rms speed falls below kSettledVrms, cached in cache_dir as
// settled_bed_<n>.bin so later runs time the same bed without depositing again.
Bed settled_bed(std::size_t n, const std::filesystem::path& cache_dir);

// tiles x tiles copies of the settled bed of n / tiles^2 grains side by side in x-y: the box of
// the n-grain bed (Lx = Ly = 20 mm sqrt(n / 1000)) in minutes, where depositing 20,000 grains
// takes hours on the shared two-core machine. The copies meet at the planes of the walls they lay
// against, so no two grains overlap. Throws unless tiles^2 divides n.
Bed tiled_bed(std::size_t n, int tiles, const std::filesystem::path& cache_dir);

}  // namespace liqdem::bench
