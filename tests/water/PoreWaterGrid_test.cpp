#include "core/water/PoreWaterGrid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "core/verification/WaterCases.hpp"
#include "core/water/SolidVolumeInCell.hpp"

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;

WaterParameters water(double Ew, double k, double gamma_w = 9810.0) {
  WaterParameters p;
  p.bulk_modulus = Ew;
  p.permeability = k;
  p.unit_weight = gamma_w;
  return p;
}

Domain box(const Vec3& hi, bool periodic_x = false) {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = hi;
  d.periodic_x = periodic_x;
  return d;
}

// One fixed sphere at the centre of every cell, so every cell has the same porosity.
ParticleArrays sphere_per_cell(const CellGrid& g, double radius_fraction) {
  ParticleArrays p;
  for (std::size_t c = 0; c < g.cell_count(); ++c) p.add(g.centre(c), radius_fraction * g.h, 2650.0);
  return p;
}

// Terzaghi's column: core/verification/WaterCases.hpp, which `liqdem verify` sweeps too.
using verification::column_diffusion_error;

}  // namespace

TEST(PoreWaterGrid, ParametersAreValidatedByName) {
  const Domain d = box(Vec3(1, 1, 1));
  try {
    PoreWaterGrid(d, 0.5, water(1e6, -1.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("permeability"), std::string::npos) << e.what();
  }
  WaterParameters missing;
  missing.bulk_modulus = 1e6;
  missing.permeability = 1e-3;
  try {
    PoreWaterGrid(d, 0.5, missing);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unit_weight"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PoreWaterGrid(d, 0.3, water(1e6, 1e-3)), std::invalid_argument);  // 1 / 0.3 is not whole
  PoreWaterGrid periodic(box(Vec3(1, 1, 1), true), 0.5, water(1e6, 1e-3));
  EXPECT_THROW(periodic.set_drained(DomainFace::XLow), std::invalid_argument);
  periodic.set_prescribed_pressure(0, 10.0);
  EXPECT_THROW(periodic.set_inflow(0, 1e-6), std::invalid_argument);
  EXPECT_THROW(periodic.set_pressure(0, 1.0), std::invalid_argument);
}

TEST(PoreWaterGrid, VolumesAndVoidRatioComeFromTheExactSphereVolumes) {
  PoreWaterGrid grid(box(Vec3(2, 1, 1)), 1.0, water(1e6, 0.0));
  ParticleArrays p;
  p.add(Vec3(0.5, 0.5, 0.5), 0.3, 2650.0);  // inside cell 0
  p.add(Vec3(1.0, 0.5, 0.5), 0.2, 2650.0);  // half in each cell
  grid.reset_pore_volume(p);
  const double v0 = 4.0 / 3.0 * pi * 0.027, v1 = 4.0 / 3.0 * pi * 0.008;
  // Round-off only: a handful of operations on O(1) volumes.
  EXPECT_NEAR(grid.solid_volume(0), v0 + v1 / 2, 1e-14);
  EXPECT_NEAR(grid.pore_volume(1), 1.0 - v1 / 2, 1e-14);
  EXPECT_NEAR(grid.void_ratio(0), (1.0 - v0 - v1 / 2) / (v0 + v1 / 2), 1e-13);
  EXPECT_NEAR(grid.porosity(1), 1.0 - v1 / 2, 1e-14);
  ParticleArrays none;
  grid.reset_pore_volume(none);
  EXPECT_TRUE(std::isinf(grid.void_ratio(0)));
}

TEST(PoreWaterGrid, UndrainedPressureFollowsEquationOne) {
  // k = 0: no flow, so each cell's pressure change is exactly eq. (1) with the exact volumes.
  for (WaterUpdate update : {WaterUpdate::Explicit, WaterUpdate::Implicit}) {
    const double Ew = 2.2e9;
    PoreWaterGrid grid(box(Vec3(2, 1, 1)), 1.0, water(Ew, 0.0), update);
    ParticleArrays p;
    p.add(Vec3(0.75, 0.5, 0.5), 0.2, 2650.0);
    grid.reset_pore_volume(p);
    const double pv0 = grid.pore_volume(0), pv1 = grid.pore_volume(1);
    p.position[0].x() = 0.9;  // now 0.1 beyond the face into cell 1
    grid.advance(p, 1e-3);
    const double cap = pi / 3.0 * (0.2 - 0.1) * (0.2 - 0.1) * (0.4 + 0.1);
    EXPECT_NEAR(grid.pore_volume(1), pv1 - cap, 1e-15);
    // Relative 1e-12: eq. (1) is two roundings of a product; the volumes are exact closed forms.
    EXPECT_NEAR(grid.pressure(1), (pv1 - grid.pore_volume(1)) / pv1 * Ew, 1e-12 * Ew * cap / pv1);
    EXPECT_NEAR(grid.pressure(0), (pv0 - grid.pore_volume(0)) / pv0 * Ew, 1e-12 * Ew * cap / pv0);
    EXPECT_LT(grid.pressure(0), 0.0);
  }
}

TEST(PoreWaterGrid, ExplicitLimitIsTheThreeDimensionalDiffusionLimit) {
  // Interior cell of a grid with no particles (n = 1): dt <= h^2 / (6 c), c = k Ew / gamma_w.
  const double h = 0.1, Ew = 1e6, k = 1e-3, gw = 9810.0;
  PoreWaterGrid grid(box(Vec3(0.4, 0.3, 0.3), true), h, water(Ew, k, gw), WaterUpdate::Explicit);
  grid.reset_pore_volume(ParticleArrays{});
  const double c = k * Ew / gw;
  EXPECT_NEAR(grid.explicit_stable_time_step(), h * h / (6 * c), 1e-12 * h * h / (6 * c));
}

TEST(PoreWaterGrid, ExplicitLimitIsSharpForTheFastestMode) {
  // A periodic ring of cells with the checkerboard pressure: forward Euler multiplies it by
  // 1 - dt lambda_max, which is exactly -1 at the limit (neither grows nor decays), so the
  // limit is neither loose nor conservative.
  const double h = 0.1;
  PoreWaterGrid grid(box(Vec3(0.8, 0.1, 0.1), true), h, water(1e6, 1e-3), WaterUpdate::Explicit);
  grid.reset_pore_volume(ParticleArrays{});
  for (std::size_t c = 0; c < 8; ++c) grid.set_pressure(c, c % 2 ? 1.0 : -1.0);
  grid.advance(ParticleArrays{}, grid.explicit_stable_time_step());
  for (std::size_t c = 0; c < 8; ++c) EXPECT_NEAR(grid.pressure(c), c % 2 ? -1.0 : 1.0, 1e-12);
}

TEST(PoreWaterGrid, ExplicitSubStepsToItsLimitAndRefusesBeyondTheMaximum) {
  const double h = 0.1;
  const WaterParameters w = water(1e6, 1e-3);
  auto make = [&] {
    PoreWaterGrid g(box(Vec3(0.4, 0.3, 0.3), true), h, w, WaterUpdate::Explicit);
    g.set_drained(DomainFace::ZHigh);
    g.reset_pore_volume(ParticleArrays{});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t c = 0; c < g.cells().cell_count(); ++c) g.set_pressure(c, u(rng));
    return g;
  };
  PoreWaterGrid once = make(), manual = make();
  const double limit = once.explicit_stable_time_step();
  const double dt = 3.5 * limit;
  EXPECT_EQ(once.explicit_substeps(dt), 4);
  once.advance(ParticleArrays{}, dt);
  for (int s = 0; s < 4; ++s) manual.advance(ParticleArrays{}, dt / 4);
  for (std::size_t c = 0; c < once.cells().cell_count(); ++c) EXPECT_EQ(once.pressure(c), manual.pressure(c)) << c;

  once.set_max_explicit_substeps(3);
  try {
    once.advance(ParticleArrays{}, dt);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("stable step"), std::string::npos) << what;
    EXPECT_NE(what.find("implicit"), std::string::npos) << what;
  }
}

