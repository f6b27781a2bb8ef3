#include "core/boundaries/ConfiningPressure.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace liqdem;

namespace {

constexpr double pi = std::numbers::pi;

Domain strip() {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3(0.02, 0.01, 0.02);
  d.periodic_x = true;
  return d;
}

StepContext context(ParticleArrays& p, const Domain& d) {
  static const Vec3 g = Vec3::Zero();
  return StepContext{p, d, g, 0.0, 1e-6, 1};
}

}  // namespace

TEST(ConfiningPressure, TypesTheOutermostFreeElementOfEachColumn) {
  // Columns 0.01 m wide: a 2 x 2 set of (x, z) columns over the 0.02 m strip.
  const Domain d = strip();
  ParticleArrays p;
  const double r = 0.001;
  p.add(Vec3(0.005, 0.002, 0.005), r, 2650);  // 0: column (0,0), lowest y
  p.add(Vec3(0.005, 0.0035, 0.005), r, 2650);  // 1: column (0,0), inside
  p.add(Vec3(0.005, 0.008, 0.005), r, 2650);  // 2: column (0,0), highest y
  p.add(Vec3(0.015, 0.0028, 0.005), r, 2650);  // 3: column (1,0), alone, nearer the lo side
  p.add(Vec3(0.015, 0.009, 0.015), r, 2650);  // 4: column (1,1), rigid plate: never a side
  p.add(Vec3(0.015, 0.001, 0.015), r, 2650);  // 5: column (1,1), lowest free
  p.add(Vec3(0.015, 0.004, 0.015), r, 2650);  // 6: column (1,1), highest free
  p.type[4] = ParticleType::LoadingPlate;
  p.type[1] = ParticleType::SidePosY;  // a stale type from an earlier step is cleared
  ConfiningPressure cp(1e4, 0.01);
  cp.select_outermost(p, d);
  EXPECT_EQ(p.type[0], ParticleType::SideNegY);
  EXPECT_EQ(p.type[1], ParticleType::Free);
  EXPECT_EQ(p.type[2], ParticleType::SidePosY);
  EXPECT_EQ(p.type[3], ParticleType::SideNegY);
  EXPECT_EQ(p.type[4], ParticleType::LoadingPlate);
  EXPECT_EQ(p.type[5], ParticleType::SideNegY);
  EXPECT_EQ(p.type[6], ParticleType::SidePosY);

  // A grain pushed past the others in its column is no longer the outermost one; the next one
  // in, 0.0007 m from the side's envelope (within a radius), is.
  p.position[0].y() = 0.006;
  cp.select_outermost(p, d);
  EXPECT_EQ(p.type[0], ParticleType::Free);
  EXPECT_EQ(p.type[1], ParticleType::SideNegY);
}

TEST(ConfiningPressure, AColumnsOutermostGrainFarInsideTheSideIsNotASide) {
  // Columns 0.002 m wide over a 0.02 m strip: ten in x, ten in z. Each column of row k = 0 holds
  // a full row of grains across y, so the envelopes (outer extents) are y = 0 and 0.01; in
  // column (0, 1) the specimen is missing but for one grain near the lo side, and in (1, 1) but
  // for one in the middle, as under a plate or in a hole of the surface. The first reaches to
  // 0.0008 m from the envelope, within one radius (0.001 m), and is a side; the middle one
  // reaches to 0.004 m from either and is not pushed.
  const Domain d = strip();
  ParticleArrays p;
  const double r = 0.001;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 5; ++j) p.add(Vec3(0.001 + 0.002 * i, 0.001 + 0.002 * j, 0.001), r, 2650);
  const std::size_t near_lo = p.size();
  p.add(Vec3(0.001, 0.0018, 0.003), r, 2650);
  const std::size_t middle = p.size();
  p.add(Vec3(0.003, 0.005, 0.003), r, 2650);
  ConfiningPressure cp(1e4, 0.002);
  cp.select_outermost(p, d);
  EXPECT_EQ(p.type[0], ParticleType::SideNegY);
  EXPECT_EQ(p.type[4], ParticleType::SidePosY);
  EXPECT_EQ(p.type[2], ParticleType::Free);
  EXPECT_EQ(p.type[near_lo], ParticleType::SideNegY);
  EXPECT_EQ(p.type[middle], ParticleType::Free);
}

TEST(ConfiningPressure, ForceIsCellPressureTimesPiRSquared) {
  // Eq. (3): Fc = Pc pi r^2 towards the specimen, exact. In water MembranePressure adds the pore
  // pressure's -u pi r^2 (tests/water/MembranePressure_test.cpp).
  const Domain d = strip();
  ParticleArrays p;
  p.add(Vec3(0.005, 0.002, 0.005), 0.001, 2650);
  p.add(Vec3(0.005, 0.008, 0.005), 0.0012, 2650);
  const double Pc = 3e4;
  ConfiningPressure cp(Pc, 0.01);
  StepContext ctx = context(p, d);
  cp.add_forces(ctx);
  EXPECT_DOUBLE_EQ(p.force[0].y(), Pc * pi * 1e-6);
  EXPECT_DOUBLE_EQ(p.force[1].y(), -Pc * pi * 1.44e-6);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.force[i].x(), 0.0);
    EXPECT_EQ(p.force[i].z(), 0.0);
  }
  EXPECT_THROW(ConfiningPressure(-1.0, 0.01), std::invalid_argument);
  EXPECT_THROW(ConfiningPressure(1.0, 0.0), std::invalid_argument);
}
