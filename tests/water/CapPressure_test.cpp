#include "core/water/CapPressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace liqdem;

namespace {

constexpr double h = 0.01;  // cell edge
const Vec3 gravity(0.0, 0.0, -9.81);

const Domain grid_domain{Vec3::Zero(), Vec3(2 * h, 2 * h, 2 * h), true};

// A 2 x 2 x 2 grid of cells, closed (k = 0), sealed at the face plane z = h.
PoreWaterGrid sealed_grid() {
  WaterParameters w;
  w.bulk_modulus = 2.2e8;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  PoreWaterGrid grid(grid_domain, h, w);
  grid.seal_faces(2, 1);
  return grid;
}

// The forces of an engaged cap on the plane z = h, alone.
void push_with_cap(const PoreWaterGrid& grid, ParticleArrays& p) {
  CapPressure cap(grid, 1, {0});
  cap.engage();
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, grid_domain, gravity, 0.0, 1e-6, 1};
  cap.add_forces(ctx);
}

}  // namespace

// Reciprocity: the force on a grain crossing the sealed plane, per unit pressure below, is the
// water volume its downward motion takes from the cell below, dV / dz, measured from the grid's
// own eq. (1) and carried water. Moving it down by delta in a closed cell (k = 0) raises the
// pressure by Ew dV / PV; the energy the water stores then equals the work of the force to
// O(delta), so the coupling is symmetric. Finite difference over delta = 1e-6 h: 1e-4.
TEST(CapPressure, ForcePerPressureIsTheVolumeTheGrainTakesFromBelow) {
  for (const double offset : {0.0, 0.3, -0.6}) {
    PoreWaterGrid grid = sealed_grid();
    ParticleArrays p;
    const double r = 0.002;
    p.add(Vec3(0.5 * h, 0.5 * h, h + offset * r), r, 2650);
    p.add(Vec3(1.3 * h, 1.4 * h, 1.5 * h), 0.003, 2650);  // elsewhere, untouched by the cap
    grid.reset_pore_volume(p);
    const std::size_t below = grid.cells().index(0, 0, 0);
    const double pv = grid.pore_volume(below), Ew = grid.parameters().bulk_modulus;

    const double dt = 1e-4, delta = 1e-6 * h;
    p.velocity[0] = Vec3(0, 0, -delta / dt);
    p.position[0].z() -= delta;
    grid.advance(p, dt);
    const double volume_taken = grid.pressure(below) * pv / Ew;

    grid.set_pressure(below, 1000.0);
    push_with_cap(grid, p);
    const double force_per_pressure = p.force[0].z() / 1000.0;
    EXPECT_NEAR(force_per_pressure, volume_taken / delta, 1e-4 * volume_taken / delta) << "offset " << offset;
    EXPECT_EQ(p.force[1].z(), 0.0);
  }
}

// A cap that covers the plane: a square lattice of spheres of radius R at spacing 2R centred on
// the plane has a solid section pi / 4 of the face, below the porosity cap, so the water carried
// makes up the rest and the cap gets P times the whole area, as a rigid piston does (1e-12).
TEST(CapPressure, ACapCoveringThePlaneGetsPressureTimesArea) {
  PoreWaterGrid grid = sealed_grid();
  ParticleArrays p;
  const double R = h / 8;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) p.add(Vec3((2 * i + 1) * R, (2 * j + 1) * R, h), R, 2650);
  grid.reset_pore_volume(p);
  const double P = 5000.0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) grid.set_pressure(grid.cells().index(i, j, 0), P);
  push_with_cap(grid, p);
  double total = 0;
  for (const Vec3& f : p.force) total += f.z();
  const double area = 4 * h * h;
  EXPECT_NEAR(total, P * area, 1e-12 * P * area);
}
