// The torsion strip's typing (type_torsion_specimen) refuses a loading plate that leaves part of
// the top bare whatever holds the sides: under the plate's load a heaped bed's grains flow out
// into the unloaded strip, so between rigid walls the plate sinks without the specimen
// compacting (docs/liquefaction.md, "Specimen size": a 2880-element strip settled 5.1 mm of 22).
#include "core/stages/TorsionSpecimen.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace liqdem;

namespace {

constexpr double r = 1e-3;

// Touching spheres of radius r on a square lattice of 2r over a 20 x 20 mm periodic-x strip:
// `low_layers` layers where y > 12 mm, 10 elsewhere. With low_layers < 10 the bed is a heap whose
// median surface (20 mm) lies over the high 12 mm of the width; a plate typed from it covers
// only those.
Simulation bed(int low_layers) {
  ContactParameters c;
  c.source = StiffnessSource::Direct;
  c.normal_stiffness = 1e4;
  c.shear_stiffness = 0.8e4;
  const Domain d{Vec3::Zero(), Vec3(0.02, 0.02, 0.05), true};
  std::vector<PlaneWall> walls;
  walls.emplace_back("base", Vec3::Zero(), Vec3::UnitZ());
  walls.emplace_back("y_lo", Vec3::Zero(), Vec3::UnitY());
  walls.emplace_back("y_hi", Vec3(0, 0.02, 0), -Vec3::UnitY());
  ParticleArrays p;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const double y = r + 2 * r * j;
      const int layers = y > 0.012 ? low_layers : 10;
      for (int k = 0; k < layers; ++k) p.add(Vec3(r + 2 * r * i, y, r + 2 * r * k), r, 2650);
    }
  SimulationSettings s;
  s.threads = 1;
  return Simulation(d, std::move(p), c, std::move(walls), s);
}

TorsionShearLoading constant_volume() {
  TorsionShearLoading load;
  load.vertical_stress = 20000;
  load.drainage = Drainage::ConstantVolume;
  load.sides = Sides::Walls;
  load.plate_level = 0.8;  // 16 mm: the top two layers of the high side, clear of a layer's centre
  return load;
}

}  // namespace

TEST(TorsionSpecimen, APlateOverALevelBedBetweenWallsIsAccepted) {
  Simulation sim = bed(10);
  const TorsionSpecimen s = type_torsion_specimen(sim, nullptr, constant_volume(), "shear");
  EXPECT_EQ(s.typed.plate.size(), 200u);  // the top two layers: centres above 0.8 x 20 mm
}

TEST(TorsionSpecimen, APlateThatLeavesAHeapsLowSideBareIsRefusedBetweenWallsAsWithAMembrane) {
  for (const Sides sides : {Sides::Walls, Sides::Membrane}) {
    Simulation sim = bed(4);
    TorsionShearLoading load = constant_volume();
    load.sides = sides;
    if (sides == Sides::Membrane) load.drainage = Drainage::Undrained;
    try {
      type_torsion_specimen(sim, nullptr, load, "shear");
      FAIL() << "a plate over 12 of 20 mm of the width was accepted";
    } catch (const std::invalid_argument& e) {
      // Patches of 2 d_max = 4 mm: five by five, the two rows beyond y = 12 mm bare.
      const std::string m = e.what();
      EXPECT_NE(m.find("stage 'shear': the loading plate leaves 10 of 25 patches"), std::string::npos) << m;
    }
  }
}
