#include "core/water/CouplingInterval.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "core/water/PoreWaterCoupling.hpp"

using namespace liqdem;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
const Vec3 gravity(0.0, 0.0, -9.81);

PoreWaterGrid closed_box_grid(const Domain& d, double Ew, double k) {
  WaterParameters w;
  w.bulk_modulus = Ew;
  w.permeability = k;
  w.unit_weight = 9810.0;
  return PoreWaterGrid(d, 0.25, w);
}

Domain unit_box() {
  Domain d;
  d.hi = Vec3(1, 1, 1);
  d.periodic_x = true;
  return d;
}

// 120 spheres of radius 0.04 m scattered over the box, each with its own velocity.
ParticleArrays scattered(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 0.9), v(-0.5, 0.5);
  ParticleArrays p;
  for (int i = 0; i < 120; ++i) {
    p.add(Vec3(u(rng), u(rng), u(rng)), 0.04, 2650.0);
    p.velocity.back() = Vec3(v(rng), v(rng), v(rng));
  }
  return p;
}

// The step loop's part for the water: drift by dt, then the model's forces.
void drift_and_couple(PoreWaterCoupling& model, ParticleArrays& p, const Domain& d, double dt) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position[i] += dt * p.velocity[i];
    p.force[i].setZero();
  }
  StepContext ctx{p, d, gravity, 0.0, dt, 1};
  model.add_forces(ctx);
}

}  // namespace

TEST(CouplingInterval, AutomaticKeepsTheWaterModeWithinAQuarterOfItsLimit) {
  using L = CouplingIntervalLimits;
  // omega_w dt = 1/8: 4 steps reach omega_w T = 0.5 exactly.
  EXPECT_EQ(automatic_coupling_interval(0.125, 1.0, kInfinity), 4);
  EXPECT_EQ(automatic_coupling_interval(0.0, 1.0, kInfinity), L::kAutomaticMax);  // no water stiffness
  EXPECT_EQ(automatic_coupling_interval(0.01, 1.0, kInfinity), L::kAutomaticMax);
  EXPECT_EQ(automatic_coupling_interval(1.0, 1.0, kInfinity), 1);  // stiffer than the interval can hold
  EXPECT_EQ(automatic_coupling_interval(0.0, 1.0, 3.5), 3);        // an explicit update's span
  EXPECT_EQ(automatic_coupling_interval(0.0, 1.0, 0.1), 1);
}

