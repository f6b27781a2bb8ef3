// Many-particle properties: energy conservation, neighbour search against brute force, periodic
// contacts, reproducibility, the stable time step, rigid groups and radius generation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/geometry/LogNormalRadii.hpp"
#include "core/integration/Simulation.hpp"
#include "core/verification/ContactCases.hpp"

namespace liqdem {
namespace {

using verification::random_gas;

ContactParameters elastic(double mu) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 1e4;
  c.shear_stiffness = 0.8e4;
  c.damping_ratio = 0;
  c.friction = mu;
  c.wall_friction = mu;
  return c;
}

std::vector<PlaneWall> box_walls(const Vec3& lo, const Vec3& hi, bool x_walls) {
  std::vector<PlaneWall> w;
  if (x_walls) {
    w.emplace_back("x_lo", lo, Vec3::UnitX());
    w.emplace_back("x_hi", hi, -Vec3::UnitX());
  }
  w.emplace_back("y_lo", lo, Vec3::UnitY());
  w.emplace_back("y_hi", hi, -Vec3::UnitY());
  w.emplace_back("z_lo", lo, Vec3::UnitZ());
  w.emplace_back("z_hi", hi, -Vec3::UnitZ());
  return w;
}

// Undamped frictionless collisions conserve energy; velocity Verlet is time-reversible, so each
// collision's O(dt^2) error has no preferred sign and the total wanders without secular drift.
// At a quarter of the stable limit (~20 steps per contact of the stiffest pair) the measured
// excursion over 1e5 steps and ~10^4 collisions is ~5e-5, inside the energy_drift case's tolerance of 1e-4; at half the
// limit it is ~3e-4, which is why this test fixes the step. The scene is
// core/verification/ContactCases.hpp's energy_drift, which `liqdem verify` sweeps.
TEST(Assembly, UndampedFrictionlessEnergyIsConserved) {
  const verification::EnergyDrift drift = verification::energy_drift(0.25, 100000);
  EXPECT_LE(drift.worst, 1e-4);
  EXPECT_GT(drift.builds, 10u) << "particles must have moved and collided";
}

std::set<std::pair<std::size_t, std::size_t>> brute_force_contacts(const ParticleArrays& p,
                                                                   const Domain& d) {
  std::set<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 dx = p.position[j] - p.position[i];
      dx.x() = d.min_image_dx(dx.x());
      const double rs = p.radius[i] + p.radius[j];
      if (dx.squaredNorm() < rs * rs) pairs.insert({i, j});
    }
  return pairs;
}

// A dense periodic cloud is stepped so that lists are rebuilt with particles wrapped across x;
// the touching pairs the list holds must be exactly the brute-force minimum-image set.
TEST(Assembly, NeighbourSearchFindsExactlyTheBruteForceContacts) {
  const Vec3 lo(0, 0, 0), hi(0.012, 0.012, 0.012);
  Domain d{lo, hi, true};
  SimulationSettings s;
  s.gravity = Vec3(0, 0, -9.81);
  s.threads = 2;
  ParticleArrays p = random_gas(8, lo, hi, 0.8e-3, 0.5, 3);
  for (Vec3& v : p.velocity) v.x() += 0.4;  // drift through the periodic face
  Simulation sim(d, std::move(p), elastic(0.5), box_walls(lo, hi, false), s);
  sim.prepare();
  for (int round = 0; round < 5; ++round) {
    sim.run(400);
    std::set<std::pair<std::size_t, std::size_t>> listed;
    const NeighbourList& nl = sim.neighbours();
    const ParticleArrays& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
        const std::size_t j = nl.neighbour[k];
        Vec3 dx = q.position[j] - q.position[i];
        dx.x() += nl.image[k] * d.length_x();
        const double rs = q.radius[i] + q.radius[j];
        if (dx.squaredNorm() < rs * rs) listed.insert({i, j});
      }
    const auto exact = brute_force_contacts(q, d);
    EXPECT_GT(exact.size(), 15u) << "the cloud must be dense enough to test anything";
    EXPECT_EQ(listed, exact) << "round " << round;
  }
}

