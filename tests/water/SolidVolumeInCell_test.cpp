#include "core/water/SolidVolumeInCell.hpp"
#include "core/water/Arctangent.hpp"
#include "core/water/SolidFaceFlux.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;
double sphere_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }
double cap_volume(double r, double c) { return pi / 3.0 * (r - c) * (r - c) * (2.0 * r + c); }  // z >= c

// 16-point Gauss-Legendre on [a, b].
template <class F>
double gauss16(F&& f, double a, double b) {
  static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274, 0.6178762444026438,
                              0.7554044083550030, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499};
  static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025, 0.1495959888165767,
                              0.1246289712555339, 0.0951585116824928, 0.0622535239386479, 0.0271524594117541};
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  double s = 0.0;
  for (int i = 0; i < 8; ++i) s += w[i] * (f(m - h * x[i]) + f(m + h * x[i]));
  return s * h;
}

// Integrates f over [a, b] split at the given kinks, each piece in `pieces` Gauss panels after
// the substitution x = lo + (hi - lo) s^2 (3 - 2 s), which makes the (x - kink)^(1/2) and
// (x - kink)^(3/2) behaviour of the sphere's chord and section areas smooth in s.
template <class F>
double integrate(F&& f, double a, double b, std::vector<double> kinks, int pieces) {
  kinks.push_back(a);
  kinks.push_back(b);
  std::sort(kinks.begin(), kinks.end());
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < kinks.size(); ++i) {
    const double lo = std::max(a, kinks[i]), hi = std::min(b, kinks[i + 1]);
    if (hi <= lo) continue;
    auto g = [&](double t) { return f(lo + (hi - lo) * t * t * (3.0 - 2.0 * t)) * (hi - lo) * 6.0 * t * (1.0 - t); };
    for (int p = 0; p < pieces; ++p) s += gauss16(g, double(p) / pieces, double(p + 1) / pieces);
  }
  return s;
}

// Independent reference: the volume as a double integral of the chord length of the sphere in z,
// over y (substituted y = rho sin(theta) so the integrand has no square-root end points) and x,
// split at every place the integrand has a kink. Does not use any formula of the code under test.
double reference_volume(const Vec3& centre, double r, const Vec3& lo, const Vec3& hi) {
  const Vec3 l = lo - centre, u = hi - centre;
  auto area = [&](double x) {  // area of the disc of radius rho in [l.y, u.y] x [l.z, u.z]
    const double rho2 = r * r - x * x;
    if (rho2 <= 0.0) return 0.0;
    const double rho = std::sqrt(rho2);
    const double t0 = std::asin(std::clamp(l.y() / rho, -1.0, 1.0));
    const double t1 = std::asin(std::clamp(u.y() / rho, -1.0, 1.0));
    if (t1 <= t0) return 0.0;
    auto chord = [&](double t) {
      const double s = rho * std::cos(t);
      return std::max(0.0, std::min(u.z(), s) - std::max(l.z(), -s)) * rho * std::cos(t);
    };
    std::vector<double> kinks;
    for (double z : {l.z(), u.z()})
      if (std::abs(z) < rho) {
        kinks.push_back(std::acos(std::abs(z) / rho));
        kinks.push_back(-std::acos(std::abs(z) / rho));
      }
    return integrate(chord, t0, t1, kinks, 2);
  };
  std::vector<double> kinks;
  for (double d2 : {l.y() * l.y(), u.y() * u.y(), l.z() * l.z(), u.z() * u.z(), l.y() * l.y() + l.z() * l.z(),
                    l.y() * l.y() + u.z() * u.z(), u.y() * u.y() + l.z() * l.z(), u.y() * u.y() + u.z() * u.z()})
    if (d2 < r * r) {
      kinks.push_back(std::sqrt(r * r - d2));
      kinks.push_back(-std::sqrt(r * r - d2));
    }
  return integrate(area, std::max(l.x(), -r), std::min(u.x(), r), kinks, 40);
}

