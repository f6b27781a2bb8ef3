#include "core/water/PoreWaterCoupling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/water/SkemptonB.hpp"

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double gw = 9810.0;
const Vec3 gravity(0.0, 0.0, -9.81);

WaterParameters water(double Ew, double k) {
  WaterParameters p;
  p.bulk_modulus = Ew;
  p.permeability = k;
  p.unit_weight = gw;
  return p;
}

Domain box(const Vec3& hi, bool periodic_x) {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = hi;
  d.periodic_x = periodic_x;
  return d;
}

void step(PoreWaterCoupling& model, ParticleArrays& p, const Domain& d, double dt) {
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, d, gravity, 0.0, dt, 1};
  model.add_forces(ctx);
}

// A bed filling cells 1 .. N-1 of a 1 x 1 x N column of cells (edge h): a lattice of spacing
// h/4 that repeats with the cell, so every bed cell holds the same solid volume although
// particles straddle the x (periodic) and y faces. Cell 0 is a water plenum.
ParticleArrays lattice_bed(double h, int N, double radius, double density) {
  ParticleArrays p;
  const double s = h / 4;
  for (int k = 0; k < 4 * (N - 1); ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) p.add(Vec3(i * s, (j + 0.5) * s, h + (k + 0.5) * s), radius, density);
  return p;
}

}  // namespace

TEST(PoreWaterCoupling, StillWaterGivesBuoyancy) {
  const Domain d = box(Vec3(1, 1, 1), true);
  PoreWaterCoupling model(PoreWaterGrid(d, 0.5, water(2.2e9, 1e-3)));
  ParticleArrays p;
  p.add(Vec3(0.5, 0.5, 0.5), 0.1, 2650.0);  // straddles 8 cells: the shares must add up
  step(model, p, d, 1e-4);
  const double V = 4.0 / 3.0 * pi * 1e-3;
  // Round-off: the shares sum to V within 1e-13 relative.
  EXPECT_NEAR(p.force[0].z(), gw * V, 1e-12 * gw * V);
  EXPECT_NEAR(p.force[0].x(), 0.0, 1e-12 * gw * V);
}

TEST(PoreWaterCoupling, UpwardSeepageForceAndTheCriticalGradient) {
  // Steady upward flow from a prescribed plenum pressure through the bed to the drained top:
  // uniform gradient i. Per unit bed volume the BedVolume form carries i gamma_w, the paper's form
  // i gamma_w (1 - n); equating with the submerged weight gives the heave gradients
  // (Gs - 1)(1 - n) and Gs - 1. Exact here (uniform porosity, linear head): tolerance round-off.
  const double h = 0.02, rho_s = 2650.0, Gs = rho_s * 9.81 / gw;
  const int N = 6;
  const Domain d = box(Vec3(h, h, N * h), true);
  for (SeepageForceForm form : {SeepageForceForm::BedVolume, SeepageForceForm::ParticleVolume}) {
    PoreWaterGrid grid(d, h, water(1e7, 1e-3));
    grid.set_drained(DomainFace::ZHigh);
    grid.set_prescribed_pressure(0, 100.0);
    grid.set_skeleton_porosity_cap(0.9);  // the lattice is looser (n = 0.64) than the default cap
    PoreWaterCoupling model(std::move(grid), {form});
    ParticleArrays p = lattice_bed(h, N, 0.0022, rho_s);
    step(model, p, d, 1e4);  // first call: reference pore volumes
    step(model, p, d, 1e4);  // each backward-Euler step cuts the distance to steady state by
    step(model, p, d, 1e4);  // PV / (Ew dt K) ~ 1e-6: steady to round-off
    const double i = 100.0 / (gw * (N - 0.5) * h);
    const double n = model.grid().porosity(2);
    for (int c = 2; c < N; ++c) ASSERT_NEAR(model.grid().porosity(c), n, 1e-12);
    double seepage = 0.0, submerged_weight = 0.0, bed = 0.0;
    for (std::size_t q = 0; q < p.size(); ++q) {
      const double V = p.volume(q);
      seepage += p.force[q].z() - gw * V;  // remove buoyancy
      submerged_weight += (rho_s * 9.81 - gw) * V;
      bed += V;
    }
    bed /= 1.0 - n;
    const double expected = form == SeepageForceForm::BedVolume ? i * gw * bed : i * gw * (1 - n) * bed;
    EXPECT_NEAR(seepage, expected, 1e-9 * expected);
    const double i_heave = i * submerged_weight / seepage;  // force is linear in i
    const double terzaghi = (Gs - 1) * (1 - n);
    std::printf("%s form: heave gradient %.4f, Terzaghi (Gs-1)(1-n) = %.4f (n = %.3f)\n",
                form == SeepageForceForm::BedVolume ? "BedVolume     " : "ParticleVolume", i_heave, terzaghi, n);
    if (form == SeepageForceForm::BedVolume)
      EXPECT_NEAR(i_heave, terzaghi, 1e-9 * terzaghi);
    else
      EXPECT_NEAR(i_heave, Gs - 1, 1e-9 * Gs);
  }
}

