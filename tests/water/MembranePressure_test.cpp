// Membrane sides in water (SpecimenInMembrane, MembranePressure): the water a side grain's
// membrane patch displaces stays in the specimen, and the water pushes the patch back.
#include "core/water/MembranePressure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "core/boundaries/ConfiningPressure.hpp"
#include "core/integration/Simulation.hpp"
#include "core/water/PoreWaterCoupling.hpp"

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double h = 0.01;  // cell edge

const Domain grid_domain{Vec3::Zero(), Vec3(2 * h, 2 * h, 2 * h), true};

WaterParameters closed_water(double Ew) {
  WaterParameters w;
  w.bulk_modulus = Ew;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  return w;
}

// Moves grain i by dy over one water step of dt.
void move_y(PoreWaterGrid& grid, ParticleArrays& p, std::size_t i, double dy, double dt) {
  for (auto& v : p.velocity) v.setZero();
  p.velocity[i].y() = dy / dt;
  p.position[i].y() += dy;
  grid.advance(p, dt);
}

}  // namespace

// A side grain moving in by delta takes pi r^2 delta from its cell's pores: eq. (1) in a closed
// cell gives dP = Ew pi r^2 delta / PV exactly, and a grain on the other side moving out by delta
// gives its cell -Ew pi r^2 delta / PV. The grains stay inside their cells, so without the
// membrane no pore volume would change at all. The force per unit pressure is the volume per unit
// displacement, pi r^2, outwards: the coupling is symmetric. Rounding of PV(t-1) - PV(t), about
// 1e-16 PV against pi r^2 delta = 1e-5 PV: 1e-9.
TEST(MembranePressure, APatchMovingInTakesPiRSquaredTimesItsTravelFromItsCell) {
  ParticleArrays p;
  const double r = 0.002;
  p.add(Vec3(0.5 * h, 0.3 * h, 0.5 * h), r, 2650);  // cell (0, 0, 0), on the y = lo side
  p.add(Vec3(1.5 * h, 1.7 * h, 1.5 * h), r, 2650);  // cell (1, 1, 1), on the y = hi side
  p.add(Vec3(1.5 * h, 0.5 * h, 0.5 * h), r, 2650);  // cell (1, 0, 0), inside the specimen
  p.type[0] = ParticleType::SideNegY;
  p.type[1] = ParticleType::SidePosY;
  const double Ew = 2.2e8;
  PoreWaterGrid grid(grid_domain, h, closed_water(Ew));
  grid.reset_pore_volume(p);
  grid.enclose_in_membrane();
  const CellGrid& cells = grid.cells();
  const std::size_t lo = cells.index(0, 0, 0), hi = cells.index(1, 1, 1), inner = cells.index(1, 0, 0);
  const double pv_lo = grid.pore_volume(lo), pv_hi = grid.pore_volume(hi);
  const double delta = 1e-5 * grid.pore_volume(lo) / (pi * r * r), dt = 1e-5;

  move_y(grid, p, 0, delta, dt);  // in
  EXPECT_NEAR(grid.pressure(lo), Ew * pi * r * r * delta / pv_lo, 1e-9 * Ew * 1e-5);
  EXPECT_NEAR(grid.outside_membrane(lo), pi * r * r * delta, 1e-12 * pi * r * r * delta);
  move_y(grid, p, 1, delta, dt);  // out
  EXPECT_NEAR(grid.pressure(hi), -Ew * pi * r * r * delta / pv_hi, 1e-9 * Ew * 1e-5);
  move_y(grid, p, 2, delta, dt);  // an inner grain moves no membrane
  EXPECT_EQ(grid.pressure(inner), 0.0);
  EXPECT_EQ(grid.outside_membrane(inner), 0.0);
  EXPECT_NEAR(grid.balance().residual(), 0.0, 1e-12 * pi * r * r * delta);

  MembranePressure membrane(grid, 0.5 * h);
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, grid_domain, Vec3::Zero(), 0.0, dt, 1};
  membrane.add_forces(ctx);
  EXPECT_DOUBLE_EQ(p.force[0].y(), -grid.pressure(lo) * pi * r * r);
  EXPECT_DOUBLE_EQ(p.force[1].y(), grid.pressure(hi) * pi * r * r);
  EXPECT_EQ(p.force[2].y(), 0.0);
  for (const Vec3& f : p.force) {
    EXPECT_EQ(f.x(), 0.0);
    EXPECT_EQ(f.z(), 0.0);
  }
  // The bound: columns of h / 2 put at most (2 + 1)^2 side grains on a cell's y face, so
  // S = 9 pi r^2; equal grains give Ew pi r^2 S / PV_min.
  double min_pore = cells.cell_volume();
  for (std::size_t c = 0; c < cells.cell_count(); ++c) min_pore = std::min(min_pore, grid.pore_volume(c));
  EXPECT_NEAR(membrane.added_stiffness(p), Ew * pi * r * r * 9 * pi * r * r / min_pore, 1e-12 * Ew * pi * r * r * 9 * pi * r * r / min_pore);

  // Off again, the cells hold their whole pore volume and keep their pressures.
  const double p_lo = grid.pressure(lo);
  grid.clear_seals();
  EXPECT_FALSE(grid.has_membrane());
  EXPECT_DOUBLE_EQ(grid.pore_volume(lo), cells.cell_volume() - grid.solid_volume(lo));
  EXPECT_EQ(grid.pressure(lo), p_lo);
}