const Vec3 far_lo(-1e3, -1e3, -1e3), far_hi(1e3, 1e3, 1e3);

}  // namespace

// The closed forms are sums of O(r^3) terms, so round-off is a few ulps of r^3; 1e-13 of the
// sphere volume leaves a factor ~50 of headroom over double precision epsilon.
constexpr double kClosedFormTol = 1e-13;

TEST(SphereBoxVolume, OnePlaneCutGivesTheCap) {
  const double r = 0.7;
  const Vec3 c(0.3, -0.2, 0.1);
  for (double t = -1.0; t <= 1.0; t += 0.05) {
    const double plane = c.z() + t * r;
    const Vec3 lo(far_lo.x(), far_lo.y(), plane);
    EXPECT_NEAR(sphere_box_volume(c, r, lo, far_hi), cap_volume(r, t * r), kClosedFormTol * sphere_volume(r)) << t;
    const Vec3 hi(far_hi.x(), far_hi.y(), plane);  // the complement, below the plane
    EXPECT_NEAR(sphere_box_volume(c, r, far_lo, hi), sphere_volume(r) - cap_volume(r, t * r),
                kClosedFormTol * sphere_volume(r))
        << t;
  }
}

TEST(SphereBoxVolume, PlanesThroughTheCentreGiveHalfQuarterOctant) {
  const double r = 1.3;
  const Vec3 c(2.0, 3.0, 4.0);
  const double V = sphere_volume(r);
  EXPECT_NEAR(sphere_box_volume(c, r, Vec3(c.x(), -1e3, -1e3), far_hi), V / 2, kClosedFormTol * V);
  EXPECT_NEAR(sphere_box_volume(c, r, Vec3(c.x(), c.y(), -1e3), far_hi), V / 4, kClosedFormTol * V);
  EXPECT_NEAR(sphere_box_volume(c, r, c, far_hi), V / 8, kClosedFormTol * V);
  EXPECT_NEAR(sphere_box_volume(c, r, far_lo, c), V / 8, kClosedFormTol * V);
  EXPECT_NEAR(sphere_box_volume(c, r, Vec3(-1e3, c.y(), -1e3), Vec3(c.x(), 1e3, c.z())), V / 8, kClosedFormTol * V);
}

TEST(SphereBoxVolume, TwoParallelPlanesGiveTheSlab) {
  const double r = 1.0;
  for (auto [z0, z1] : std::vector<std::pair<double, double>>{{-0.5, 0.25}, {0.1, 0.9}, {-0.99, 0.99}, {-2, 0.3}}) {
    const double a = std::max(z0, -r), b = std::min(z1, r);
    const double slab = pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
    EXPECT_NEAR(sphere_box_volume(Vec3::Zero(), r, Vec3(-5, -5, z0), Vec3(5, 5, z1)), slab, kClosedFormTol * sphere_volume(r));
  }
}

TEST(SphereBoxVolume, SixPlanesBoxInsideTheSphereIsTheBox) {
  // Every face cuts the sphere, the box's corners are inside it: the volume is the box's.
  const Vec3 c(0.1, 0.2, 0.3);
  const Vec3 lo = c + Vec3(-0.4, -0.3, -0.5), hi = c + Vec3(0.5, 0.3, 0.2);
  const double box = (hi - lo).prod();
  EXPECT_NEAR(sphere_box_volume(c, 1.0, lo, hi), box, kClosedFormTol * sphere_volume(1.0));
}

