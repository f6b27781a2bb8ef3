#include "core/water/CapPressure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace liqdem;

namespace {

constexpr double h = 0.01;  // cell edge
const Vec3 gravity(0.0, 0.0, -9.81);

const Domain grid_domain{Vec3::Zero(), Vec3(2 * h, 2 * h, 2 * h), true};

// A 2 x 2 x 2 grid of cells, closed (k = 0), with the cap `cap` held over the face plane z = h.
PoreWaterGrid capped_grid(const ParticleArrays& p, const std::vector<std::uint32_t>& cap) {
  WaterParameters w;
  w.bulk_modulus = 2.2e8;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  PoreWaterGrid grid(grid_domain, h, w);
  grid.reset_pore_volume(p);
  std::vector<char> in_cap(p.size(), 0);
  for (std::uint32_t i : cap) in_cap[i] = 1;
  grid.hold_specimen_under_cap(1, std::move(in_cap));
  return grid;
}

// The forces of an engaged cap on the plane z = h, alone.
void push_with_cap(const PoreWaterGrid& grid, ParticleArrays& p, std::vector<std::uint32_t> members) {
  CapPressure cap(grid, 1, std::move(members));
  cap.engage();
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, grid_domain, gravity, 0.0, 1e-6, 1};
  cap.add_forces(ctx);
}

}  // namespace

// Reciprocity, cell by cell: the cap's force per unit pressure in one cell below is the water
// volume the cap's downward motion takes from that cell, dV / dz, measured from the grid's own
// eq. (1) and carried water. Moving the cap down by delta in a closed grid (k = 0) raises each
// cell's pressure by Ew dV / PV; the energy the water stores then equals the work of the force to
// O(delta), so the coupling is symmetric. The one-grain cap crosses the plane over one face only;
// the piston still takes h^2 delta from each of the four cells. Finite difference over
// delta = 1e-6 h: 1e-4.
TEST(CapPressure, ForcePerPressureIsTheVolumeTheCapTakesFromBelow) {
  for (const double offset : {0.0, 0.3, -0.6}) {
    ParticleArrays p;
    const double r = 0.002;
    p.add(Vec3(0.5 * h, 0.5 * h, h + offset * r), r, 2650);
    p.add(Vec3(1.3 * h, 1.4 * h, 0.5 * h), 0.003, 2650);  // a specimen grain, untouched by the cap
    PoreWaterGrid grid = capped_grid(p, {0});
    std::vector<double> pv(4);
    for (std::size_t c = 0; c < 4; ++c) pv[c] = grid.pore_volume(c);
    const double Ew = grid.parameters().bulk_modulus;

    const double dt = 1e-4, delta = 1e-6 * h;
    p.velocity[0] = Vec3(0, 0, -delta / dt);
    p.position[0].z() -= delta;
    grid.advance(p, dt);
    std::vector<double> taken(4);
    for (std::size_t c = 0; c < 4; ++c) taken[c] = grid.pressure(c) * pv[c] / Ew;
    for (std::size_t c = 0; c < 4; ++c) {
      EXPECT_NEAR(taken[c] / delta, h * h, 1e-4 * h * h) << "offset " << offset << " cell " << c;
      for (std::size_t b = 0; b < 4; ++b) grid.set_pressure(b, b == c ? 1000.0 : 0.0);
      push_with_cap(grid, p, {0});
      EXPECT_NEAR(p.force[0].z() / 1000.0, taken[c] / delta, 1e-4 * h * h) << "offset " << offset << " cell " << c;
      EXPECT_EQ(p.force[1].z(), 0.0);
    }
  }
}

// A cap that covers the plane, a square lattice of spheres of radius R at spacing 2R centred on
// it, gets P times the whole area, as a rigid piston does, and so does a single grain over one
// face of four: the rest of the plane is the membrane fixed to the cap (1e-12).
TEST(CapPressure, TheCapGetsPressureTimesArea) {
  const double P = 5000.0, area = 4 * h * h;
  auto total_force = [&](const ParticleArrays& grains) {
    ParticleArrays p = grains;
    std::vector<std::uint32_t> all(p.size());
    for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    PoreWaterGrid grid = capped_grid(p, all);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) grid.set_pressure(grid.cells().index(i, j, 0), P);
    push_with_cap(grid, p, all);
    double total = 0;
    for (const Vec3& f : p.force) total += f.z();
    return total;
  };
  ParticleArrays lattice;
  const double R = h / 8;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) lattice.add(Vec3((2 * i + 1) * R, (2 * j + 1) * R, h), R, 2650);
  EXPECT_NEAR(total_force(lattice), P * area, 1e-12 * P * area);
  ParticleArrays one;
  one.add(Vec3(0.5 * h, 0.5 * h, h + 0.001), 0.002, 2650);
  EXPECT_NEAR(total_force(one), P * area, 1e-12 * P * area);
}