TEST(PoreWaterCoupling, ForceIsContinuousAsAParticleCrossesCells) {
  // Every cell at a fixed random pressure; a particle moves through faces, edges and corners.
  // A continuous force has jumps that shrink with the step (10x smaller step, ~10x smaller jump);
  // a discontinuity would not shrink.
  const Domain d = box(Vec3(0.3, 0.3, 0.3), true);
  PoreWaterGrid grid(d, 0.1, water(1e6, 1e-3));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) grid.set_prescribed_pressure(c, u(rng));
  ParticleArrays background;  // makes the porosity (and the BedVolume factor) vary by cell
  for (int i = 0; i < 60; ++i) background.add(Vec3(0.3 * (u(rng) + 100) / 200, 0.3 * (u(rng) + 100) / 200, 0.3 * (u(rng) + 100) / 200), 0.02, 2650.0);
  grid.set_skeleton_porosity_cap(0.9);
  PoreWaterCoupling model(std::move(grid), {SeepageForceForm::BedVolume});
  auto max_jump = [&](double ds) {
    double jump = 0.0;
    Vec3 prev = Vec3::Zero();
    for (int s = 0; s * ds <= 0.2; ++s) {
      ParticleArrays p = background;
      p.add(Vec3(0.05, 0.06, 0.07) + s * ds * Vec3(1, 0.8, 0.6).normalized(), 0.015, 2650.0);
      step(model, p, d, 1e-3);
      if (s > 0) jump = std::max(jump, (p.force.back() - prev).norm());
      prev = p.force.back();
    }
    return jump;
  };
  const double coarse = max_jump(1e-3), fine = max_jump(1e-4);
  EXPECT_GT(coarse, 0.0);
  EXPECT_LT(fine, coarse / 5.0) << coarse << " " << fine;
}

TEST(PoreWaterCoupling, AddedStiffnessBoundsTheUndrainedFaceMode) {
  // All particles straddling the face between two closed cells move together by delta (k = 0:
  // undrained): one cell is compressed, the other expanded; the restoring force per particle is
  // k delta. added_stiffness must bound it. It is an infinity-norm bound (all six faces of a cell
  // fully covered, both cells of a face gradient at their extreme), so it exceeds this one-face
  // mode by about 6 h^2 / A_face (8 here); 20x would mean the bound lost its meaning.
  for (WaterTransport transport : {WaterTransport::FixedCells, WaterTransport::WithSkeleton}) {
    const Domain d = box(Vec3(2, 1, 1), false);
    PoreWaterGrid grid(d, 1.0, water(1e6, 0.0));
    grid.set_transport(transport);
    grid.set_skeleton_porosity_cap(0.4);  // these cells are nearly empty; treat them as a skeleton
    PoreWaterCoupling model(std::move(grid));
    model.set_coupling_interval(1);  // the response within one step
    ParticleArrays p;
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) p.add(Vec3(1.0, 0.125 + 0.25 * j, 0.125 + 0.25 * k), 0.12, 2650.0);
    const double bound = model.added_stiffness(p);
    step(model, p, d, 1e-3);
    const std::vector<Vec3> before = p.force;
    const double delta = 1e-5, dt = 1e-3;
    for (std::size_t q = 0; q < p.size(); ++q) {
      p.velocity[q] = Vec3(delta / dt, 0, 0);
      p.position[q].x() += delta;
    }
    step(model, p, d, dt);
    double restoring = 0.0;
    for (std::size_t q = 0; q < p.size(); ++q) restoring -= (p.force[q].x() - before[q].x());
    const double measured = restoring / (p.size() * delta);
    std::printf("%s: face mode stiffness %.4e N/m, added_stiffness %.4e N/m (ratio %.1f)\n",
                transport == WaterTransport::FixedCells ? "fixed cells  " : "with skeleton", measured, bound,
                bound / measured);
    EXPECT_GT(measured, 0.0);
    EXPECT_LE(measured, bound);
    EXPECT_GE(measured, bound / 20.0);
  }
}

TEST(SkemptonB, FromPorosityAndModuli) {
  EXPECT_DOUBLE_EQ(skempton_B(0.4, 1e8, 2.2e9), 1.0 / (1.0 + 0.4 * 1e8 / 2.2e9));
  EXPECT_LT(skempton_B(0.4, 1e8, 1e6), 0.03);  // a packing-stage Ew: far from undrained
  EXPECT_THROW(skempton_B(1.2, 1e8, 2.2e9), std::invalid_argument);
}