TEST(PoreWaterGrid, ExplicitRefusesRealWaterWithHighPermeability) {
  PoreWaterGrid grid(box(Vec3(0.05, 0.05, 0.05), true), 0.01, water(2.2e9, 1.0), WaterUpdate::Explicit);
  grid.reset_pore_volume(ParticleArrays{});
  EXPECT_LT(grid.explicit_stable_time_step(), 1e-9);
  EXPECT_THROW(grid.advance(ParticleArrays{}, 1e-6), std::runtime_error);
}

TEST(PoreWaterGrid, ImplicitIsStableWithRealWaterAndHighPermeability) {
  // Ew = 2.2 GPa, k = 1 m/s, moving particles, dt five orders above the explicit limit. Backward
  // Euler with an M-matrix cannot create a new extremum, so |P| stays within the largest of the
  // initial |P| and the pressures the particle motion itself induces (eq. (1), bounded below).
  const double h = 0.01;
  PoreWaterGrid grid(box(Vec3(0.05, 0.04, 0.04), true), h, water(2.2e9, 1.0), WaterUpdate::Implicit);
  grid.set_drained(DomainFace::ZHigh);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 0.05), uyz(0.002, 0.038), jitter(-1e-6, 1e-6);
  ParticleArrays p;
  for (int i = 0; i < 150; ++i) p.add(Vec3(ux(rng), uyz(rng), uyz(rng)), 0.0015, 2650.0);
  grid.reset_pore_volume(p);
  const double dt = 1e-5;
  EXPECT_GT(dt / grid.explicit_stable_time_step(), 1e5);
  for (std::size_t c = 0; c < grid.cells().cell_count(); ++c) grid.set_pressure(c, 1e4 * std::sin(double(c)));
  double largest = 1e4;
  for (int s = 0; s < 200; ++s) {
    for (auto& x : p.position) x += Vec3(jitter(rng), jitter(rng), jitter(rng));
    grid.advance(p, dt);
    double m = 0.0;
    for (double P : grid.pressures()) {
      ASSERT_TRUE(std::isfinite(P));
      m = std::max(m, std::abs(P));
    }
    EXPECT_LE(m, largest * 1.0001 + 2.2e9 * 1e-6) << "step " << s;  // + one step's eq.(1) scale
    largest = std::max(m, 1.0);
  }
  EXPECT_LT(largest, 1e3);  // drained: the initial field has decayed
}

