#include "core/verification/ContactCases.hpp"

#include <cmath>
#include <random>

#include "core/geometry/LogNormalRadii.hpp"

namespace liqdem::verification {

namespace {

constexpr double kR = 1e-3, kRho = 2650, kKn = 1e4, kG = 9.81;

ContactParameters direct(double kn, double shear_ratio, double zeta, double mu) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kn;
  c.shear_stiffness = shear_ratio * kn;
  c.damping_ratio = zeta;
  c.friction = mu;
  c.wall_friction = mu;
  return c;
}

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

std::vector<PlaneWall> closed_box(const Vec3& lo, const Vec3& hi) {
  std::vector<PlaneWall> w;
  for (int a = 0; a < 3; ++a) {
    w.emplace_back(std::string(1, "xyz"[a]) + "_lo", lo, Vec3::Unit(a));
    w.emplace_back(std::string(1, "xyz"[a]) + "_hi", hi, -Vec3::Unit(a));
  }
  return w;
}

}  // namespace

ParticleArrays random_gas(int per_side, const Vec3& lo, const Vec3& hi, double r_max, double speed,
                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  LogNormalRadii radii{0.8 * r_max, 0.2, 0.5 * r_max, r_max};
  const std::vector<double> r = radii.draw(per_side * per_side * per_side, seed);
  const Vec3 pitch = (hi - lo) / per_side;
  ParticleArrays p;
  std::size_t n = 0;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < per_side; ++b)
      for (int c = 0; c < per_side; ++c) {
        const Vec3 centre = lo + pitch.cwiseProduct(Vec3(a + 0.5, b + 0.5, c + 0.5));
        const Vec3 room = 0.5 * pitch - Vec3::Constant(r[n]);
        const Vec3 jitter = room.cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
        p.add(centre + 0.9 * jitter, r[n], 2650, speed * Vec3(u(rng), u(rng), u(rng)));
        ++n;
      }
  return p;
}

ImpactErrors impact_errors(double restitution, int steps_per_contact) {
  const double r = 1e-3, kn = 1e4, v0 = 0.1;
  const double zeta = ContactParameters::damping_ratio_for_restitution(restitution);
  ParticleArrays p;
  p.add(Vec3(0, 0, 0), r, kRho, Vec3(0.5 * v0, 0, 0));
  p.add(Vec3(2 * r, 0, 0), r, kRho, Vec3(-0.5 * v0, 0, 0));
  const double meff = 0.5 * p.mass[0];
  const double omega = std::sqrt(kn / meff);
  const ImpactSolution exact = spring_dashpot_impact(zeta);
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  s.time_step = exact.duration_omega / omega / steps_per_contact;
  Simulation sim(Domain{Vec3(-1, -1, -1), Vec3(1, 1, 1), false}, std::move(p), direct(kn, 0.5, zeta, 0.0), {}, s);
  sim.prepare();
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
  const double e = (q.velocity[1].x() - q.velocity[0].x()) / v0;
  return {{e, exact.restitution}, {duration * omega, exact.duration_omega}};
}

Simulation sphere_on_floor(double zeta, double mu, double time_step_safety) {
  ParticleArrays p;
  p.add(Vec3(0, 0, kR), kR, kRho);
  SimulationSettings s;
  s.gravity = Vec3(0, 0, -kG);
  s.threads = 1;
  s.time_step_safety = time_step_safety;
  std::vector<PlaneWall> walls{PlaneWall("base", Vec3::Zero(), Vec3::UnitZ())};
  Simulation sim(Domain{Vec3(-1, -1, 0), Vec3(1, 1, 1), false}, std::move(p), direct(kKn, 0.8, zeta, mu),
                 std::move(walls), s);
  sim.prepare();
  return sim;
}

AnalyticalComparison static_overlap(double damped_periods, double time_step_safety) {
  Simulation sim = sphere_on_floor(0.3, 0.5, time_step_safety);
  const double m = sim.particles().mass[0];
  const double period = 2 * M_PI * std::sqrt(m / kKn);
  sim.run(static_cast<long long>(damped_periods * period / sim.time_step()));
  const double overlap = kR - sim.particles().position[0].z();
  return {overlap, m * kG / kKn};
}

RollingErrors rolling_errors(double time_step_safety) {
  const double v0 = 0.05, mu = 0.3;
  Simulation sim = sphere_on_floor(0.3, mu, time_step_safety);
  const double m = sim.particles().mass[0];
  sim.run(static_cast<long long>(400 * 2 * M_PI * std::sqrt(m / kKn) / sim.time_step()));  // settle
  sim.particles().velocity[0] = Vec3(v0, 0, 0);
  sim.particles().angular_velocity[0].setZero();
  const double slip_time = 2.0 / 7.0 * v0 / (mu * kG);
  sim.run(static_cast<long long>(3 * slip_time / sim.time_step()));
  const ParticleArrays& q = sim.particles();
  return {{q.velocity[0].x() / v0, 5.0 / 7.0}, {std::abs(q.velocity[0].x() - q.angular_velocity[0].y() * kR) / v0, 0}};
}

ChainRun chain_wave(int axis, double pulse_length) {
  constexpr double kE = 1e8, kNu = 0.25;
  constexpr int kN = 400, kStationA = 100, kStationB = 300;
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
  const double T = pulse_length / omega, amplitude = 1e-3 * overlap0 * omega;
  RigidGroup driver;
  driver.name = "driver";
  driver.members = {0};
  for (int d = 0; d < 3; ++d) driver.prescribed_velocity[d] = [](double) { return 0.0; };
  driver.prescribed_velocity[axis] = [=](double t) {
    return t < T ? 0.5 * amplitude * (1 - std::cos(2 * M_PI * t / T)) : 0.0;
  };
  sim.add_group(driver);
  sim.add_group(RigidGroup::fixed("far end", {kN - 1}));
  sim.prepare();

  PeakClock at_a, at_b;
  const double t_end = (kStationB + 0.875 * pulse_length) / omega;
  const double dt = sim.time_step();
  while (sim.time() < t_end) {
    sim.step();
    at_a.sample(sim.time(), sim.particles().velocity[kStationA][axis]);
    at_b.sample(sim.time(), sim.particles().velocity[kStationB][axis]);
  }
  const double travel = (kStationB - kStationA) * a;
  const double material = axis == 0 ? std::sqrt(kE / kRho) : std::sqrt(kE / (2 * (1 + kNu)) / kRho);
  return {travel / (at_b.peak_time(dt) - at_a.peak_time(dt)), a * omega, material};
}

EnergyDrift energy_drift(double time_step_safety, long long steps) {
  const Vec3 lo(0, 0, 0), hi(0.02, 0.02, 0.02);
  SimulationSettings s;
  s.threads = 1;
  s.time_step_safety = time_step_safety;
  Simulation sim(Domain{lo, hi, false}, random_gas(5, lo, hi, 1.5e-3, 0.3, 7), direct(1e4, 0.8, 0.0, 0.0),
                 closed_box(lo, hi), s);
  const double e0 = sim.energy().total();
  sim.prepare();
  double worst = 0;
  for (long long done = 0; done < steps; done += 1000) {
    sim.run(1000);
    worst = std::max(worst, std::abs(sim.energy().total() - e0) / e0);
  }
  return {worst, sim.neighbours().builds()};
}

}  // namespace liqdem::verification
