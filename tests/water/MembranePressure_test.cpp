// Membrane sides in water (MembraneSurface, MembranePressure): the water outside the specimen is
// the volume between a surface draped over the grains and the grid's y boundary, and the force
// on each grain is that volume's derivative in the grain's position times (Pc - u).
#include "core/water/MembranePressure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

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

double total_outside(const PoreWaterGrid& grid) { return grid.membrane()->outside_total(); }

// Outside volume of a surface draped over the particles at their current positions.
double draped_volume(const CellGrid& cells, const ParticleArrays& p, double r_median, double d_max) {
  MembraneSurface s(cells, cells.n[2], r_median, d_max);
  s.drape(p);
  return s.outside_total();
}

}  // namespace

// One grain near the y = lo side of a 2 x 2 x 2 grid and one right behind it, nearer the y = hi
// side. The volume outside is the tiles' prisms: over the tiles within d_max of the grains'
// (x, z), a^2 (y - r - y_lo + d^2 / (2 d_max)) for the first, a^2 (y_hi - y - r + d^2 / (2 d_max))
// for the second: the closed form, to round-off. The force on the first grain at a cell pressure
// Pc and excess pressure u is (Pc - u) dV/dx: compared with a central difference of the draped
// volume in each direction (exact for the prisms, linear in the position while no tile changes
// grain or layer: to 1e-9 of the force). Moving it in by delta raises its closed cell's pressure
// by Ew dV / PV (eq. (1), one step).
TEST(MembranePressure, TheForceIsTheVolumeTheGrainsMotionSweeps) {
  ParticleArrays p;
  const double r = 0.002, d_max = 2 * r;
  p.add(Vec3(0.52 * h, 0.23 * h, 0.61 * h), r, 2650);   // cell (0, 0, 0), on the y = lo side
  p.add(Vec3(0.52 * h, 0.65 * h, 0.61 * h), r, 2650);   // behind it, the outermost towards y = hi
  const double Ew = 2.2e8;
  PoreWaterGrid grid(grid_domain, h, closed_water(Ew));
  grid.reset_pore_volume(p);
  grid.enclose_in_membrane(p, 2, r, d_max);
  const MembraneSurface& s = *grid.membrane();
  const double a = std::sqrt(s.tile_area());
  EXPECT_DOUBLE_EQ(a, h / 5);  // tiles of at most the median radius, a whole number per cell edge

  double expected = 0;
  std::size_t resting = 0;
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 10; ++i) {
      const double dx = (i + 0.5) * a - p.position[0].x(), dz = (k + 0.5) * a - p.position[0].z();
      if (dx * dx + dz * dz > d_max * d_max) continue;
      const double bridge = (dx * dx + dz * dz) / (2 * d_max);
      expected += a * a * (p.position[0].y() - r + bridge) + a * a * (2 * h - p.position[1].y() - r + bridge);
      ++resting;
    }
  EXPECT_NEAR(total_outside(grid), expected, 1e-12 * expected);
  EXPECT_EQ(s.rests().size(), 2 * resting);
  for (const auto& t : s.rests()) EXPECT_EQ(t.grain, t.in > 0 ? 0u : 1u);
  EXPECT_NEAR(s.supported_area(), 2 * resting * a * a, 1e-15);

  const double Pc = 2e4;
  const std::size_t cell = grid.cells().index(0, 0, 0);
  grid.set_pressure(cell, 5e3);
  MembranePressure membrane(grid);
  membrane.set_cell_pressure(Pc);
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, grid_domain, Vec3::Zero(), 0.0, 1e-5, 1};
  membrane.add_forces(ctx);
  const double eps = 1e-7;
  for (int d = 0; d < 3; ++d) {
    ParticleArrays q = p;
    q.position[0][d] += eps;
    const double up = draped_volume(grid.cells(), q, r, d_max);
    q.position[0][d] -= 2 * eps;
    const double down = draped_volume(grid.cells(), q, r, d_max);
    const double derivative = (up - down) / (2 * eps);
    EXPECT_NEAR(p.force[0][d], (Pc - 5e3) * derivative, 1e-9 * (Pc - 5e3) * resting * a * a) << "axis " << d;
  }
  // Both surfaces lie in cell (0, 0, 0), whose pressure pushes them out.
  EXPECT_NEAR(membrane.lateral_force(), 2 * (Pc - 5e3) * resting * a * a, 1e-12 * Pc * resting * a * a);

  grid.set_pressure(cell, 0.0);
  const double pv = grid.pore_volume(cell);
  const double delta = 1e-6, dt = 1e-5;
  for (auto& v : p.velocity) v.setZero();
  p.velocity[0].y() = delta / dt;
  p.position[0].y() += delta;
  const double before = total_outside(grid);
  grid.advance(p, dt);
  const double dV = resting * a * a * delta;
  EXPECT_NEAR(total_outside(grid) - before, dV, 1e-9 * dV);
  EXPECT_NEAR(grid.pressure(cell), Ew * dV / pv, 1e-9 * Ew * dV / pv);
  EXPECT_NEAR(grid.balance().residual(), 0.0, 1e-9 * dV);

  // Off again, the cells hold their whole pore volume and keep their pressures.
  const double p_lo = grid.pressure(cell);
  grid.clear_seals();
  EXPECT_FALSE(grid.has_membrane());
  EXPECT_DOUBLE_EQ(grid.pore_volume(cell), grid.cells().cell_volume() - grid.solid_volume(cell));
  EXPECT_EQ(grid.pressure(cell), p_lo);
}