TEST(PoreWaterGrid, ColumnDiffusionMatchesTerzaghiFourierSeries) {
  // Cell-centred finite volumes are second order in h; backward Euler first order in dt. At 20
  // cells and dT = 1e-3 both errors are well under 1 %, the column_diffusion case's tolerance.
  const double implicit_error = column_diffusion_error(20, 1e-3, WaterUpdate::Implicit);
  const double explicit_error = column_diffusion_error(20, 1.0 / 1000, WaterUpdate::Explicit);  // limit: dT = 1/800
  std::printf("column N = 20: max |P - P_exact| / P0 implicit %.2e, explicit %.2e\n", implicit_error, explicit_error);
  EXPECT_LE(implicit_error, 0.01);
  EXPECT_LE(explicit_error, 0.01);
}

TEST(PoreWaterGrid, ColumnDiffusionConvergesWithCellSizeAndTimeStep) {
  std::printf("   N    dT        error (explicit, dT = 0.4 / N^2)\n");
  double previous = 1.0;
  for (int N : {10, 20, 40, 80}) {
    const double dT = 0.05 / std::ceil(0.05 / (0.4 / (N * N)));
    const double e = column_diffusion_error(N, dT, WaterUpdate::Explicit);
    std::printf("%4d  %.2e  %.3e\n", N, dT, e);
    // Second order in h (dt follows h^2): halving h cuts the error ~4x once asymptotic (from
    // N = 10 on; measured 3.7x and 4.0x); 3x leaves room for the initial discontinuity.
    if (N > 10) {
      EXPECT_LT(e, previous / 3.0) << N;
    }
    previous = e;
  }
  std::printf("   N    dT        error (implicit)\n");
  previous = 1.0;
  for (double dT : {0.01, 0.005, 0.0025, 0.00125}) {
    const double e = column_diffusion_error(40, dT, WaterUpdate::Implicit);
    std::printf("%4d  %.2e  %.3e\n", 40, dT, e);
    // First order in dt: halving dt should halve the error; 1.6x allows the spatial error floor.
    EXPECT_LT(e, previous / 1.6) << dT;
    previous = e;
  }
}