TEST(CouplingInterval, AGivenIntervalBeyondTheStableLimitIsRefusedNamingIt) {
  EXPECT_NO_THROW(check_coupling_interval(8, 0.25, 1.0, "water.coupling_interval"));  // omega_w T = 2
  EXPECT_NO_THROW(check_coupling_interval(1, 10.0, 1.0, "water.coupling_interval"));  // the DEM step's concern
  try {
    check_coupling_interval(9, 0.25, 1.0, "water.coupling_interval");
    FAIL() << "9 steps at omega_w dt = 1/4 exceed omega_w T = 2";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("water.coupling_interval = 9"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 8 steps"), std::string::npos) << m;
  }
  EXPECT_THROW(check_coupling_interval(0, 0.25, 1.0, "water.coupling_interval"), std::invalid_argument);
}

TEST(CouplingInterval, TheWaterActsOnceAnIntervalWithItsWholeImpulse) {
  // Still water over resting grains: the buoyancy each step when coupled every step; with an
  // interval of 4, nothing on three steps and four times that on the fourth.
  const Domain d = unit_box();
  ParticleArrays every = scattered(3);
  for (Vec3& v : every.velocity) v.setZero();
  ParticleArrays held = every;
  PoreWaterCoupling each(closed_box_grid(d, 1e6, 1e-3)), once(closed_box_grid(d, 1e6, 1e-3));
  each.set_coupling_interval(1);
  once.set_coupling_interval(4);
  const double dt = 1e-4;
  drift_and_couple(each, every, d, dt);  // both take the current pore volumes as reference
  drift_and_couple(once, held, d, dt);
  for (int s = 1; s <= 8; ++s) {
    const bool acts = s % 4 == 0;
    EXPECT_EQ(once.adds_forces_this_step(), acts) << "step " << s;
    drift_and_couple(each, every, d, dt);
    drift_and_couple(once, held, d, dt);
    EXPECT_EQ(once.coupling_interval(), 4);
    for (std::size_t i = 0; i < held.size(); ++i) {
      const Vec3 expected = acts ? Vec3(4.0 * every.force[i]) : Vec3::Zero();
      // Buoyancy of still water: the same volumes, so the same force to round-off.
      EXPECT_NEAR((held.force[i] - expected).norm(), 0.0, 1e-12 * every.force[i].norm()) << "step " << s;
    }
  }
}

TEST(CouplingInterval, PoreVolumesFollowThePositionsAndWaterIsConserved) {
  // Grains moving through a closed box with flowing water (implicit, Ew 2.2e7 Pa, k 1e-2 m/s):
  // coupled every 5 steps, the pore volumes at each update are the every-step run's (they depend on
  // the positions alone, and both runs move the grains alike), and no water is made or lost.
  const Domain d = unit_box();
  ParticleArrays a = scattered(11), b = a;
  PoreWaterCoupling each(closed_box_grid(d, 2.2e7, 1e-2)), every5(closed_box_grid(d, 2.2e7, 1e-2));
  each.set_coupling_interval(1);
  every5.set_coupling_interval(5);
  const double dt = 1e-4;  // omega_w 5 dt = 1.7: within the limit of 2
  for (int s = 0; s <= 40; ++s) {
    drift_and_couple(each, a, d, dt);
    drift_and_couple(every5, b, d, dt);
    if (s == 0 || s % 5 != 0) continue;
    const PoreWaterGrid& g1 = each.grid();
    const PoreWaterGrid& g5 = every5.grid();
    for (std::size_t c = 0; c < g1.cells().cell_count(); ++c)
      ASSERT_EQ(g5.pore_volume(c), g1.pore_volume(c)) << "cell " << c << " after step " << s;
  }
  double solid = 0.0;  // the scale a round-off residual is measured against
  for (std::size_t i = 0; i < a.size(); ++i) solid += a.volume(i);
  EXPECT_LT(std::abs(every5.grid().balance().residual()), 1e-12 * solid);
  EXPECT_LT(std::abs(each.grid().balance().residual()), 1e-12 * solid);
}

TEST(CouplingInterval, ClosingAnIntervalBringsTheWaterToThePositions) {
  const Domain d = unit_box();
  ParticleArrays p = scattered(5);
  PoreWaterCoupling model(closed_box_grid(d, 1e6, 1e-3));
  model.set_coupling_interval(5);
  const double dt = 2e-4;
  for (int s = 0; s < 4; ++s) drift_and_couple(model, p, d, dt);  // the reference, then 3 of 5 steps
  PoreWaterGrid fresh = closed_box_grid(d, 1e6, 1e-3);
  fresh.reset_pore_volume(p);
  std::size_t behind = 0;
  for (std::size_t c = 0; c < fresh.cells().cell_count(); ++c) behind += model.grid().pore_volume(c) != fresh.pore_volume(c);
  EXPECT_GT(behind, 0u) << "mid-interval, the water still holds the last update's volumes";
  model.close_interval(p);
  for (std::size_t c = 0; c < fresh.cells().cell_count(); ++c) EXPECT_EQ(model.grid().pore_volume(c), fresh.pore_volume(c));
  EXPECT_EQ(model.coupling_interval(), 0) << "the next step chooses again";
}

TEST(CouplingInterval, ARequestedIntervalTooLongForTheWaterIsRefusedAtTheFirstStep) {
  // Real water (2.2 GPa) in cells a grain fills well: omega_w dt is large, so 50 steps cannot hold.
  const Domain d = unit_box();
  ParticleArrays p;
  p.add(Vec3(0.5, 0.5, 0.5), 0.1, 2650.0);
  PoreWaterCoupling model(closed_box_grid(d, 2.2e9, 0.0));
  model.set_coupling_interval(50);
  drift_and_couple(model, p, d, 1e-4);  // the reference volumes
  EXPECT_GT(model.undrained_frequency(p) * 1e-4 * 50, CouplingIntervalLimits::kStablePhase);
  try {
    drift_and_couple(model, p, d, 1e-4);
    FAIL() << "expected the interval to be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("water.coupling_interval = 50"), std::string::npos) << e.what();
  }
}

TEST(CouplingInterval, TheGrainsCarryWaterByTheirMeanVelocityOverTheInterval) {
  // A grain straddling a face moves out and back within one interval of 4 steps (k = 0, water
  // carried with the skeleton): its net displacement, so its carried water, is zero and the
  // pressures come back to zero. Its velocity at the update is -v, which would carry
  // 1.5 pi r^2 v 4 dt = 1.5e-6 m^3 across, about 100 Pa in these cells.
  const Domain d = unit_box();
  ParticleArrays p;
  p.add(Vec3(0.5, 0.4, 0.4), 0.04, 2650.0);
  PoreWaterGrid grid = closed_box_grid(d, 1e6, 0.0);
  grid.set_transport(WaterTransport::WithSkeleton);
  PoreWaterCoupling model(std::move(grid));
  model.set_coupling_interval(4);
  const double dt = 1e-4;
  drift_and_couple(model, p, d, dt);  // the reference volumes
  for (double sign : {1.0, -1.0, -1.0, 1.0}) {
    p.velocity[0] = Vec3(0.5 * sign, 0, 0);
    drift_and_couple(model, p, d, dt);
  }
  ASSERT_EQ(model.adds_forces_this_step(), false) << "the next interval has started";
  double largest = 0.0;
  for (double P : model.grid().pressures()) largest = std::max(largest, std::abs(P));
  EXPECT_LT(largest, 1e-7) << "Pa; the round trip leaves the positions equal to about one ulp";
}