TEST(SphereBoxVolume, OffCentreCutsMatchNumericalIntegration) {
  // The reference reproduces the closed forms to ~1e-15 of V (measured; asserted at 1e-13
  // first), so 1e-12 bounds its own error with margin while any wrong term fails by far more.
  constexpr double kRefTol = 1e-12;
  const double r = 1.0, V = sphere_volume(r);
  ASSERT_NEAR(reference_volume(Vec3::Zero(), r, Vec3::Zero(), far_hi), V / 8, 1e-13 * V);
  ASSERT_NEAR(reference_volume(Vec3::Zero(), r, Vec3(-5, -5, 0.4), far_hi), cap_volume(r, 0.4), 1e-13 * V);

  struct Case {
    Vec3 lo, hi;
    const char* what;
  };
  const std::vector<Case> cases = {
      {Vec3(0.3, 0.2, -5), Vec3(5, 5, 5), "two orthogonal planes, off centre"},
      {Vec3(-0.6, -5, -5), Vec3(5, 0.45, 5), "two orthogonal planes, both sides of the centre"},
      {Vec3(0.2, 0.3, 0.4), Vec3(5, 5, 5), "three planes, corner beyond the centre"},
      {Vec3(-0.3, -0.5, 0.1), Vec3(5, 5, 5), "three planes, mixed signs"},
      {Vec3(-0.6, -0.7, -0.8), Vec3(5, 5, 5), "three planes, corner before the centre"},
      {Vec3(0.5, 0.5, 0.5), Vec3(5, 5, 5), "three planes, corner just inside the sphere"},
      {Vec3(-0.3, -0.2, -0.9), Vec3(0.4, 0.7, 0.35), "six planes, box corners outside the sphere"},
      {Vec3(-0.8, 0.1, -0.2), Vec3(0.2, 0.9, 0.6), "six planes, lopsided box"},
  };
  for (const auto& k : cases)
    EXPECT_NEAR(sphere_box_volume(Vec3::Zero(), r, k.lo, k.hi), reference_volume(Vec3::Zero(), r, k.lo, k.hi), kRefTol * V)
        << k.what;
}

TEST(SphereOrthantVolume, IsSymmetricInItsArguments) {
  // The formula integrates along z, so symmetry in (a, b, c) is a non-trivial check.
  const double r = 1.0;
  for (auto abc : std::vector<std::array<double, 3>>{{0.1, 0.3, 0.5}, {-0.2, 0.4, 0.7}, {-0.5, -0.1, 0.3}}) {
    const double v = sphere_orthant_volume(r, abc[0], abc[1], abc[2]);
    EXPECT_NEAR(sphere_orthant_volume(r, abc[1], abc[2], abc[0]), v, kClosedFormTol);
    EXPECT_NEAR(sphere_orthant_volume(r, abc[2], abc[0], abc[1]), v, kClosedFormTol);
    EXPECT_NEAR(sphere_orthant_volume(r, abc[1], abc[0], abc[2]), v, kClosedFormTol);
  }
}

namespace {

CellGrid unit_grid(bool periodic_x) {
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = Vec3(4, 3, 3);
  d.periodic_x = periodic_x;
  return CellGrid::covering(d, 1.0);
}

double volume_in_cell(const CellGrid& g, const Vec3& c, double r, std::size_t cell) {
  double v = 0.0;
  for_each_cell_share(g, c, r, [&](std::size_t k, double s) {
    if (k == cell) v += s;
  });
  return v;
}

}  // namespace