TEST(PoreWaterGrid, SteadyDarcyFlowThroughAColumn) {
  // Prescribed P at the bottom cell, drained top: a linear head over (N - 1/2) h, so the flow out
  // is q = k A (P / gamma_w) / ((N - 1/2) h), exact for the finite-volume scheme.
  const int N = 8;
  const double h = 0.05, k = 2e-4, gw = 9810.0, P = 5e3;
  PoreWaterGrid grid(box(Vec3(h, h, N * h)), h, water(1e8, k, gw));
  grid.set_drained(DomainFace::ZHigh);
  grid.reset_pore_volume(ParticleArrays{});
  grid.set_prescribed_pressure(0, P);
  const double dt = 1e4;  // far beyond the relaxation time: one step reaches the steady state
  grid.advance(ParticleArrays{}, dt);
  grid.reset_balance();
  grid.advance(ParticleArrays{}, dt);
  const double q = k * h * h * (P / gw) / ((N - 0.5) * h);
  // 1e-9: the steady state is reached to (relaxation time / dt) ~ 1e-10 after two steps.
  EXPECT_NEAR(grid.balance().drained / dt, q, 1e-9 * q);
  EXPECT_NEAR(grid.balance().injected / dt, q, 1e-9 * q);
  for (int c = 1; c < N; ++c) EXPECT_NEAR(grid.pressure(c), P * (N - 0.5 - c) / (N - 0.5), 1e-9 * P);
}

TEST(PoreWaterGrid, WaterCrossesThePeriodicFace) {
  // A pressure bump in cell 0 of a periodic ring spreads equally to cells 1 and nx-1.
  PoreWaterGrid grid(box(Vec3(0.6, 0.1, 0.1), true), 0.1, water(1e6, 1e-3));
  grid.reset_pore_volume(ParticleArrays{});
  grid.set_pressure(0, 100.0);
  grid.advance(ParticleArrays{}, 0.01);
  EXPECT_GT(grid.pressure(5), 1.0);
  EXPECT_NEAR(grid.pressure(5), grid.pressure(1), 1e-12 * 100.0);
  EXPECT_NEAR(std::abs(grid.balance().residual()), 0.0, 1e-20);
}

TEST(PoreWaterGrid, UndrainedCompressionOfASkeletonGivesEwTimesStrainOverPorosity) {
  // A column compressed affinely (z -> z (1 - eps), velocity -eps z / dt), k = 0. Lagrangian
  // (Skempton, rigid grains): dP = Ew eps / n. Fixed cells see only the solid entering them,
  // (1 - n) eps V, so the paper's transport gives Ew (1 - n) eps / n; carrying the water with the
  // grains restores Ew eps / n. The lattice (16 spheres per layer, 4 layers per cell, spacing s)
  // puts one layer a distance delta above each face with delta^2 = r^2 - 4 r^3 / (3 s), so a face
  // cuts the same solid fraction as the volume holds, as in a random packing. Tolerance 1e-3:
  // second-order terms in eps = 1e-5 and the lattice's O(eps) shift of delta.
  const int N = 6;
  const double h = 0.04, s = h / 4, r = 0.45 * s, delta = std::sqrt(r * r - 4 * r * r * r / (3 * s));
  const double eps = 1e-5, dt = 1.0, Ew = 1e8;
  for (WaterTransport transport : {WaterTransport::WithSkeleton, WaterTransport::FixedCells}) {
    PoreWaterGrid grid(box(Vec3(h, h, N * h), true), h, water(Ew, 0.0));
    grid.set_transport(transport);
    grid.set_skeleton_porosity_cap(0.9);  // the lattice (n = 0.62) is looser than the default cap
    ParticleArrays p;
    for (int k = 0; k < 4 * N; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) p.add(Vec3((i + 0.5) * s, (j + 0.5) * s, (k / 4) * h + delta + (k % 4) * s), r, 2650.0);
    grid.reset_pore_volume(p);
    const double n = grid.porosity(2);
    for (std::size_t q = 0; q < p.size(); ++q) {
      p.velocity[q] = Vec3(0, 0, -eps * p.position[q].z() / dt);
      p.position[q] += dt * p.velocity[q];
    }
    grid.advance(p, dt);
    const double expected = transport == WaterTransport::WithSkeleton ? Ew * eps / n : Ew * (1 - n) * eps / n;
    // Cells whose neighbours hold the same solid (the top cell has no layer reaching in from above).
    for (int c = 1; c < N - 2; ++c) EXPECT_NEAR(grid.pressure(c), expected, 1e-3 * expected) << c;
    std::printf("%s: interior dP / (Ew eps / n) = %.4f (n = %.3f)\n",
                transport == WaterTransport::WithSkeleton ? "with skeleton" : "fixed cells  ", grid.pressure(2) / (Ew * eps / n), n);
  }
}