// The surface is continuous in the positions: a grain rising out from behind its neighbour
// takes over tiles one by one, and the volume outside never jumps. Stepping the hidden grain
// out by 1 micrometre at a time over 2 mm (0.5 mm past its neighbour), each step changes the
// volume by at most the most tile area one grain can carry times the step (round-off aside);
// a surface that jumped to a new winner's extent would change it by a tile's area times the two
// grains' offset, tens of times that bound. The risen grain ends on more tiles of the y = lo side: winners changed.
TEST(MembranePressure, AGrainThatBecomesOutermostMovesNoWaterByWinning) {
  ParticleArrays p;
  const double r = 0.002, d_max = 2 * r;
  p.add(Vec3(0.9 * h, 0.35 * h, h), r, 2650);
  p.add(Vec3(1.1 * h, 0.5 * h, h), r, 2650);  // 1.5 mm deeper, 2 mm beside it
  const CellGrid cells = CellGrid::covering(grid_domain, h);
  MembraneSurface s(cells, 2, r, d_max);
  s.drape(p);
  auto tiles_on = [&](std::size_t g) {
    return std::count_if(s.rests().begin(), s.rests().end(),
                         [&](const MembraneSurface::Rest& t) { return t.grain == g && t.in > 0; });
  };
  const auto hidden_before = tiles_on(1);
  double last = s.outside_total(), largest = 0;
  const double step = 1e-6;
  const double bound = s.max_area_per_grain() * step * (1 + 1e-6);
  for (int n = 0; n < 2000; ++n) {
    p.position[1].y() -= step;
    s.drape(p);
    largest = std::max(largest, std::abs(s.outside_total() - last));
    last = s.outside_total();
  }
  std::printf("continuity: largest change per step %.3g m^3, bound %.3g m^3; tiles on the risen grain %ld -> %ld\n",
              largest, bound, static_cast<long>(hidden_before), static_cast<long>(tiles_on(1)));
  EXPECT_LE(largest, bound);
  EXPECT_GT(tiles_on(1), hidden_before);
}

// Chains of five spheres along y (kn springs, 25 chains in one closed cell, no walls) squeezed by
// the cell pressure Pc on the membrane: the tiles of h / 10 = d / 2 split evenly, four on each
// chain end, so each side grain carries (Pc - u) d^2, each chain shortens by 4 (Pc - u) d^2 / kn,
// and the water in the one cell takes u = Ew ln(PV0 / (PV0 - dV)) with
// dV = 50 d^2 x 2 (Pc - u) d^2 / kn (eq. (1) summed over steps). The membrane loads the whole
// side area, d^2 per chain, not eq. (3)'s pi r^2. Ew is set where u is about Pc / 2, where a
// wrong volume or force shows the most. Tolerance 1e-3 of Pc: the contact dashpots leave that
// much of the squeeze's ringing after 20,000 steps.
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

  PoreWaterGrid grid(domain, cell, closed_water(1.0));
  grid.reset_pore_volume(sim.particles());
  grid.enclose_in_membrane(sim.particles(), 1, r, d);
  const double pv0 = grid.pore_volume(0);
  const double Ew = kn * pv0 / (100 * d * d * d * d);
  WaterParameters w = closed_water(Ew);
  grid.set_parameters(w);
  EXPECT_NEAR(grid.membrane()->supported_area(), 2 * cell * cell, 1e-15);
  auto water = std::make_unique<PoreWaterCoupling>(std::move(grid));
  water->set_coupling_interval(1);
  PoreWaterGrid& g = water->grid();
  sim.add_model(std::move(water));
  auto membrane = std::make_unique<MembranePressure>(g);
  membrane->set_cell_pressure(Pc);
  sim.add_model(std::move(membrane));
  sim.prepare();
  sim.run(20000);

  // u = Ew ln(PV0 / (PV0 - 100 d^2 (Pc - u) d^2 / kn)), solved by bisection.
  auto residual = [&](double u) { return u - Ew * std::log(pv0 / (pv0 - 100 * d * d * (Pc - u) * d * d / kn)); };
  double a = 0, b = Pc;
  for (int n = 0; n < 100; ++n) (residual(0.5 * (a + b)) < 0 ? a : b) = 0.5 * (a + b);
  const double u = 0.5 * (a + b);
  std::printf("squeezed chains: u = %.6g Pa, expected %.6g Pa (Pc %.6g Pa)\n", g.pressure(0), u, Pc);
  EXPECT_NEAR(g.pressure(0), u, 1e-3 * Pc);
  EXPECT_NEAR(u / Pc, 0.5, 0.01);
  // Each side grain moved in by 2 (Pc - u) d^2 / kn.
  const double moved = 2 * (Pc - u) * d * d / kn;
  for (std::size_t i = 0; i < 125; i += 5) {
    EXPECT_NEAR(sim.particles().position[i].y() - 0.5 * d, moved, 2e-3 * moved) << "chain " << i / 5;
    EXPECT_NEAR(4.5 * d - sim.particles().position[i + 4].y(), moved, 2e-3 * moved) << "chain " << i / 5;
  }
  EXPECT_NEAR(g.balance().residual(), 0.0, 1e-9 * pv0);
}

