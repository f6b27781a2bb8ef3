// The skeleton bulk modulus behind Skempton's B in the results: the affine contact-network
// estimate on a simple-cubic lattice, where isotropic compression is affine by symmetry.
#include "core/water/SkeletonBulkModulus.hpp"

#include <gtest/gtest.h>

#include "core/water/SkemptonB.hpp"

using namespace liqdem;

TEST(SkeletonBulkModulus, SimpleCubicLatticeGivesItsContactCount) {
  // 4 x 4 x 4 equal spheres (d = 1 mm) at spacing l = 0.99 d, periodic in x: 64 contacts along x
  // (4 of them across the periodic face), 48 along y, 48 along z. Each adds kn l^2 / (9 V); a
  // wrong image, a missed pair or a wrong stiffness changes the sum by at least 1/160. Infinite
  // lattice: 3 contacts per sphere, K = kn / (3 l). Tolerance: round-off.
  constexpr double d = 1e-3, l = 0.99 * d, kn = 5e3;
  constexpr int n = 4;
  ParticleArrays p;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.add(Vec3((i + 0.5) * l, (j + 0.5) * l, (k + 0.5) * l), d / 2, 2650);
  Domain box{Vec3::Zero(), Vec3::Constant(n * l), true};
  NeighbourList neighbours(0.1 * d);
  neighbours.build(p, box);
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = kn;
  c.shear_stiffness = kn;
  ContactLaw law(c);
  law.prepare(p);
  const double V = box.size().prod();
  const double expected = kn * l * l * (64 + 48 + 48) / (9 * V);
  EXPECT_NEAR(skeleton_bulk_modulus(p, neighbours, law, box.length_x(), V), expected, 1e-12 * expected);
  // Spheres apart (spacing above d): no contact, no stiffness, B = 1.
  ParticleArrays apart;
  for (int i = 0; i < n; ++i) apart.add(Vec3((i + 0.5) * 1.05 * d, 0.5 * d, 0.5 * d), d / 2, 2650);
  Domain long_box{Vec3::Zero(), Vec3(n * 1.05 * d, d, d), true};
  NeighbourList far(0.1 * d);
  far.build(apart, long_box);
  law.prepare(apart);
  const double K = skeleton_bulk_modulus(apart, far, law, long_box.length_x(), long_box.size().prod());
  EXPECT_EQ(K, 0.0);
  EXPECT_EQ(skempton_B(0.4, K, 2e6), 1.0);
  EXPECT_THROW(skeleton_bulk_modulus(p, neighbours, law, box.length_x(), 0.0), std::invalid_argument);
}
