#include "core/stages/ElementTyping.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace liqdem;

// A plate over the whole top passes; one that leaves a strip bare (a sloped packing's low side)
// is refused, and the message names where.
TEST(ElementTyping, APlateThatLeavesAPatchOfTheTopBareIsRefused) {
  const Domain d{Vec3::Zero(), Vec3(0.02, 0.01, 0.02), true};
  ParticleArrays p;
  // Plate elements over patches of 0.005 m: four in x, two in y.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) p.add(Vec3(0.0025 + 0.005 * i, 0.0025 + 0.005 * j, 0.015), 0.001, 2650);
  std::vector<std::uint32_t> plate;
  for (std::uint32_t i = 0; i < p.size(); ++i) plate.push_back(i);
  EXPECT_NO_THROW(require_plate_over_every_patch(p, d, plate, 0.005, "stage 'shear'"));

  plate.erase(plate.begin() + 7);  // the patch at x = 0.0175, y = 0.0075
  try {
    require_plate_over_every_patch(p, d, plate, 0.005, "stage 'shear'");
    FAIL() << "a bare patch was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stage 'shear': the loading plate leaves 1 of 8 patches"), std::string::npos) << m;
    EXPECT_NE(m.find("x = 0.017500 m, y = 0.007500 m"), std::string::npos) << m;
  }
}
