#include "core/water/SpecimenUnderCap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/water/CapPressure.hpp"
#include "core/water/PoreWaterGrid.hpp"

using namespace liqdem;

namespace {

constexpr double h = 0.01;  // cell edge
const Domain grid_domain{Vec3::Zero(), Vec3(2 * h, 2 * h, 2 * h), true};
const Vec3 gravity(0.0, 0.0, -9.81);

// A 2 x 2 x 2 grid, closed (k = 0).
PoreWaterGrid closed_grid() {
  WaterParameters w;
  w.bulk_modulus = 2.2e8;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  return PoreWaterGrid(grid_domain, h, w);
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Grain 0 belongs to the cap, grain 1 to the specimen; both cross the plane z = h in column (0, 0)
// and (1, 1).
ParticleArrays cap_and_specimen_grain() {
  ParticleArrays p;
  p.add(Vec3(0.5 * h, 0.5 * h, h + 0.4 * 0.002), 0.002, 2650);
  p.add(Vec3(1.5 * h, 1.5 * h, h - 0.5 * 0.002), 0.002, 2650);
  return p;
}

}  // namespace

// Held under the cap, the specimen grain's part above the plane counts in the cell below it, so
// the cells still hold all the solid (round-off) and the cell below holds the whole grain;
// clear_seals() gives the cells back their plain volumes.
TEST(SpecimenUnderCap, TheSpecimenGrainCountsWhollyBelowThePlane) {
  PoreWaterGrid grid = closed_grid();
  ParticleArrays p = cap_and_specimen_grain();
  grid.reset_pore_volume(p);
  const std::size_t below = grid.cells().index(1, 1, 0), above = grid.cells().index(1, 1, 1);
  const double plain_below = grid.solid_volume(below), plain_above = grid.solid_volume(above);
  ASSERT_GT(plain_above, 0.1 * sphere_volume(0.002));

  grid.hold_specimen_under_cap(1, {1, 0});
  EXPECT_NEAR(grid.solid_volume(below), sphere_volume(0.002), 1e-15 * sphere_volume(0.002));
  EXPECT_EQ(grid.solid_volume(above), 0.0);
  double total = 0;
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) total += grid.solid_volume(c);
  EXPECT_NEAR(total, 2 * sphere_volume(0.002), 1e-15 * sphere_volume(0.002));
  // The cap's grain still straddles the plane.
  EXPECT_GT(grid.solid_volume(grid.cells().index(0, 0, 0)), 0.0);
  EXPECT_GT(grid.solid_volume(grid.cells().index(0, 0, 1)), 0.0);

  grid.clear_seals();
  EXPECT_NEAR(grid.solid_volume(below), plain_below, 1e-15 * sphere_volume(0.002));
  EXPECT_NEAR(grid.solid_volume(above), plain_above, 1e-15 * sphere_volume(0.002));
  EXPECT_THROW(grid.hold_specimen_under_cap(1, {1}), std::invalid_argument);
}

// Moving down, the held specimen grain takes no water from below (the pressure stays at
// round-off: below 1e-9 of what the same move of the cap's grain gives), and the cap's water
// pushes it with no force, so the coupling stays symmetric: zero volume, zero force. Merely
// sealed, the same move raises the pressure. The cap's grain moves the whole face as a piston:
// Ew h^2 dz / PV, to 1e-3 (the grain's section is taken at mid-step, the pore volume changes by
// a few 1e-4 over the move).
TEST(SpecimenUnderCap, TheSpecimenGrainTakesNoWaterAndFeelsNoCapForce) {
  const double dz = 0.1 * 0.002;
  auto rise = [dz](bool held, std::size_t moved) {
    PoreWaterGrid grid = closed_grid();
    ParticleArrays p = cap_and_specimen_grain();
    grid.reset_pore_volume(p);
    if (held)
      grid.hold_specimen_under_cap(1, {1, 0});
    else
      grid.seal_faces(2, 1);
    const auto [i, j] = moved == 0 ? std::pair{0, 0} : std::pair{1, 1};
    const std::size_t below = grid.cells().index(i, j, 0);
    const double pore = grid.pore_volume(below), dt = 1e-4;
    p.velocity[moved] = Vec3(0, 0, -dz / dt);
    p.position[moved].z() -= dz;
    grid.advance(p, dt);
    return std::tuple{grid.pressure(below), pore, std::move(grid)};
  };
  const auto [cap_rise, pore, unused] = rise(true, 0);
  EXPECT_NEAR(cap_rise, 2.2e8 * h * h * dz / pore, 1e-3 * cap_rise);
  EXPECT_GT(std::get<0>(rise(false, 1)), 0.1 * cap_rise);
  auto [specimen_rise, specimen_pore, grid] = rise(true, 1);
  EXPECT_LT(std::abs(specimen_rise), 1e-9 * cap_rise);

  ParticleArrays p = cap_and_specimen_grain();
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c)
    if (grid.cells().ijk(c)[2] == 0) grid.set_pressure(c, 1000.0);
  CapPressure cap(grid, 1, {0});
  cap.engage();
  StepContext ctx{p, grid_domain, gravity, 0.0, 1e-6, 1};
  cap.add_forces(ctx);
  EXPECT_GT(p.force[0].z(), 0.0);
  EXPECT_EQ(p.force[1].z(), 0.0);
}
