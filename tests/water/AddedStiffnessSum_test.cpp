// The stable time step with two models on the same grains: pore water and a membrane both push a
// side grain, so their springs act in parallel and the bound must add them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/integration/Simulation.hpp"
#include "core/water/MembranePressure.hpp"
#include "core/water/PoreWaterCoupling.hpp"

using namespace liqdem;

namespace {
constexpr double pi = std::numbers::pi;
}  // namespace

// Three equal grains in a closed 2 x 2 x 2 grid, two of them on the membrane sides. The water's
// bound with the paper's seepage form (factor 1) on fixed cells (nothing carried) is
// 12 V Ew h / PV_min; the membrane's Ew A_g h^2 / PV_min, A_g = pi (d_max + a / sqrt 2)^2 the
// tiles within a grain's reach (MembranePressure_test derives it). With kn = 1e4, ks = 0.8e4 the contacts' k_c is
// 3.5 ks = 2.8e4 N/m, so dt = 2 / sqrt((24 k_c + k_water + k_membrane) / m). Only round-off
// separates the two sides: 1e-12.
TEST(AddedStiffness, TheStableStepSumsTheModelsOnOneGrain) {
  const double h = 0.01, r = 0.002, Ew = 2.2e8;
  const Domain domain{Vec3::Zero(), Vec3(2 * h, 2 * h, 2 * h), true};
  ParticleArrays p;
  p.add(Vec3(0.5 * h, 0.3 * h, 0.5 * h), r, 2650);
  p.add(Vec3(1.5 * h, 1.7 * h, 1.5 * h), r, 2650);
  p.add(Vec3(1.5 * h, 0.5 * h, 0.5 * h), r, 2650);
  p.type[0] = ParticleType::SideNegY;
  p.type[1] = ParticleType::SidePosY;

  WaterParameters w;
  w.bulk_modulus = Ew;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  PoreWaterGrid grid(domain, h, w);
  grid.set_transport(WaterTransport::FixedCells);
  grid.reset_pore_volume(p);
  // The water's bound takes the cells' pores from the solid alone, the membrane's inside it.
  auto smallest_pore = [&] {
    double v = grid.cells().cell_volume();
    for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) v = std::min(v, grid.pore_volume(c));
    return v;
  };
  const double min_pore = smallest_pore();
  grid.enclose_in_membrane(p, 2, r, 2 * r);
  const double min_inside = smallest_pore();
  auto water = std::make_unique<PoreWaterCoupling>(std::move(grid),
                                                   PoreWaterCouplingOptions{SeepageForceForm::ParticleVolume});
  auto membrane = std::make_unique<MembranePressure>(water->grid());

  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 1e4;
  c.shear_stiffness = 0.8e4;
  c.damping_ratio = 0;
  Simulation sim(domain, p, c, {}, SimulationSettings{});
  const double m = p.mass[0];
  const double contacts = 24 * 2.8e4;
  const double k_water = 12 * p.volume(0) * Ew * h / min_pore;
  const double reach = 2 * r + 0.5 * std::sqrt(2.0) * (h / 5);  // tiles of h / 5 (the median radius)
  const double k_membrane = Ew * pi * reach * reach * h * h / min_inside;
  EXPECT_NEAR(water->added_stiffness(p), k_water, 1e-12 * k_water);
  EXPECT_NEAR(membrane->added_stiffness(p), k_membrane, 1e-12 * k_membrane);

  sim.add_model(std::move(water));
  sim.add_model(std::move(membrane));
  const double expected = 2.0 / std::sqrt((contacts + k_water + k_membrane) / m);
  EXPECT_NEAR(sim.stable_time_step(), expected, 1e-12 * expected);
  // The larger alone would allow a longer step: the sum is what makes the test able to fail.
  EXPECT_LT(expected, 2.0 / std::sqrt((contacts + std::max(k_water, k_membrane)) / m) * (1 - 1e-6));
}
