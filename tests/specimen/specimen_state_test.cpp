// The specimen state (core/specimen) on packings whose answers are known: simple-cubic and FCC
// blocks of equal spheres (porosity 1 - pi/6 and 1 - pi/(3 sqrt 2), 6 and 12 contacts), rattler
// removal, and the fabric anisotropy's two limits.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "core/integration/Simulation.hpp"
#include "core/specimen/ContactFabric.hpp"
#include "core/specimen/MechanicalCoordination.hpp"
#include "core/specimen/SpecimenState.hpp"

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double r = 1e-3;
// Neighbours sit a hair closer than touching, so every lattice contact counts (distance below
// the radii's sum); the porosity moves by 3e-9 of the solid fraction.
constexpr double kSqueeze = 1 - 1e-9;

ContactParameters contacts() {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 1e4;
  c.shear_stiffness = 0.8e4;
  return c;
}

Simulation settled(const Domain& d, ParticleArrays p) {
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.threads = 1;
  Simulation sim(d, std::move(p), contacts(), {}, s);
  sim.prepare();  // builds the neighbour list
  return sim;
}

}  // namespace

// 8 x 6 x 6 simple-cubic spheres, periodic along x with the first column straddling the x faces.
// The interior box is the block's extent less one diameter each side: along y and z it spans
// 4 lattice periods (to 2r - a = 2e-12 m), along x the whole period, so its solid fraction is the
// lattice's pi/6 to 1e-8. Interior grains have all 6 neighbours; the normals lie along the three
// axes equally, so phi = I / 3 and a = 0 to round-off.
TEST(SpecimenState, SimpleCubicBlockHasPorosityOneMinusPiOverSixAndSixContacts) {
  const double a = 2 * r * kSqueeze;
  Domain d{Vec3::Zero(), Vec3(8 * a, 6 * a, 6 * a), true};
  ParticleArrays p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 8; ++i) p.add(Vec3(i * a, (j + 0.5) * a, (k + 0.5) * a), r, 2650);
  const Simulation sim = settled(d, p);
  const auto s = measure_specimen(sim, Vec3(0, 0.5 * a - r, 0.5 * a - r), Vec3(8 * a, 5.5 * a + r, 5.5 * a + r));
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->interior.porosity, 1 - pi / 6, 1e-8);
  EXPECT_NEAR(s->interior.void_ratio, (1 - pi / 6) / (pi / 6), 1e-7);
  EXPECT_DOUBLE_EQ(s->coordination_number, 6.0);
  EXPECT_EQ(s->grains, 8u * 4 * 4);
  EXPECT_EQ(s->rattlers, 0u);
  EXPECT_NEAR(s->fabric.anisotropy, 0.0, 1e-12);
}

// An FCC block (cubic cell 2 sqrt(2) r, four spheres per cell) reaching one cell beyond a box of
// 3 x 3 x 3 cells: every sphere centred in the box has its 12 neighbours, and the box, a whole
// number of periods, holds the lattice's solid fraction pi / (3 sqrt 2). Normals along the six
// <110> directions: phi = I / 3, a = 0.
TEST(SpecimenState, FccBlockHasPorosityOneMinusPiOverThreeRootTwoAndTwelveContacts) {
  const double c = 2 * std::sqrt(2.0) * r * kSqueeze;
  const Vec3 origin = Vec3::Constant(c + 2 * r);  // the box's low corner
  Domain d{Vec3::Zero(), origin + Vec3::Constant(4 * c + 2 * r), false};
  const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
  ParticleArrays p;
  for (int k = -1; k <= 4; ++k)
    for (int j = -1; j <= 4; ++j)
      for (int i = -1; i <= 4; ++i)
        for (const Vec3& b : basis) {
          const Vec3 x = origin + c * (Vec3(i, j, k) + b);
          if ((x - origin).minCoeff() < -c - 1e-9 || (x - origin).maxCoeff() > 4 * c + 1e-9) continue;
          p.add(x, r, 2650);
        }
  const Simulation sim = settled(d, p);
  // measure_specimen moves the bounds in by one diameter: these give the box [origin, origin + 3c].
  const auto s = measure_specimen(sim, origin - Vec3::Constant(2 * r), origin + Vec3::Constant(3 * c + 2 * r));
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->box.lo.x(), origin.x(), 1e-15);
  EXPECT_NEAR(s->interior.porosity, 1 - pi / (3 * std::sqrt(2.0)), 1e-8);
  EXPECT_DOUBLE_EQ(s->coordination_number, 12.0);
  EXPECT_EQ(s->rattlers, 0u);
  EXPECT_NEAR(s->fabric.anisotropy, 0.0, 1e-12);
}