// Under a held cap the patch of a specimen grain poking above the plane counts in the cell below,
// where its solid is.
TEST(MembranePressure, UnderACapThePatchCountsBelowThePlane) {
  ParticleArrays p;
  const double r = 0.002;
  p.add(Vec3(0.5 * h, 0.3 * h, 1.1 * h), r, 2650);  // centre above the plane z = h
  p.add(Vec3(1.5 * h, 1.5 * h, 1.5 * h), r, 2650);  // the cap
  p.type[0] = ParticleType::SideNegY;
  PoreWaterGrid grid(grid_domain, h, closed_water(2.2e8));
  grid.reset_pore_volume(p);
  grid.hold_specimen_under_cap(1, {0, 1});
  grid.enclose_in_membrane();
  const double delta = 1e-6;
  move_y(grid, p, 0, delta, 1e-5);
  const CellGrid& cells = grid.cells();
  EXPECT_NEAR(grid.outside_membrane(cells.index(0, 0, 0)), pi * r * r * delta, 1e-12 * pi * r * r * delta);
  EXPECT_EQ(grid.outside_membrane(cells.index(0, 0, 1)), 0.0);
  EXPECT_EQ(grid.specimen_cell(p.position[0]), cells.index(0, 0, 0));
}

// Chains of five spheres along y (kn springs, 25 chains in one closed cell, no walls) squeezed by
// the cell pressure Pc on the membrane: each side grain carries (Pc - u) pi r^2, each chain
// shortens by 4 (Pc - u) pi r^2 / kn, and the water in the one cell takes
// u = Ew ln(PV0 / (PV0 - dV)) with dV = 50 pi r^2 x 2 (Pc - u) pi r^2 / kn (eq. (1) summed over
// steps). Ew is set where u is about Pc / 2, where a wrong volume or force shows the most.
// Without the membrane the water would see no volume change (u = 0). Tolerance 1e-3 of Pc: the
// contact dashpots leave that much of the squeeze's ringing after 20,000 steps.
TEST(MembranePressure, SqueezedChainsShareTheCellPressureWithTheWater) {
  constexpr double d = 1e-3, r = d / 2, cell = 5 * d, kn = 5e3, Pc = 1e4;
  Domain domain{Vec3::Zero(), Vec3(cell, cell, cell), true};
  ParticleArrays p;
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) p.add(Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), r, 2650);
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kn;
  c.shear_stiffness = 0.8 * kn;
  c.damping_ratio = 0.3;
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  Simulation sim(domain, p, c, {}, s);

  const double pv0 = cell * cell * cell - 125 * 4.0 / 3.0 * pi * r * r * r;
  const double Ew = kn * pv0 / (100 * pi * r * r * pi * r * r);
  PoreWaterGrid grid(domain, cell, closed_water(Ew));
  grid.reset_pore_volume(sim.particles());
  grid.enclose_in_membrane();
  auto water = std::make_unique<PoreWaterCoupling>(std::move(grid));
  water->set_coupling_interval(1);
  PoreWaterGrid& g = water->grid();
  sim.add_model(std::move(water));
  const double column = 0.999 * d;  // one chain per (x, z) column
  sim.add_model(std::make_unique<ConfiningPressure>(Pc, column));
  sim.add_model(std::make_unique<MembranePressure>(g, column));
  sim.prepare();
  sim.run(20000);

  // u = Ew ln(PV0 / (PV0 - 100 pi r^2 (Pc - u) pi r^2 / kn)), solved by bisection.
  auto residual = [&](double u) { return u - Ew * std::log(pv0 / (pv0 - 100 * pi * r * r * (Pc - u) * pi * r * r / kn)); };
  double a = 0, b = Pc;
  for (int n = 0; n < 100; ++n) (residual(0.5 * (a + b)) < 0 ? a : b) = 0.5 * (a + b);
  const double u = 0.5 * (a + b);
  std::printf("squeezed chains: u = %.6g Pa, expected %.6g Pa (Pc %.6g Pa)\n", g.pressure(0), u, Pc);
  EXPECT_NEAR(g.pressure(0), u, 1e-3 * Pc);
  EXPECT_NEAR(u / Pc, 0.5, 0.01);
  // Each side grain moved in by 2 (Pc - u) pi r^2 / kn.
  const double moved = 2 * (Pc - u) * pi * r * r / kn;
  for (std::size_t i = 0; i < 125; i += 5) {
    EXPECT_NEAR(sim.particles().position[i].y() - 0.5 * d, moved, 2e-3 * moved) << "chain " << i / 5;
    EXPECT_NEAR(4.5 * d - sim.particles().position[i + 4].y(), moved, 2e-3 * moved) << "chain " << i / 5;
  }
  EXPECT_NEAR(g.balance().residual(), 0.0, 1e-9 * pv0);
}