TEST(CellShares, VolumeIsContinuousAcrossFacesEdgesAndCorners) {
  // V(x) in a fixed cell is Lipschitz with constant pi r^2 (the largest section) per unit
  // displacement along any unit direction; a jump at a face would exceed that bound by orders.
  const CellGrid g = unit_grid(true);
  const double r = 0.23;
  const double step = 1e-4;
  const std::vector<std::pair<Vec3, Vec3>> paths = {
      {Vec3(1.5, 1.5, 1.5), Vec3(1, 0, 0)},                       // across one face
      {Vec3(1.5, 1.5, 1.5), Vec3(1, 1, 0).normalized()},          // across an edge
      {Vec3(1.5, 1.5, 1.5), Vec3(1, 1, 1).normalized()},          // through a corner
      {Vec3(3.5, 1.5, 1.5), Vec3(1, 0.3, 0.2).normalized()},      // across the periodic x face
  };
  for (const auto& [start, dir] : paths) {
    const std::size_t cell = g.index(static_cast<int>(start.x()), 1, 1);
    double prev = volume_in_cell(g, start, r, cell);
    double max_jump = 0.0;
    for (int s = 1; s <= 20000; ++s) {
      const double v = volume_in_cell(g, start + s * step * dir, r, cell);
      max_jump = std::max(max_jump, std::abs(v - prev));
      prev = v;
    }
    EXPECT_LE(max_jump, pi * r * r * step * (1 + 1e-6)) << dir.transpose();
    EXPECT_NEAR(prev, 0.0, 1e-15);  // it has left the cell completely
  }
  // A centre exactly on a face, and a sphere exactly touching one, agree with their neighbours
  // one ulp away (the code switches between its fast and general paths there).
  for (double x : {2.0, 2.0 - r, 2.0 + r}) {
    const double at = volume_in_cell(g, Vec3(x, 1.5, 1.5), r, g.index(1, 1, 1));
    for (double next : {std::nextafter(x, 0.0), std::nextafter(x, 4.0)})
      EXPECT_NEAR(volume_in_cell(g, Vec3(next, 1.5, 1.5), r, g.index(1, 1, 1)), at, 1e-15) << x;
  }
}

TEST(CellShares, SumOverCellsIsTheSphereVolume) {
  // Shares telescope, so the sum is exact up to a few roundings of V per cell touched (1e-13).
  const CellGrid g = unit_grid(true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 5.0), uyz(0.0, 3.0), ur(0.01, 1.4);
  int cases = 0;
  for (int t = 0; t < 2000; ++t) {
    const double r = ur(rng);
    const Vec3 c(ux(rng), uyz(rng), uyz(rng));
    if (c.y() - r < 0 || c.y() + r > 3 || c.z() - r < 0 || c.z() + r > 3) continue;  // inside in y, z
    double sum = 0.0;
    int shares = 0;
    for_each_cell_share(g, c, r, [&](std::size_t, double v) {
      sum += v;
      ++shares;
    });
    EXPECT_NEAR(sum, sphere_volume(r), 1e-13 * sphere_volume(r)) << c.transpose() << " r " << r;
    ++cases;
  }
  EXPECT_GT(cases, 200);
}

TEST(CellShares, SharesMatchTheBoxVolumeOfEachCell) {
  // Periodic x: the part beyond x = 4 belongs to the cells at x = 0 (their box shifted by 4).
  const CellGrid g = unit_grid(true);
  const Vec3 c(3.9, 1.2, 1.95);
  const double r = 0.6;
  std::vector<double> share(g.cell_count(), 0.0);
  for_each_cell_share(g, c, r, [&](std::size_t k, double v) { share[k] += v; });
  for (std::size_t k = 0; k < g.cell_count(); ++k) {
    const auto ijk = g.ijk(k);
    double expected = 0.0;
    for (double shift : {-4.0, 0.0, 4.0}) {
      const Vec3 lo(ijk[0] + shift, ijk[1], ijk[2]);
      expected += sphere_box_volume(c, r, lo, lo + Vec3::Ones());
    }
    EXPECT_NEAR(share[k], expected, kClosedFormTol * sphere_volume(r)) << k;
  }
  EXPECT_GT(share[g.index(0, 1, 1)], 0.0);
}