// The list is built in per-thread blocks joined in order, so any thread count must give the same
// list and carry the same shear springs over; 3 threads leave blocks of unequal length.
TEST(Assembly, NeighbourListIsTheSameOnAnyThreadCount) {
  const Vec3 lo(0, 0, 0), hi(0.012, 0.012, 0.012);
  const Domain d{lo, hi, true};
  ParticleArrays p = random_gas(10, lo, hi, 0.8e-3, 0.0, 5);
  NeighbourList serial(0.3e-3), threaded(0.3e-3);
  serial.build(p, d, 1);
  threaded.build(p, d, 3);
  ASSERT_GT(serial.pair_count(), 1000u) << "the cloud must be dense enough to test anything";
  for (std::size_t k = 0; k < serial.pair_count(); ++k)
    serial.shear[k] = threaded.shear[k] = Vec3(k, 1, 2);
  for (std::size_t i = 0; i < p.size(); ++i)  // some pairs leave, others enter
    p.position[i] += 0.3e-3 * Vec3(std::sin(1.0 * i), std::cos(1.0 * i), std::sin(2.0 * i));
  const std::vector<std::uint32_t> before = serial.neighbour;
  serial.build(p, d, 1);
  threaded.build(p, d, 3);
  EXPECT_EQ(serial.first, threaded.first);
  EXPECT_EQ(serial.neighbour, threaded.neighbour);
  EXPECT_EQ(serial.image, threaded.image);
  EXPECT_EQ(serial.shear, threaded.shear);
  EXPECT_NE(serial.neighbour, before) << "the moves must change the list";
  EXPECT_TRUE(std::any_of(serial.shear.begin(), serial.shear.end(),
                          [](const Vec3& s) { return s.squaredNorm() > 0; }))
      << "history must have been carried over";
}

// Two spheres straddling the periodic x face touch through it and push each other apart
// along x, exactly as they would inside the box.
TEST(Assembly, SpheresTouchAcrossThePeriodicFace) {
  const double r = 1e-3, L = 0.02;
  ParticleArrays p;
  p.add(Vec3(0.2 * r, 0.01, 0.01), r, 2650);
  p.add(Vec3(L - 1.7 * r, 0.01, 0.01), r, 2650);  // gap through the face: 1.9 r < 2 r
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  Simulation sim(Domain{Vec3::Zero(), Vec3::Constant(L), true}, std::move(p), elastic(0.5), {}, s);
  sim.prepare();  // lists pairs and evaluates the starting forces
  const ParticleArrays& q = sim.particles();
  const double expected = 1e4 * 0.1 * r;  // kn x overlap
  EXPECT_NEAR(q.force[0].x(), expected, 1e-9 * expected);
  EXPECT_NEAR(q.force[1].x(), -expected, 1e-9 * expected);
  EXPECT_EQ(sim.contact_count(), 1u);
  sim.run(2000);
  EXPECT_GT(sim.particles().velocity[0].x(), 0);
  EXPECT_LT(sim.particles().velocity[1].x(), 0);
}

// 13^3 = 2197 particles: enough that the step loops really run on two threads.
Simulation settling_gas(int threads) {
  const Vec3 lo(0, 0, 0), hi(0.024, 0.024, 0.03);
  SimulationSettings s;
  s.threads = threads;
  ContactParameters c = elastic(0.5);
  c.damping_ratio = 0.2;
  Simulation sim(Domain{lo, hi, true}, random_gas(13, lo, hi, 0.8e-3, 0.1, 11), c,
                 box_walls(lo, hi, false), s);
  sim.prepare();
  return sim;
}

std::vector<Vec3> settle_positions(int threads) {
  Simulation sim = settling_gas(threads);
  sim.run(1000);
  EXPECT_EQ(sim.threads(), threads);
  return sim.particles().position;
}

TEST(Assembly, RunsAreReproducibleBitForBitForAGivenThreadCount) {
  for (int threads : {1, 2}) EXPECT_EQ(settle_positions(threads), settle_positions(threads));
}

