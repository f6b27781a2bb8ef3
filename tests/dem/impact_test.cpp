// Binary impact of two equal spheres against the closed form of the no-tension linear
// spring-dashpot (core/contact/ContactLaw.hpp: spring_dashpot_impact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/integration/Simulation.hpp"

namespace liqdem {
namespace {

struct ImpactResult {
  double restitution;
  double duration;
};

ContactParameters direct_contact(double kn, double zeta) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kn;
  c.shear_stiffness = 0.5 * kn;
  c.damping_ratio = zeta;
  c.friction = 0.0;
  return c;
}

// Spheres touch at t = 0 and approach at v0; returns the rebound and the force-zero time, the
// latter interpolated linearly between the two steps where k x + c x' changes sign.
ImpactResult impact(double zeta, int steps_per_contact) {
  const double r = 1e-3, rho = 2650, kn = 1e4, v0 = 0.1;
  ParticleArrays p;
  p.add(Vec3(0, 0, 0), r, rho, Vec3(0.5 * v0, 0, 0));
  p.add(Vec3(2 * r, 0, 0), r, rho, Vec3(-0.5 * v0, 0, 0));
  const double meff = 0.5 * p.mass[0];
  const double omega = std::sqrt(kn / meff);
  const ImpactSolution exact = spring_dashpot_impact(zeta);
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  s.time_step = exact.duration_omega / omega / steps_per_contact;
  Domain d{Vec3(-1, -1, -1), Vec3(1, 1, 1), false};
  Simulation sim(d, std::move(p), direct_contact(kn, zeta), {}, s);
  const double cn = 2 * zeta * std::sqrt(meff * kn);
  auto force = [&] {
    const ParticleArrays& q = sim.particles();
    const double overlap = 2 * r - (q.position[1].x() - q.position[0].x());
    const double closing = q.velocity[0].x() - q.velocity[1].x();
    return kn * overlap + cn * closing;
  };
  double t_prev = 0, f_prev = force(), duration = -1;
  for (int n = 0; n < 10 * steps_per_contact; ++n) {
    sim.step();
    const double f = force();
    if (duration < 0 && f <= 0) duration = t_prev + (sim.time() - t_prev) * f_prev / (f_prev - f);
    t_prev = sim.time();
    f_prev = f;
  }
  const ParticleArrays& q = sim.particles();
  return {(q.velocity[1].x() - q.velocity[0].x()) / v0, duration * omega};
}

TEST(Impact, ClosedFormWithoutDampingIsHalfPeriod) {
  const ImpactSolution e = spring_dashpot_impact(0.0);
  EXPECT_DOUBLE_EQ(e.restitution, 1.0);
  EXPECT_NEAR(e.duration_omega, M_PI, 1e-14);
}

TEST(Impact, RestitutionRoundTripsThroughDampingRatio) {
  for (double e : {0.2, 0.3, 0.5, 0.8, 0.99, 1.0}) {
    const double zeta = ContactParameters::damping_ratio_for_restitution(e);
    EXPECT_NEAR(spring_dashpot_impact(zeta).restitution, e, 1e-12) << "e = " << e;
  }
}

TEST(Impact, RestitutionBelowTheCriticalDampingReboundIsRefused) {
  EXPECT_NEAR(spring_dashpot_impact(1.0 - 1e-12).restitution, std::exp(-2.0), 1e-6);
  try {
    ContactParameters::damping_ratio_for_restitution(0.1);
    FAIL() << "restitution 0.1 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restitution must lie in (0.135"), std::string::npos)
        << e.what();
  }
}

// Velocity Verlet with the predicted-velocity dashpot is second order, so the error at 50 steps
// per contact is (pi/50)^2 / 12 ~ 3e-4 times an O(1) constant: 1e-3 is the bound.
TEST(Impact, RestitutionAndDurationConvergeToClosedForm) {
  const double zeta = ContactParameters::damping_ratio_for_restitution(0.5);
  const ImpactSolution exact = spring_dashpot_impact(zeta);
  std::printf("steps/contact  restitution err  duration err\n");
  double previous = 1;
  for (int steps : {12, 25, 50, 100, 200}) {
    const ImpactResult got = impact(zeta, steps);
    const double err_e = std::abs(got.restitution - exact.restitution) / exact.restitution;
    const double err_t = std::abs(got.duration - exact.duration_omega) / exact.duration_omega;
    std::printf("%13d  %15.3e  %12.3e\n", steps, err_e, err_t);
    if (steps >= 50) {
      EXPECT_LE(err_e, 1e-3) << steps << " steps per contact";
      EXPECT_LE(err_t, 1e-3) << steps << " steps per contact";
    }
    const double err = std::max(err_e, err_t);
    if (steps > 12) {
      const double order = std::log2(previous / err);
      EXPECT_GT(order, 1.8) << "observed order at " << steps << " steps per contact";
    }
    previous = err;
  }
}

}  // namespace
}  // namespace liqdem