TEST(CellShares, EdgeSharesMatchTheBoxVolumeOfEachCell) {
  // A sphere cut by two interior planes of different axes (the edge path: one corner volume and
  // two caps), with the centre on each side of each plane, on each pair of axes.
  const CellGrid g = unit_grid(true);
  const double r = 0.3;
  for (int pair = 0; pair < 3; ++pair)
    for (double s : {-0.2, 0.15})
      for (double t : {-0.1, 0.25}) {
        Vec3 c(1.5, 1.5, 1.5);
        c[pair] = 2.0 - s;              // the plane x_pair = 2 lies s above the centre
        c[(pair + 1) % 3] = 1.0 - t;    // and the plane x_next = 1 lies t above it
        std::vector<double> share(g.cell_count(), 0.0);
        int cells = 0;
        for_each_cell_share(g, c, r, [&](std::size_t k, double v) { share[k] += v; ++cells; });
        EXPECT_EQ(cells, 4);
        for (std::size_t k = 0; k < g.cell_count(); ++k) {
          const auto ijk = g.ijk(k);
          const Vec3 lo(ijk[0], ijk[1], ijk[2]);
          EXPECT_NEAR(share[k], sphere_box_volume(c, r, lo, lo + Vec3::Ones()), kClosedFormTol * sphere_volume(r))
              << "pair " << pair << " s " << s << " t " << t << " cell " << k;
        }
      }
}

TEST(CellShares, ThreadsGiveTheSameBits) {
  // Volumes and face sections shared out among threads are joined in particle order: the same
  // bits as one thread, so a run's water does not depend on its thread count.
  const CellGrid g = unit_grid(true);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.0, 4.0), yz(0.3, 2.7), r(0.1, 0.45), v(-1.0, 1.0);
  ParticleArrays p;
  for (int i = 0; i < 3000; ++i) p.add(Vec3(x(rng), yz(rng), yz(rng)), r(rng), 2650, Vec3(v(rng), v(rng), v(rng)));
  std::vector<double> solid1, solid3;
  ParticleCellShares shares1, shares3;
  accumulate_solid_volume(g, p, solid1, shares1, 1);
  accumulate_solid_volume(g, p, solid3, shares3, 3);
  EXPECT_EQ(solid1, solid3);
  EXPECT_EQ(shares1.offset, shares3.offset);
  EXPECT_EQ(shares1.cell, shares3.cell);
  EXPECT_EQ(shares1.volume, shares3.volume);
  SolidFaceFlux flux1, flux3;
  accumulate_solid_face_flux(g, p, 1e-3, flux1, 1);
  accumulate_solid_face_flux(g, p, 1e-3, flux3, 3);
  EXPECT_EQ(flux1.low_area, flux3.low_area);
  EXPECT_EQ(flux1.low_flux, flux3.low_flux);
}