// run(n) keeps its threads in one parallel region between list rebuilds; step by step must give
// the same bits, rebuilds included.
TEST(Assembly, SteppingOneAtATimeEqualsOneRunBitForBit) {
  Simulation stepped = settling_gas(2);
  for (int s = 0; s < 1000; ++s) stepped.step();
  EXPECT_GE(stepped.neighbours().builds(), 2u);  // the first build and at least one rebuild
  EXPECT_EQ(stepped.particles().position, settle_positions(2));
}

// A drag on every grain, -c m v, that may say it cannot run inside the step's parallel region.
class Drag : public StepModel {
 public:
  explicit Drag(bool inside) : inside_(inside) {}
  std::string name() const override { return "drag"; }
  StepPhase phase() const override { return StepPhase::Body; }
  bool runs_inside_parallel_region() const override { return inside_; }
  void add_forces(StepContext& ctx) override {
    ParticleArrays& p = ctx.particles;
    for (std::size_t i = 0; i < p.size(); ++i) p.force[i] -= 20.0 * p.mass[i] * p.velocity[i];
  }

 private:
  bool inside_;
};

// With a rigid group and a model, run(n) keeps one parallel region when the model may run inside
// it; a model that may not makes every step open its own regions. Both must give the same bits.
TEST(Assembly, GroupsAndModelsInsideOneRegionEqualStepsInTheirOwnRegions) {
  const auto settle = [](bool inside) {
    Simulation sim = settling_gas(2);
    RigidGroup lid;
    lid.name = "lid";
    for (std::uint32_t i = 0; i < 100; ++i) lid.members.push_back(i);
    lid.prescribed_velocity[0] = [](double t) { return 0.05 * std::sin(300 * t); };
    sim.add_group(lid);
    sim.add_model(std::make_unique<Drag>(inside));
    sim.prepare();
    sim.run(600);
    EXPECT_EQ(sim.threads(), 2);
    return std::make_pair(sim.particles().position, sim.neighbours().builds());
  };
  const auto fused = settle(true), stepped = settle(false);
  EXPECT_GE(fused.second, 2u);  // a rebuild inside the run
  EXPECT_EQ(fused, stepped);
}

// A model that fails mid-run (as the pore water does when a cell has no pore volume left) makes
// run() throw its exception, on one thread and on two, inside the fused region or not: an
// exception escaping an OpenMP region would terminate the process (a daemon and its jobs).
TEST(Assembly, AModelsExceptionInsideTheRunLeavesRunAsThatException) {
  struct FailsAtStep : StepModel {
    FailsAtStep(bool inside, int step) : inside_(inside), step_(step) {}
    std::string name() const override { return "fails"; }
    StepPhase phase() const override { return StepPhase::Body; }
    bool runs_inside_parallel_region() const override { return inside_; }
    void add_forces(StepContext&) override {
      if (++calls_ == step_) throw std::runtime_error("no pore volume left");
    }
    bool inside_;
    int step_, calls_ = 0;
  };
  for (int threads : {1, 2})
    for (bool inside : {true, false}) {
      Simulation sim = settling_gas(threads);
      RigidGroup lid;
      lid.name = "lid";
      for (std::uint32_t i = 0; i < 100; ++i) lid.members.push_back(i);
      sim.add_group(lid);
      sim.add_model(std::make_unique<FailsAtStep>(inside, 50));
      sim.prepare();
      try {
        sim.run(600);
        ADD_FAILURE() << "run(600) returned; threads " << threads << ", inside " << inside;
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "no pore volume left");
      }
      EXPECT_EQ(sim.steps_done(), 49) << "threads " << threads << ", inside " << inside;
      // The failed step is half done (forces of some models added, others not): no more steps.
      EXPECT_THROW(sim.run(1), std::logic_error);
      EXPECT_EQ(sim.steps_done(), 49);
    }
}

// The same for a group's prescribed velocity, which the step's serial bookkeeping calls.
TEST(Assembly, APrescribedVelocitysExceptionLeavesRunAsThatException) {
  for (int threads : {1, 2}) {
    Simulation sim = settling_gas(threads);
    RigidGroup lid;
    lid.name = "lid";
    for (std::uint32_t i = 0; i < 100; ++i) lid.members.push_back(i);
    const double fails_after = 20.5 * sim.time_step();  // inside step 21, which does not finish
    lid.prescribed_velocity[2] = [fails_after](double t) {
      if (t > fails_after) throw std::runtime_error("velocity history ends");
      return 0.0;
    };
    sim.add_group(lid);
    sim.prepare();
    try {
      sim.run(600);
      ADD_FAILURE() << "run(600) returned; threads " << threads;
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "velocity history ends");
    }
    EXPECT_EQ(sim.steps_done(), 20) << "threads " << threads;
    EXPECT_THROW(sim.run(1), std::logic_error);
  }
}