TEST(PoreWaterGrid, ClosedSystemConservesWaterVolume) {
  // Stored change must be zero up to round-off of the sums of O(|dPV|) terms (1e-12 of the
  // volume moved in and out of cells). The scene: core/verification/WaterCases.hpp.
  const double r_implicit = verification::closed_box_water_residual(WaterUpdate::Implicit, 2.2e9, 1.0);
  std::printf("closed system, implicit Ew 2.2e9 k 1: residual %.3e of the volume moved\n", r_implicit);
  EXPECT_LE(r_implicit, 1e-12);
  const double r_explicit = verification::closed_box_water_residual(WaterUpdate::Explicit, 1e5, 1e-4);
  std::printf("closed system, explicit Ew 1e5 k 1e-4: residual %.3e of the volume moved\n", r_explicit);
  EXPECT_LE(r_explicit, 1e-12);
}

TEST(PoreWaterGrid, InjectedVolumeIsStoredOrDrained) {
  // Inflow into one cell, drained top: injected = stored + drained, to round-off (1e-12 of the
  // injected volume); once steady, the drained rate equals the inflow rate.
  for (WaterUpdate update : {WaterUpdate::Implicit, WaterUpdate::Explicit}) {
    const double h = 0.02, rate = 1e-7;
    PoreWaterGrid grid(box(Vec3(0.1, 0.1, 0.1), true), h, water(1e5, 1e-3), update);
    grid.set_max_explicit_substeps(1000);
    grid.set_drained(DomainFace::ZHigh);
    const ParticleArrays p = sphere_per_cell(grid.cells(), 0.35);
    grid.reset_pore_volume(p);
    grid.set_inflow(grid.cells().index(2, 2, 0), rate);
    const double dt = 0.01;
    for (int s = 0; s < 300; ++s) grid.advance(p, dt);
    const WaterVolumeBalance& b = grid.balance();
    std::printf("%s: injected %.4e stored %.4e drained %.4e residual %.2e m^3\n",
                update == WaterUpdate::Implicit ? "implicit" : "explicit", b.injected, b.stored, b.drained, b.residual());
    EXPECT_NEAR(b.injected, 300 * dt * rate, 1e-12 * b.injected);
    EXPECT_GT(b.stored, 0.0);
    EXPECT_GT(b.drained, 0.0);
    EXPECT_LE(std::abs(b.residual()), 1e-12 * b.injected);
  }
}

TEST(PoreWaterGrid, SealedPlanePassesNoFlowAndGivesNoGradient) {
  // Prescribed P at the bottom of a drained column sealed at plane 4: below the seal the water
  // stands at P, above it drains to zero, and nothing flows (exact: no face conducts across).
  const int N = 8;
  const double h = 0.05, P = 5e3;
  PoreWaterGrid grid(box(Vec3(h, h, N * h)), h, water(1e8, 2e-4));
  grid.set_drained(DomainFace::ZHigh);
  grid.seal_faces(2, 4);
  grid.reset_pore_volume(ParticleArrays{});
  grid.set_prescribed_pressure(0, P);
  for (int s = 0; s < 3; ++s) grid.advance(ParticleArrays{}, 1e4);
  for (int c = 1; c < 4; ++c) EXPECT_NEAR(grid.pressure(c), P, 1e-9 * P);
  for (int c = 4; c < N; ++c) EXPECT_NEAR(grid.pressure(c), 0.0, 1e-9 * P);
  EXPECT_EQ(grid.balance().drained, 0.0);
  std::vector<Vec3> low, high;
  grid.face_pressure_gradients(low, high);
  EXPECT_EQ(high[3].z(), 0.0);
  EXPECT_EQ(low[4].z(), 0.0);
  EXPECT_NEAR(high[N - 1].z(), 0.0, 1e-9 * P / h);  // the drained top still acts on its cell

  grid.clear_seals();
  grid.advance(ParticleArrays{}, 1e4);
  EXPECT_GT(grid.pressure(5), 0.1 * P);
  EXPECT_THROW(grid.seal_faces(2, 0), std::invalid_argument);
  EXPECT_THROW(grid.seal_faces(2, N), std::invalid_argument);
}

