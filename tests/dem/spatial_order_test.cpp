// Spatial reordering of the particles (core/integration/SpatialOrder.hpp, SimulationSettings::
// reorder_interval): a permutation that brings touching grains together, runs that equal an
// unreordered run within round-off, repeat bit for bit, and continue exactly from a restart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>

#include "core/geometry/LatticePacking.hpp"
#include "core/integration/Simulation.hpp"
#include "core/integration/SpatialOrder.hpp"

namespace liqdem {
namespace {

constexpr double kRadius = 1e-3;

// A jittered lattice of grains falling onto a floor between y walls, periodic in x, in a
// shuffled order; optionally the lowest layer held as a rigid group.
struct Scene {
  Domain domain;
  ParticleArrays particles;
  std::vector<PlaneWall> walls;
};

Scene falling_lattice(std::uint64_t shuffle_seed) {
  LatticePacking lattice;
  lattice.counts = {12, 8, 10};
  lattice.spacing = Vec3::Constant(2.5e-3);
  lattice.jitter = 0.05;
  lattice.origin = Vec3::Constant(1.2e-3);
  const ParticleArrays grid = lattice.generate(LogNormalRadii{kRadius, 0.1, 0.8e-3, 1.1e-3}, 2650, 7);
  std::vector<std::uint32_t> order(grid.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937_64 rng(shuffle_seed);
  std::shuffle(order.begin(), order.end(), rng);
  Scene s;
  for (std::uint32_t i : order) s.particles.add(grid.position[i], grid.radius[i], 2650, Vec3(0.01, 0, 0));
  const Vec3 hi(12 * 2.5e-3, 8 * 2.5e-3 + 0.2e-3, 0.05);
  s.domain = Domain{Vec3::Zero(), hi, true};
  s.walls = {PlaneWall("y_lo", Vec3::Zero(), Vec3::UnitY()), PlaneWall("y_hi", hi, -Vec3::UnitY()),
             PlaneWall("base", Vec3::Zero(), Vec3::UnitZ())};
  return s;
}

ContactParameters contact() {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 2e3;
  c.shear_stiffness = 1.5e3;
  c.damping_ratio = 0.2;
  c.friction = 0.5;
  c.wall_friction = 0.5;
  return c;
}

Simulation make(const Scene& s, long long reorder, int threads, bool with_group) {
  SimulationSettings settings;
  settings.threads = threads;
  settings.reorder_interval = reorder;
  settings.time_step = 1e-5;
  Simulation sim(s.domain, s.particles, contact(), s.walls, settings);
  if (with_group) {
    std::vector<std::uint32_t> lowest;
    for (std::uint32_t i = 0; i < s.particles.size(); ++i)
      if (s.particles.position[i].z() < 2e-3) lowest.push_back(i);
    sim.add_group(RigidGroup::fixed("base layer", lowest));
  }
  return sim;  // unprepared: a restart restores its contact history first
}

// The particles in ascending id, as results and restarts hold them.
ParticleArrays by_id(const ParticleArrays& p) {
  ParticleArrays copy = p;
  apply_order(copy, id_order(copy));
  return copy;
}

double largest_gap(const ParticleArrays& a, const ParticleArrays& b) {
  double gap = 0;
  for (std::size_t i = 0; i < a.size(); ++i) gap = std::max(gap, (a.position[i] - b.position[i]).norm());
  return gap;
}

bool identical(const ParticleArrays& a, const ParticleArrays& b) {
  return a.position == b.position && a.velocity == b.velocity && a.angular_velocity == b.angular_velocity &&
         a.force == b.force && a.id == b.id;
}

TEST(SpatialOrder, IsAPermutationThatBringsTouchingGrainsTogether) {
  const Scene s = falling_lattice(3);
  const std::vector<std::uint32_t> order = spatial_order(s.particles, s.domain, 2.5 * kRadius);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  // Mean index distance of lattice neighbours (centres within 1.2 spacings): shuffled, about N / 3;
  // ordered, about the particles of one slab of cells (12 x 10 here) or less.
  auto mean_distance = [&](const ParticleArrays& p) {
    double sum = 0;
    int pairs = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        if ((p.position[i] - p.position[j]).norm() < 1.2 * 2.5e-3) {
          sum += static_cast<double>(j - i);
          ++pairs;
        }
    return sum / pairs;
  };
  ParticleArrays ordered = s.particles;
  apply_order(ordered, order);
  EXPECT_GT(mean_distance(s.particles), 200.0);
  EXPECT_LT(mean_distance(ordered), 120.0);
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(ordered.id[k], s.particles.id[order[k]]);
}

// Reordering changes only the order of the force sums (so not bit for bit), and the two runs
// part by round-off, which the collisions amplify: over 3,000 steps in which the lowest layers
// land (about 100 contacts, each some hundreds of steps old) the measured largest gap is 2e-14 m
// (8e-15 m with the rigid base layer). 1e-9 m, a millionth of a radius, leaves room for other
// compilers' contractions; a spring lost at a reorder moves grains by far more.
TEST(SpatialOrder, RunEqualsAnUnreorderedRunWithinRoundOff) {
  for (const bool with_group : {false, true}) {
    const Scene s = falling_lattice(5);
    Simulation plain = make(s, 0, 1, with_group);
    Simulation sorted = make(s, 100, 1, with_group);
    plain.prepare();
    sorted.prepare();
    plain.run(3000);
    sorted.run(3000);
    ASSERT_FALSE(std::is_sorted(sorted.particles().id.begin(), sorted.particles().id.end()))
        << "the run never reordered";
    const ParticleArrays a = by_id(plain.particles()), b = by_id(sorted.particles());
    const double gap = largest_gap(a, b);
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", gap);
    RecordProperty(with_group ? "gap_with_group_m" : "gap_m", text);
    EXPECT_LT(gap, 1e-9) << "with group " << with_group;
    EXPECT_GT(plain.contact_count(), 80u) << "the lowest layers must have landed (about 100 contacts)";
    EXPECT_EQ(plain.contact_count(), sorted.contact_count());
  }
}

TEST(SpatialOrder, SameSeedAndThreadsRepeatBitForBit) {
  const Scene s = falling_lattice(5);
  Simulation a = make(s, 100, 2, false), b = make(s, 100, 2, false);
  a.prepare();
  b.prepare();
  a.run(2000);
  b.run(2000);
  EXPECT_TRUE(identical(a.particles(), b.particles()));
}

// A restart holds the particles in id order with the springs and the order they were summed in;
// the continued run must equal the uninterrupted one bit for bit, across later reorders.
TEST(SpatialOrder, RestartContinuesExactly) {
  for (const bool with_group : {false, true}) {
    const Scene s = falling_lattice(9);
    Simulation whole = make(s, 100, 1, with_group);
    whole.prepare();
    whole.run(2050);
    Scene saved = s;
    saved.particles = by_id(whole.particles());
    std::fill(saved.particles.group.begin(), saved.particles.group.end(), -1);  // groups are the scene's
    for (std::size_t w = 0; w < saved.walls.size(); ++w) saved.walls[w].point = whole.walls()[w].point;
    Simulation continued = make(saved, 100, 1, with_group);
    continued.restore_contact_history(whole.contact_history());
    continued.resume_from(whole.time(), whole.steps_done());
    continued.prepare();
    whole.run(1000);
    continued.run(1000);
    EXPECT_TRUE(identical(whole.particles(), continued.particles())) << "with group " << with_group;
  }
}

}  // namespace
}  // namespace liqdem