// Models run by phase, and within a phase in the order added; a removed one no longer acts.
TEST(Assembly, ModelsRunByPhaseAndAreRemovedByHandle) {
  struct Named : StepModel {
    Named(std::string n, StepPhase p) : name_(std::move(n)), phase_(p) {}
    std::string name() const override { return name_; }
    StepPhase phase() const override { return phase_; }
    void add_forces(StepContext&) override {}
    std::string name_;
    StepPhase phase_;
  };
  const Vec3 lo(0, 0, 0), hi(0.01, 0.01, 0.01);
  Simulation sim(Domain{lo, hi, false}, random_gas(3, lo, hi, 1e-3, 0.0, 1), elastic(0.5), {}, SimulationSettings{});
  const ModelHandle boundary = sim.add_model(std::make_unique<Named>("boundary", StepPhase::BoundaryLoad));
  sim.add_model(std::make_unique<Named>("water on boundary", StepPhase::WaterOnBoundary));
  sim.add_model(std::make_unique<Named>("water", StepPhase::PoreWater));
  sim.add_model(std::make_unique<Named>("second boundary", StepPhase::BoundaryLoad));
  std::vector<std::string> order;
  for (const auto& m : sim.models()) order.push_back(m->name());
  EXPECT_EQ(order, (std::vector<std::string>{"water", "boundary", "second boundary", "water on boundary"}));
  sim.prepare();
  sim.remove_model(boundary);
  EXPECT_FALSE(sim.prepared());
  EXPECT_THROW(sim.run(1), std::logic_error);
  EXPECT_THROW(sim.remove_model(boundary), std::invalid_argument);
  EXPECT_EQ(sim.models().size(), 3u);
  EXPECT_EQ(sim.models()[1]->name(), "second boundary");
}

TEST(Assembly, TimeStepAboveTheStableLimitIsRefusedNamingTheLimit) {
  const Vec3 lo(0, 0, 0), hi(0.01, 0.01, 0.01);
  Simulation sim(Domain{lo, hi, false}, random_gas(3, lo, hi, 1e-3, 0.0, 1), elastic(0.5), {},
                 SimulationSettings{});
  const double limit = sim.stable_time_step();
  sim.prepare();
  // The bound: 2 / sqrt((2 x 12 x k_c) / m_min) with k_c = max(kn, 3.5 ks) = 2.8e4 N/m.
  double m_min = *std::min_element(sim.particles().mass.begin(), sim.particles().mass.end());
  EXPECT_NEAR(limit, 2.0 / std::sqrt(24 * 2.8e4 / m_min), 1e-12 * limit);
  EXPECT_DOUBLE_EQ(sim.time_step(), 0.5 * limit);
  try {
    sim.set_time_step(1.5 * limit);
    FAIL() << "a step above the limit must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the stable limit"), std::string::npos);
  }
  sim.set_time_step(0.9 * limit);
  EXPECT_DOUBLE_EQ(sim.time_step(), 0.9 * limit);
}