TEST(PoreWaterGrid, SealedPlaneLetsTheGrainsCarryTheirWaterAcross) {
  // A grain crossing a sealed plane into a closed cell with no Darcy flow (k = 0) gives the same
  // pressure rise as with the plane open, bit for bit: the seal stops flow, not the water that
  // moves with the grains (a cap moving in displaces its pores' water too). That rise exceeds
  // eq. (1) for the solid alone, Ew (PV_old - PV_new) / PV_old, by the carried water.
  const double h = 0.01, Ew = 1e6, r = 0.003;
  auto pressure_rise = [&](bool sealed) {
    PoreWaterGrid grid(box(Vec3(h, h, 2 * h)), h, water(Ew, 0.0));
    if (sealed) grid.seal_faces(2, 1);
    ParticleArrays p;
    p.add(Vec3(0.5 * h, 0.5 * h, h + 0.5 * r), r, 2650.0);
    grid.reset_pore_volume(p);
    const double pore_before = grid.pore_volume(0);
    const double dz = 0.2 * r, dt = 1e-3;
    p.velocity[0] = Vec3(0, 0, -dz / dt);
    p.position[0].z() -= dz;
    grid.advance(p, dt);
    return std::pair{grid.pressure(0), Ew * (pore_before - grid.pore_volume(0)) / pore_before};
  };
  const auto [sealed, solid_only] = pressure_rise(true);
  EXPECT_EQ(sealed, pressure_rise(false).first);
  EXPECT_GT(sealed, 1.5 * solid_only);
}

TEST(PoreWaterGrid, ImplicitStepOnALargeGridDecaysAModeAsBackwardEulerDoes) {
  // A closed box of 16^3 empty cells: P = prod_d cos(pi (i_d + 1/2) / n) is an eigenvector of the
  // cell-centred Laplacian with impermeable faces, K P = T sum_d (2 - 2 cos(pi / n)) P, so each
  // backward Euler step multiplies it by exactly 1 / (1 + dt T / D sum_d (...)), D = PV / Ew.
  // dt T / D = 1 (the torsion stage's water, docs/speed.md) lets the conjugate gradient bound its
  // iterations below one factorisation's work: the solve must be the iterative one here. Its
  // residual of 1e-12 of the right-hand side bounds each step's error by 1e-12 |b| / lambda_min(A)
  // <= 1e-12 |P|_2 (closed and uniform: lambda_min(A) = D, the constant mode, and |b| <= D |P|),
  // and with a uniform D no step amplifies an earlier error (A^-1 D is symmetric, norm below 1).
  const int n = 16;
  const double h = 0.01, Ew = 1e6, gw = 9810.0;
  const double D = h * h * h / Ew, T_over_k = h / gw;
  const double dt = 1e-3, k = D / (dt * T_over_k);
  PoreWaterGrid grid(box(Vec3(n * h, n * h, n * h)), h, water(Ew, k, gw));
  grid.reset_pore_volume(ParticleArrays{});
  const CellGrid& g = grid.cells();
  std::vector<double> mode(g.cell_count());
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    const auto ijk = g.ijk(c);
    mode[c] = 1e4 * std::cos(pi * (ijk[0] + 0.5) / n) * std::cos(pi * (ijk[1] + 0.5) / n) * std::cos(pi * (ijk[2] + 0.5) / n);
    grid.set_pressure(c, mode[c]);
  }
  const double factor = 1.0 / (1.0 + dt * k * T_over_k / D * 3.0 * (2.0 - 2.0 * std::cos(pi / n)));
  const int steps = 20;
  for (int s = 0; s < steps; ++s) grid.advance(ParticleArrays{}, dt);
  EXPECT_EQ(grid.iterated_implicit_steps(), steps);
  EXPECT_GT(grid.conjugate_gradient_iterations(), 0);
  const double decay = std::pow(factor, steps);
  double worst = 0.0;
  for (std::size_t c = 0; c < g.cell_count(); ++c) worst = std::max(worst, std::abs(grid.pressure(c) - decay * mode[c]));
  std::printf("16^3 closed box, %d steps: decay %.6f, max |P - exact| %.2e Pa of 1e4, %lld CG iterations\n", steps, decay,
              worst, grid.conjugate_gradient_iterations());
  double norm = 0.0;
  for (double m : mode) norm += m * m;
  norm = std::sqrt(norm);
  EXPECT_LT(worst, steps * 1e-12 * norm);
  // What it gives (6e-10 Pa) with a margin of 16: a tolerance a hundred times looser (1e-10) gives
  // 4.9e-8 Pa and fails (the referee's mutation).
  EXPECT_LT(worst, 1e-8);
  // Closed: the water stored is minus the sum of the residual, at most sqrt(cells) 1e-12 |b|_2 a
  // step, |b|_2 <= D |P|_2.
  EXPECT_LT(std::abs(grid.balance().residual()), steps * std::sqrt(double(g.cell_count())) * 1e-12 * D * norm);
}