// A triangle 0-1-2 with a tail 2-3-4 and a loose grain 5. Grain 4 has one contact and goes; then
// 3 has one and goes; the triangle keeps 2 each. Z_m = 2 x 3 / 3 = 2. Thornton's one-pass count
// (2C - N1) / (N - N0 - N1) would give 9 / 4: the repetition matters.
TEST(SpecimenState, RattlersAreRemovedUntilEveryGrainLeftHasTwoContacts) {
  GrainContacts c;
  for (auto [i, j] : {std::pair{0u, 1u}, {1u, 2u}, {0u, 2u}, {2u, 3u}, {3u, 4u}}) {
    c.i.push_back(i);
    c.j.push_back(j);
    c.normal.push_back(Vec3::UnitZ());
  }
  const std::vector<char> bearing = load_bearing_grains(6, c);
  EXPECT_EQ(bearing, (std::vector<char>{1, 1, 1, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(mechanical_coordination_number(c, bearing, std::vector<char>(6, 1)), 2.0);
}

// A grain in a simple-cubic block's cubic void, touching one lattice grain, is a rattler; the
// lattice grains keep their 6.
TEST(SpecimenState, AGrainInAVoidTouchingOneNeighbourIsARattler) {
  const double a = 2 * r * kSqueeze;
  Domain d{Vec3::Zero(), Vec3(6 * a, 6 * a, 6 * a), false};
  ParticleArrays p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) p.add(Vec3((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r, 2650);
  // The void's centre is (sqrt 3 a / 2 - r) = 0.732 r from each of its 8 corner grains; a grain of
  // 0.7 r there, shifted towards one corner, touches that one only.
  const Vec3 corner(2.5 * a, 2.5 * a, 2.5 * a), centre(3 * a, 3 * a, 3 * a);
  p.add(centre + 0.06 * r * (corner - centre).normalized(), 0.7 * r, 2650);
  const Simulation sim = settled(d, p);
  const GrainContacts c = touching_grains(sim.particles(), sim.neighbours(), d.length_x());
  int touching_new = 0;
  for (std::size_t k = 0; k < c.size(); ++k) touching_new += c.j[k] == p.size() - 1 || c.i[k] == p.size() - 1;
  ASSERT_EQ(touching_new, 1);
  const auto s = measure_specimen(sim, Vec3::Zero(), Vec3::Constant(6 * a));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->rattlers, 1u);
  EXPECT_DOUBLE_EQ(s->coordination_number, 6.0);
}

// Isotropic normals: each component of d has a sampling spread of about 0.3 / sqrt(N); with
// N = 1e5 a is a few 1e-3, so 0.01. All normals along z: d = diag(-1, -1, 2) / 3, d:d = 2/3,
// a = 1 exactly.
TEST(SpecimenState, FabricAnisotropyIsZeroForIsotropicNormalsAndOneAlongAnAxis) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::vector<Vec3> random(100000);
  for (Vec3& n : random) n = Vec3(g(rng), g(rng), g(rng)).normalized();
  EXPECT_LT(contact_fabric(random).anisotropy, 0.01);
  EXPECT_NEAR(contact_fabric(random).tensor.trace(), 1.0, 1e-12);
  std::vector<Vec3> along_z(10, Vec3::UnitZ());
  along_z.push_back(-Vec3::UnitZ());
  EXPECT_NEAR(contact_fabric(along_z).anisotropy, 1.0, 1e-15);
  EXPECT_TRUE(std::isnan(contact_fabric({}).anisotropy));
}

// A bed thinner than two diameters has no interior.
TEST(SpecimenState, ASpecimenUnderTwoDiametersThickHasNoInterior) {
  EXPECT_FALSE(interior_box(Vec3::Zero(), Vec3(1, 1, 3.9 * r), 2 * r, true));
  EXPECT_TRUE(interior_box(Vec3::Zero(), Vec3(1, 1, 4.1 * r), 2 * r, true));
}
