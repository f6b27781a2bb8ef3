// The energy ledger (core/integration/ExternalWork.hpp, EnergyBalance.hpp): E(t) - E(0) equals
// the work done on the grains for a conservative run, drops below it by what damping takes, and
// the health check stops a run whose energy grows past the work done.
#include <gtest/gtest.h>

#include <cmath>

#include "core/integration/EnergyBalance.hpp"
#include "core/integration/HealthCheck.hpp"
#include "core/verification/ContactCases.hpp"

namespace liqdem {
namespace {

ContactParameters contacts(double zeta, double kn = 1e4) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kn;
  c.shear_stiffness = 0.8 * kn;
  c.damping_ratio = zeta;
  c.friction = 0.0;
  c.wall_friction = 0.0;
  return c;
}

// A plate of 9 spheres touching an undamped layer on the floor, driven up and down at a
// prescribed speed, does work through the constraint; a free plate loaded by an external force
// does work F . dx. Either way |E - E0 - W| stays at the scheme's error, which is bounded by
// (omega dt)^2 / 4 of the energy (EnergyBalance.hpp): 0.01 at half the stable step (omega dt ~
// 0.2), ten times less than the health check's margin.
Simulation plate_on_layer(bool prescribed) {
  ParticleArrays p;
  const double r = 1e-3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.add(Vec3((2 * i + 1) * r, (2 * j + 1) * r, r), r, 2650);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.add(Vec3((2 * i + 1) * r, (2 * j + 1) * r, 3 * r), r, 2650);
  SimulationSettings s;
  s.threads = 1;
  s.gravity = Vec3(0, 0, -9.81);
  std::vector<PlaneWall> walls{PlaneWall("base", Vec3::Zero(), Vec3::UnitZ())};
  Simulation sim(Domain{Vec3::Zero(), Vec3(6e-3, 6e-3, 0.02), false}, std::move(p), contacts(0.0), std::move(walls), s);
  RigidGroup plate;
  plate.name = "plate";
  for (std::uint32_t i = 9; i < 18; ++i) plate.members.push_back(i);
  plate.prescribed_velocity[0] = [](double) { return 0.0; };
  plate.prescribed_velocity[1] = [](double) { return 0.0; };
  if (prescribed) plate.prescribed_velocity[2] = [](double t) { return -0.05 * std::sin(2000 * t); };
  else plate.external_force = Vec3(0, 0, -0.05);
  sim.add_group(std::move(plate));
  sim.prepare();
  return sim;
}

TEST(EnergyBalance, WorkOfPrescribedAndLoadedPlatesIsMetered) {
  for (bool prescribed : {true, false}) {
    Simulation sim = plate_on_layer(prescribed);
    double worst = 0;
    for (int block = 0; block < 40; ++block) {
      sim.run(500);
      check_run_health(sim);
      worst = std::max(worst, std::abs(energy_balance(sim).relative()));
    }
    const EnergyBalance b = energy_balance(sim);
    EXPECT_GT(sim.external_work().magnitude(), 0.3 * b.scale) << "the plate must have done real work";
    EXPECT_LE(worst, 0.01) << (prescribed ? "prescribed" : "loaded") << " plate";
  }
}

// A model pushing the particles (constant force) does work the ledger must count: a sphere
// accelerated from rest by F over distance d gains F d, with growth ~ 0.
class ConstantPush : public StepModel {
 public:
  std::string name() const override { return "push"; }
  StepPhase phase() const override { return StepPhase::Body; }
  void add_forces(StepContext& ctx) override { ctx.particles.force[0].x() += 1e-3; }
};

TEST(EnergyBalance, ModelWorkIsMetered) {
  ParticleArrays p;
  p.add(Vec3::Zero(), 1e-3, 2650);
  SimulationSettings s;
  s.threads = 1;
  s.gravity = Vec3::Zero();
  s.time_step = 1e-5;
  Simulation sim(Domain{Vec3::Constant(-1), Vec3::Constant(1), false}, std::move(p), contacts(0.0, 1.0), {}, s);
  sim.add_model(std::make_unique<ConstantPush>());
  sim.prepare();
  sim.run(1000);
  const EnergyBalance b = energy_balance(sim);
  // Trapezoid work of a constant force is exact (the first step's starting force lacks the
  // model's, the integrator's too, and the first step moves nothing): F x to round-off, 1e-9.
  EXPECT_NEAR(b.work, 1e-3 * sim.particles().position[0].x(), 1e-9 * b.work);
  // What remains is Verlet's dt^2 F^2 / (8 m) against F^2 t^2 / (2 m): 1 / (4 N^2) = 2.5e-7.
  EXPECT_LE(std::abs(b.relative()), 1e-6);
}

// Damping only takes energy: the undamped box wanders by ~1e-5 of its energy, the damped one
// loses a large share and the residual is that loss, negative.
TEST(EnergyBalance, DampingMakesTheResidualNegative) {
  const Vec3 lo(0, 0, 0), hi(0.02, 0.02, 0.02);
  ContactParameters c = contacts(0.3);
  SimulationSettings s;
  s.threads = 1;
  std::vector<PlaneWall> walls;
  for (int a = 0; a < 3; ++a) {
    walls.emplace_back("lo", lo, Vec3::Unit(a));
    walls.emplace_back("hi", hi, -Vec3::Unit(a));
  }
  Simulation sim(Domain{lo, hi, false}, verification::random_gas(5, lo, hi, 1.5e-3, 0.3, 7), c, walls, s);
  sim.prepare();
  sim.run(20000);
  EXPECT_LT(energy_balance(sim).relative(), -0.1);
  EXPECT_NO_THROW(check_run_health(sim));
}

// A stiff spring to the origin that the model does not declare to the stable step. At a fifth of
// its limit (omega dt = 0.4, as a contact at the stable limit) the run is sound and passes the
// checks; at three times it velocity Verlet multiplies the
// oscillation ~34-fold per step. The ledger meters the spring's trapezoid work exactly, so what
// grows is the scheme's own energy, which the check must catch within a few steps, before the
// particle leaves the domain (no contacts: kn is tiny, so the contact limit allows the step).
class UndeclaredSpring : public StepModel {
 public:
  std::string name() const override { return "undeclared_spring"; }
  StepPhase phase() const override { return StepPhase::Body; }
  void add_forces(StepContext& ctx) override { ctx.particles.force[0] -= kStiffness * ctx.particles.position[0]; }
  static constexpr double kStiffness = 4e4;
};

TEST(EnergyBalance, EnergyGrowthIsABlowUpNamingTheStep) {
  ParticleArrays p;
  p.add(Vec3::Zero(), 1e-3, 2650, Vec3(1e-3, 0, 0));  // the energy the scale is measured on
  const double spring_limit = 2 / std::sqrt(UndeclaredSpring::kStiffness / p.mass[0]);
  SimulationSettings s;
  s.threads = 1;
  s.gravity = Vec3::Zero();
  s.time_step = 0.2 * spring_limit;
  Simulation sim(Domain{Vec3::Constant(-1), Vec3::Constant(1), false}, std::move(p), contacts(0.0, 1.0), {}, s);
  sim.add_model(std::make_unique<UndeclaredSpring>());
  sim.prepare();
  for (int n = 0; n < 200; ++n) {
    sim.step();
    ASSERT_NO_THROW(check_run_health(sim)) << "step " << n << " at a fifth of the limit";
  }
  sim.set_time_step(3 * spring_limit);
  const long long before = sim.steps_done();
  try {
    for (int n = 0; n < 200; ++n) {
      sim.step();
      check_run_health(sim);
    }
    FAIL() << "the growth must be caught";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("energy growth"), std::string::npos) << what;
    EXPECT_NE(what.find("at step"), std::string::npos) << what;
    EXPECT_NE(what.find("particle 0"), std::string::npos) << what;
    EXPECT_LT(sim.steps_done() - before, 10) << what;
  }
}

}  // namespace
}  // namespace liqdem
