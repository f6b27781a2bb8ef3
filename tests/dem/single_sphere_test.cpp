// One sphere on a frictional floor: static overlap under gravity, and sliding to rolling.
#include <gtest/gtest.h>

#include <cmath>

#include "core/integration/Simulation.hpp"

namespace liqdem {
namespace {

constexpr double kR = 1e-3, kRho = 2650, kKn = 1e4, kG = 9.81;

Simulation sphere_on_floor(double zeta, double mu, const Vec3& v0, double height) {
  ParticleArrays p;
  p.add(Vec3(0, 0, height), kR, kRho, v0);
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kKn;
  c.shear_stiffness = 0.8 * kKn;
  c.damping_ratio = zeta;
  c.friction = mu;
  c.wall_friction = mu;
  SimulationSettings s;
  s.gravity = Vec3(0, 0, -kG);
  s.threads = 1;
  std::vector<PlaneWall> walls{PlaneWall("base", Vec3::Zero(), Vec3::UnitZ())};
  return Simulation(Domain{Vec3(-1, -1, 0), Vec3(1, 1, 1), false}, std::move(p), c,
                    std::move(walls), s);
}

// At rest the spring carries the weight exactly: overlap = m g / kn. The residual after 400
// damped periods is far below 1e-6 (decay e^{-zeta w t}), so 1e-6 tests the force balance.
TEST(SingleSphere, StaticOverlapIsWeightOverStiffness) {
  Simulation sim = sphere_on_floor(0.3, 0.5, Vec3::Zero(), kR);
  const double m = sim.particles().mass[0];
  const double period = 2 * M_PI * std::sqrt(m / kKn);
  sim.run(static_cast<long long>(400 * period / sim.time_step()));
  const double overlap = kR - sim.particles().position[0].z();
  EXPECT_NEAR(overlap / (m * kG / kKn), 1.0, 1e-6);
}

// Coulomb friction slows the centre and spins the sphere until the contact point stops
// slipping: v = v0 - mu g t, w r = (5/2) mu g t, so rolling starts at v = 5/7 v0 (I = 2/5 m r^2).
// Tangential spring oscillations after the transition are damped; 1% is the bound.
TEST(SingleSphere, SlidingSphereRollsAtFiveSeventhsOfItsSpeed) {
  const double v0 = 0.05, mu = 0.3;
  Simulation settle = sphere_on_floor(0.3, mu, Vec3::Zero(), kR);
  settle.run(20000);
  ParticleArrays p = settle.particles();
  p.velocity[0] = Vec3(v0, 0, 0);
  p.angular_velocity[0].setZero();
  Simulation sim = sphere_on_floor(0.3, mu, Vec3::Zero(), kR);
  sim.particles() = p;
  const double slip_time = 2.0 / 7.0 * v0 / (mu * kG);
  sim.run(static_cast<long long>(3 * slip_time / sim.time_step()));
  const ParticleArrays& q = sim.particles();
  EXPECT_NEAR(q.velocity[0].x() / v0, 5.0 / 7.0, 0.01 * 5.0 / 7.0);
  // Rolling without slip: the contact point is at rest.
  EXPECT_NEAR(q.velocity[0].x() - q.angular_velocity[0].y() * kR, 0.0, 1e-3 * v0);
}

}  // namespace
}  // namespace liqdem
