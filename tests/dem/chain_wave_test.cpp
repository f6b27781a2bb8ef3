// A 1-D chain of spheres carries a long pulse at its lattice speed c = a sqrt(k / m); with
// stiffness from wave theory that speed is the material's P- (normal springs) or S-wave speed
// (shear springs, rotations held as in the 1-D theory).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/integration/Simulation.hpp"

namespace liqdem {
namespace {

constexpr double kR = 1e-3, kRho = 2650, kE = 1e8, kNu = 0.25;
constexpr int kN = 400, kStationA = 100, kStationB = 300;

struct ChainRun {
  double measured_speed;
  double chain_speed;  // a sqrt(k / m) from the springs actually used
};

// Time of the velocity peak at a station, refined by a parabola through the three samples
// around the largest one.
struct PeakClock {
  double best = -1, t_best = 0, v_before = 0, v_after = 0, v_prev = 0;
  bool waiting_after = false;
  void sample(double t, double v) {
    if (waiting_after) {
      v_after = v;
      waiting_after = false;
    }
    if (v > best) {
      best = v;
      t_best = t;
      v_before = v_prev;
      waiting_after = true;
    }
    v_prev = v;
  }
  double peak_time(double dt) const {
    const double curvature = v_before - 2 * best + v_after;
    return t_best + 0.5 * dt * (v_before - v_after) / curvature;
  }
};

ChainRun run_chain(int axis) {
  const double overlap0 = 1e-4 * kR;  // a slight precompression keeps every contact closed
  const double a = 2 * kR - overlap0;
  ParticleArrays p;
  for (int i = 0; i < kN; ++i) p.add(Vec3(i * a, 0, 0), kR, kRho);
  for (double& inv_i : p.inv_inertia) inv_i = 0;  // 1-D theory: no rotation
  ContactParameters c;
  c.source = StiffnessSource::WaveTheory;
  c.young_modulus = kE;
  c.poisson_ratio = kNu;
  c.damping_ratio = 0;
  c.friction = 1e6;  // no slip: the pulse must be carried by the springs alone
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  Simulation sim(Domain{Vec3(-1, -1, -1), Vec3(1, 1, 1), false}, std::move(p), c, {}, s);

  const double m = sim.particles().mass[0];
  const double kn = sim.contact_law().normal_stiffness(0, 1);
  const double k = axis == 0 ? kn : sim.contact_law().shear_ratio() * kn;
  const double omega = std::sqrt(k / m);
  // A smooth velocity pulse 80 / omega long: its dominant wavelength spans ~80 particles, so
  // lattice dispersion slows it by < 0.1%.
  const double T = 80 / omega, amplitude = 1e-3 * overlap0 * omega;
  RigidGroup driver;
  driver.name = "driver";
  driver.members = {0};
  for (int d = 0; d < 3; ++d) driver.prescribed_velocity[d] = [](double) { return 0.0; };
  driver.prescribed_velocity[axis] = [=](double t) {
    return t < T ? 0.5 * amplitude * (1 - std::cos(2 * M_PI * t / T)) : 0.0;
  };
  sim.add_group(driver);
  sim.add_group(RigidGroup::fixed("far end", {kN - 1}));

  PeakClock at_a, at_b;
  const double t_end = (kStationB + 70) / omega;
  const double dt = sim.time_step();
  while (sim.time() < t_end) {
    sim.step();
    at_a.sample(sim.time(), sim.particles().velocity[kStationA][axis]);
    at_b.sample(sim.time(), sim.particles().velocity[kStationB][axis]);
  }
  const double travel = (kStationB - kStationA) * a;
  return {travel / (at_b.peak_time(dt) - at_a.peak_time(dt)), a * omega};
}

// 2% is the bound. The lattice speed itself differs from the material speed only by the
// precompression (a = 2r - overlap, 5e-5 relative) and dispersion (< 1e-3).
TEST(ChainWave, PulseTravelsAtTheChainSpeedAndThePWaveSpeed) {
  const ChainRun run = run_chain(0);
  const double vp = std::sqrt(kE / kRho);
  std::printf("P: measured %.4f m/s, chain %.4f m/s, material %.4f m/s\n", run.measured_speed,
              run.chain_speed, vp);
  EXPECT_NEAR(run.measured_speed / run.chain_speed, 1.0, 0.02);
  EXPECT_NEAR(run.measured_speed / vp, 1.0, 0.02);
}

TEST(ChainWave, TransversePulseTravelsAtTheSWaveSpeed) {
  const ChainRun run = run_chain(1);
  const double vs = std::sqrt(kE / (2 * (1 + kNu)) / kRho);
  std::printf("S: measured %.4f m/s, chain %.4f m/s, material %.4f m/s\n", run.measured_speed,
              run.chain_speed, vs);
  EXPECT_NEAR(run.measured_speed / run.chain_speed, 1.0, 0.02);
  EXPECT_NEAR(run.measured_speed / vs, 1.0, 0.02);
}

}  // namespace
}  // namespace liqdem