// A free group falls as one body under gravity (no contacts): z = z0 - g t^2 / 2 for every
// member, to round-off, while a fixed group does not move and a prescribed one follows its law.
TEST(Assembly, RigidGroupsMoveAsOneBody) {
  ParticleArrays p;
  for (int i = 0; i < 3; ++i) p.add(Vec3(0.01 * i, 0, 0.5), 1e-3, 2650);
  for (int i = 0; i < 3; ++i) p.add(Vec3(0.01 * i, 0.1, 0.5), 1e-3, 2650);
  for (int i = 0; i < 3; ++i) p.add(Vec3(0.01 * i, 0.2, 0.5), 1e-3, 2650);
  SimulationSettings s;
  s.threads = 1;
  s.time_step = 1e-6;
  Simulation sim(Domain{Vec3(-1, -1, -1), Vec3(1, 1, 1), false}, std::move(p), elastic(0.5), {}, s);
  RigidGroup falling;
  falling.name = "falling";
  falling.members = {0, 1, 2};
  sim.add_group(falling);
  sim.add_group(RigidGroup::fixed("base", {3, 4, 5}));
  RigidGroup shaken;
  shaken.name = "plate";
  shaken.members = {6, 7, 8};
  shaken.prescribed_velocity = {[](double t) { return std::cos(100 * t); },
                                [](double) { return 0.0; }, [](double) { return 0.0; }};
  sim.add_group(shaken);
  sim.prepare();
  sim.run(1000);
  const double t = sim.time();
  const ParticleArrays& q = sim.particles();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(q.position[i].z(), 0.5 - 0.5 * 9.81 * t * t, 1e-12);
    EXPECT_EQ(q.position[3 + i], Vec3(0.01 * i, 0.1, 0.5));
    // Midpoint velocities integrate sin(100 t) / 100 to O(dt^2).
    EXPECT_NEAR(q.position[6 + i].x(), 0.01 * i + std::sin(100 * t) / 100, 1e-7);
  }
}

// Median and log-spread of a large sample against the distribution (standard errors of ~1e-3
// for 20,000 draws; 1% is several standard errors), the clip range, and seed reproducibility.
TEST(Assembly, LogNormalRadiiFollowTheirDistribution) {
  LogNormalRadii radii{1e-3, 0.25, 1e-4, 1e-2};  // clip far out: the sample is nearly untruncated
  std::vector<double> r = radii.draw(20000, 42);
  EXPECT_EQ(r, radii.draw(20000, 42));
  EXPECT_NE(r, radii.draw(20000, 43));
  std::vector<double> sorted = r;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  EXPECT_NEAR(sorted[sorted.size() / 2] / 1e-3, 1.0, 0.01);
  double mean = 0, var = 0;
  for (double x : r) mean += std::log(x);
  mean /= r.size();
  for (double x : r) var += (std::log(x) - mean) * (std::log(x) - mean);
  EXPECT_NEAR(std::sqrt(var / (r.size() - 1)), 0.25, 0.01);
  LogNormalRadii clipped{1e-3, 0.25, 0.6e-3, 1.6e-3};
  for (double x : clipped.draw(5000, 1)) {
    EXPECT_GE(x, 0.6e-3);
    EXPECT_LE(x, 1.6e-3);
  }
  EXPECT_THROW((LogNormalRadii{2e-3, 0.25, 0.6e-3, 1.6e-3}.check()), std::invalid_argument);
}

// The accepted share of unclipped draws (the far-out sample above) against accepted_fraction:
// 20,000 draws give a binomial standard error of about 1.6e-3 at 0.95, so 0.01 is six of them. A
// spread far wider than its clip range (found by the case fuzzer: the redraws never ended) is
// refused before drawing.
TEST(Assembly, LogNormalRadiiRefuseASpreadTheirClipRangeCannotHold) {
  const LogNormalRadii clipped{1e-3, 0.25, 0.6e-3, 1.6e-3};
  const std::vector<double> r = LogNormalRadii{1e-3, 0.25, 1e-6, 1}.draw(20000, 5);
  const double inside = static_cast<double>(std::count_if(r.begin(), r.end(), [&](double x) {
                          return x >= clipped.min && x <= clipped.max;
                        })) / static_cast<double>(r.size());
  EXPECT_NEAR(clipped.accepted_fraction(), inside, 0.01);
  EXPECT_DOUBLE_EQ((LogNormalRadii{1e-3, 0.0, 1e-3, 1e-3}.accepted_fraction()), 1.0);
  EXPECT_THROW((LogNormalRadii{1e-3, 3.3e17, 0.7e-3, 1.0015e-3}.draw(72, 5)), std::invalid_argument);
  EXPECT_THROW((LogNormalRadii{1e-3, 50, 0.9e-3, 1.1e-3}.check()), std::invalid_argument);
}

}  // namespace
}  // namespace liqdem