// Eq. (3)'s loaded area on a simple-cubic block: the outermost layer of spheres of radius r on
// a 2r lattice covers pi r^2 of each (2r)^2 of the side, so sum(pi r^2) over the side elements
// is pi / 4 of the side area. Tolerance 0.5 % (the issue's): a side element missed or counted
// twice in the 10 x 10 layer would move it by 1 %.
TEST(MembranePressure, TheLoadedAreaOfASimpleCubicBlockIsAQuarterPi) {
  constexpr double r = 5e-4, d = 2 * r;
  constexpr int n = 10;
  Domain domain{Vec3::Zero(), Vec3(n * d, 6 * d, n * d), true};
  ParticleArrays p;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < n; ++i) p.add(Vec3((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), r, 2650);
  ConfiningPressure confining(1e4, std::sqrt(pi) * r);
  confining.select_outermost(p, domain);
  const double side_area = 2 * domain.size().x() * domain.size().z();
  EXPECT_NEAR(side_loaded_area(p) / side_area, pi / 4, 0.005 * pi / 4);
}

// The grains' own outer surface along the tiles' lines (MembraneSurface::grain_surface), the
// independent measure the membrane's travel is checked against: for one grain on the y = lo side
// a tile's line at (x, z) distance d < r meets it at depth y - r - y_lo + r - sqrt(r^2 - d^2) (the
// closed form, to round-off), every other line meets nothing; a second grain behind the first
// is hidden where the first covers it. Moving the first in by delta moves every line it meets
// by delta, and the surface's mean depth (its outside volume over its area) by delta times the
// share of tiles the grain carries.
TEST(MembranePressure, TheGrainSurfaceIsTheFirstSphereEachTilesLineMeets) {
  ParticleArrays p;
  const double r = 0.002, d_max = 2 * r;
  p.add(Vec3(0.52 * h, 0.23 * h, 0.61 * h), r, 2650);
  p.add(Vec3(0.52 * h, 0.80 * h, 0.61 * h), r, 2650);  // behind it: the outermost towards y = hi
  const CellGrid cells = PoreWaterGrid(grid_domain, h, closed_water(2.2e8)).cells();
  MembraneSurface s(cells, 2, r, d_max);
  s.drape(p);
  const double a = std::sqrt(s.tile_area());
  const std::size_t tiles = 10 * 10;
  const std::vector<double> first = s.grain_surface(p);
  ASSERT_EQ(first.size(), 2 * tiles);
  std::size_t met = 0;
  for (int k = 0; k < 10; ++k)
    for (int i = 0; i < 10; ++i) {
      const double dx = (i + 0.5) * a - p.position[0].x(), dz = (k + 0.5) * a - p.position[0].z();
      const double d2 = dx * dx + dz * dz;
      const double lo = first[static_cast<std::size_t>(k) * 10 + i];
      const double hi = first[tiles + static_cast<std::size_t>(k) * 10 + i];
      if (d2 >= r * r) {
        EXPECT_FALSE(std::isfinite(lo));
        EXPECT_FALSE(std::isfinite(hi));
        continue;
      }
      ++met;
      EXPECT_NEAR(lo, p.position[0].y() - std::sqrt(r * r - d2), 1e-15);
      EXPECT_NEAR(hi, 2 * h - p.position[1].y() - std::sqrt(r * r - d2), 1e-15);
    }
  EXPECT_GT(met, 0u);

  const double before = s.mean_depth(0);
  EXPECT_NEAR(before * s.side_area() / 2, s.outside_total() - s.mean_depth(1) * s.side_area() / 2, 1e-18);
  const double delta = 1e-6;
  p.position[0].y() += delta;
  s.drape(p);
  const std::vector<double> moved = s.grain_surface(p);
  for (std::size_t t = 0; t < tiles; ++t)
    if (std::isfinite(first[t])) {
      EXPECT_NEAR(moved[t] - first[t], delta, 1e-12);
    }
  const double carried = static_cast<double>(std::count_if(s.rests().begin(), s.rests().end(),
                                                           [](const MembraneSurface::Rest& t) { return t.in > 0; }));
  EXPECT_NEAR(s.mean_depth(0) - before, delta * carried / static_cast<double>(tiles), 1e-12);
}