TEST(Arctangent, IsWithinTwoUlpsOfTheLibraryAtan2InEveryQuadrant) {
  // The closed forms' tolerance (1e-13 of V) leaves room for far more; 2 ulps is what the
  // rational form with its octant folds gives (measured over 2e7 pairs: 99.999 % within 1).
  const auto ulps = [](double a, double b) {
    std::int64_t x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    if ((x < 0) != (y < 0)) return a == b ? std::int64_t{0} : std::int64_t{1} << 62;
    return x > y ? x - y : y - x;
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::int64_t worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double y = u(rng) * (i % 3 == 0 ? 1e-7 : 1.0), x = u(rng) * (i % 5 == 0 ? 1e-9 : 1.0);
    worst = std::max(worst, ulps(arctangent(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst, 2);
  for (const double y : {0.0, -0.0, 1.0, -1.0})
    for (const double x : {0.0, -0.0, 1.0, -1.0}) EXPECT_EQ(arctangent(y, x), std::atan2(y, x)) << y << " " << x;
}

TEST(FaceSections, EachSquaresSectionIsTheDiscQuadrantSum) {
  // A sphere's section on each face square, whichever shortcut took it (inside one square, cut
  // by one line, by one line each way), against inclusion-exclusion of four disc quadrants; and
  // a plane's squares add up to the whole disc. Tolerance as the volumes': a few ulps of r^2.
  const CellGrid g = unit_grid(true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(0.0, 4.0), yz(0.5, 2.5), r(0.1, 0.49);
  int two_lines = 0;
  for (int n = 0; n < 4000; ++n) {
    const Vec3 c(x(rng), yz(rng), yz(rng));
    const double radius = r(rng);
    std::array<double, 3 * 5> plane_sum{};  // per axis, per plane index 0..4
    std::array<int, 3 * 5> squares{};
    for_each_face_section(g, c, radius, [&](int axis, std::size_t cell, bool high_boundary, double area) {
      ASSERT_FALSE(high_boundary);
      const auto ijk = g.ijk(cell);
      const int e1 = axis == 2 ? 0 : axis + 1, e2 = axis == 0 ? 2 : axis - 1;
      double t = g.lo[axis] + ijk[axis] * g.h - c[axis];
      if (axis == 0) t -= 4.0 * std::round(t / 4.0);  // the periodic image nearest the centre
      // The square's low edges, of the periodic image that overlaps the disc.
      double a0 = g.lo[e1] + ijk[e1] * g.h - c[e1], b0 = g.lo[e2] + ijk[e2] * g.h - c[e2];
      if (e1 == 0) a0 -= 4.0 * std::round((a0 + 0.5) / 4.0);
      if (e2 == 0) b0 -= 4.0 * std::round((b0 + 0.5) / 4.0);
      const double rho = std::sqrt(radius * radius - t * t);
      const double expected = disc_quadrant_area(rho, a0, b0) - disc_quadrant_area(rho, a0 + 1, b0) -
                              disc_quadrant_area(rho, a0, b0 + 1) + disc_quadrant_area(rho, a0 + 1, b0 + 1);
      EXPECT_NEAR(area, expected, kClosedFormTol * radius * radius) << c.transpose() << " r " << radius << " axis " << axis;
      plane_sum[static_cast<std::size_t>(5 * axis + ijk[axis])] += area;
      ++squares[static_cast<std::size_t>(5 * axis + ijk[axis])];
    });
    for (int axis = 0; axis < 3; ++axis)
      for (int m = 0; m < 5; ++m) {
        const double sum = plane_sum[static_cast<std::size_t>(5 * axis + m)];
        if (sum == 0.0) continue;
        double t = g.lo[axis] + m * g.h - c[axis];
        if (axis == 0) t -= 4.0 * std::round(t / 4.0);
        EXPECT_NEAR(sum, pi * (radius * radius - t * t), kClosedFormTol * radius * radius);
        two_lines += squares[static_cast<std::size_t>(5 * axis + m)] == 4;
      }
  }
  EXPECT_GT(two_lines, 100);  // discs cut by one line each way are well represented
}

TEST(CellShares, PartOutsideANonPeriodicFaceIsDropped) {
  const CellGrid g = unit_grid(false);
  const double r = 0.5;
  const Vec3 c(0.2, 1.5, 2.9);  // pokes out through x = 0 and z = 3
  double sum = 0.0;
  for_each_cell_share(g, c, r, [&](std::size_t, double v) { sum += v; });
  EXPECT_NEAR(sum, sphere_box_volume(c, r, Vec3::Zero(), Vec3(4, 3, 3)), kClosedFormTol * sphere_volume(r));
  EXPECT_LT(sum, 0.9 * sphere_volume(r));
}

TEST(CellGrid, RefusesExtentsThatAreNotMultiplesOfTheCell) {
  Domain d;
  d.hi = Vec3(1.0, 1.0, 1.05);
  try {
    CellGrid::covering(d, 0.1);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("extent in z"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cell_size"), std::string::npos) << e.what();
  }
  d.hi = Vec3(1.0, 1.0, 1.0 + 1e-13);  // round-off in a user's extents is accepted
  EXPECT_EQ(CellGrid::covering(d, 0.1).n[2], 10);
  EXPECT_THROW(CellGrid::covering(d, -0.1), std::invalid_argument);
}
