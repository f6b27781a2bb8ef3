// A stage's own friction on the rigid y walls (SideWallFriction): a sphere pressed against a
// y wall and sliding along x decelerates at mu g while sliding, and not at all at mu = 0; the
// material's coefficient returns when the stage ends.
#include "core/stages/SideWallFriction.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace liqdem;

namespace {

// "Gravity" along -y presses the sphere on the y_lo wall; a base wall below carries nothing (the
// sphere is clear of it).
Simulation sliding_sphere(double material_wall_friction) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 1e4;
  c.shear_stiffness = 0.8e4;
  c.damping_ratio = 0.5;
  c.friction = 0.5;
  c.wall_friction = material_wall_friction;
  Domain d{Vec3::Zero(), Vec3(0.1, 0.01, 0.01), true};
  std::vector<PlaneWall> walls;
  walls.emplace_back("y_lo", Vec3::Zero(), Vec3::UnitY());
  walls.emplace_back("base", Vec3::Zero(), Vec3::UnitZ());
  ParticleArrays p;
  p.add(Vec3(0.05, 1e-3, 5e-3), 1e-3, 2650, Vec3(0.1, 0, 0));
  SimulationSettings s;
  s.gravity = Vec3(0, -9.81, 0);
  s.threads = 1;
  return Simulation(d, p, c, std::move(walls), s);
}

// The sphere's x speed after sliding for t. v0 = 0.1 m/s: at mu = 0.3 it would roll only after
// (2/7) v0 / (mu g) = 0.0097 s, so a t of 0.005 s keeps it sliding.
double speed_after(Simulation& sim, double t) {
  sim.prepare();
  const auto steps = static_cast<long long>(t / sim.time_step());
  sim.run(steps);
  return sim.particles().velocity[0].x();
}

}  // namespace

// While it slides, Coulomb friction takes mu m g from the sphere: dv = mu g t. The spring's
// first steps (the sphere settles on the wall from rest in y) and the rotation it starts cost a
// few per cent of dv at mu = 0.3: 5 %. At mu = 0 the wall exerts no tangential force: the speed
// stays to round-off.
TEST(SideWallFriction, TheStagesCoefficientActsOnTheYWallsAndTheMaterialsReturnsAfter) {
  const double t = 0.005, g = 9.81;
  {
    Simulation sim = sliding_sphere(0.3);
    EXPECT_NEAR(0.1 - speed_after(sim, t), 0.3 * g * t, 0.05 * 0.3 * g * t);
  }
  Simulation sim = sliding_sphere(0.3);
  {
    const SideWallFriction none(sim, 0.0);
    EXPECT_EQ(sim.walls()[0].friction, 0.0);
    EXPECT_FALSE(sim.walls()[1].friction);  // the base is not a y wall
    EXPECT_NEAR(speed_after(sim, t), 0.1, 1e-12);
  }
  EXPECT_FALSE(sim.walls()[0].friction);
  const double v = sim.particles().velocity[0].x();
  EXPECT_NEAR(v - speed_after(sim, t), 0.3 * g * t, 0.05 * 0.3 * g * t);
}
