// Label `verification` (CI skips it). Issue 14's "Boundaries agree", reduced: the loose strip of
// docs/liquefaction/loose_pack.json over two of its five seeds, each specimen packed once and
// sheared both ways between frictionless rigid y walls: dry at constant volume (ru from the drop
// of sigma_v, loose_strain.json) and undrained with stiff sealed water (ru = u / sigma_v0,
// loose_undrained_walls.json). ru at each cycle's end agrees within 0.05 in the seeds' mean and
// within 0.1 on each seed. The full five seeds: docs/liquefaction.md, "The reference boundaries
// over seeds".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/output/ResultReader.hpp"
#include "core/run/RunCase.hpp"
#include "../support/TorsionCycles.hpp"
#include "tests/support/ScratchDir.hpp"

namespace liqdem {
namespace {

namespace fs = std::filesystem;

nlohmann::json sweep_base(const std::string& file) {
  std::ifstream in(fs::path(LIQDEM_SOURCE_DIR) / "docs" / "liquefaction" / file);
  return nlohmann::json::parse(in).at("base");
}

// The tolerance on the mean is the acceptance's 0.05. Undrained with B about 0.99 is constant
// volume to within the water's compression, about n K / Ew of the skeleton's volume change
// (docs/water.md), a few hundredths of ru; a seed alone may differ more where ru rises steeply
// (a shift in time of one record at 50 kPa/s of ru), hence 0.1 on each.
TEST(BoundariesAgree, UndrainedBetweenFrictionlessWallsMatchesConstantVolumeAtEachCycleEnd) {
  const fs::path dir = test::scratch_dir("liqdem_boundaries_agree");
  const nlohmann::json pack = sweep_base("loose_pack.json");
  const nlohmann::json dry = sweep_base("loose_strain.json");
  const nlohmann::json wet = sweep_base("loose_undrained_walls.json");
  const int cycles = dry["stages"][0]["control"]["cycles"];
  const double frequency = dry["stages"][0]["control"]["frequency"];
  std::vector<double> mean_difference(static_cast<std::size_t>(cycles), 0.0);
  const std::vector<int> seeds{1, 2};
  for (int seed : seeds) {
    RunOptions o;
    o.threads = 1;
    nlohmann::json packing = pack;
    packing["scene"]["particles"]["seed"] = seed;
    const fs::path specimen = dir / ("specimen_" + std::to_string(seed) + ".h5");
    o.result_file = specimen;
    run_case(packing, o);

    nlohmann::json constant_volume = dry;
    constant_volume["start_from"] = {{"result", specimen.string()}};
    o.result_file = dir / ("constant_volume_" + std::to_string(seed) + ".h5");
    run_case(constant_volume, o);
    const auto dry_ru = test_support::ru_at_cycle_ends(o.result_file, frequency, cycles);

    nlohmann::json undrained = wet;
    undrained["start_from"] = {{"result", specimen.string()}};
    o.result_file = dir / ("undrained_" + std::to_string(seed) + ".h5");
    run_case(undrained, o);
    EXPECT_GT(std::get<double>(ResultReader(o.result_file).diagnostics().at("shear/skempton_B")), 0.98);
    const auto wet_ru = test_support::ru_at_cycle_ends(o.result_file, frequency, cycles);

    for (int n = 0; n < cycles; ++n) {
      const auto k = static_cast<std::size_t>(n);
      std::printf("seed %d cycle %d: ru constant volume %.3f, undrained %.3f\n", seed, n + 1, dry_ru[k], wet_ru[k]);
      EXPECT_NEAR(wet_ru[k], dry_ru[k], 0.1) << "seed " << seed << " cycle " << n + 1;
      mean_difference[k] += (wet_ru[k] - dry_ru[k]) / static_cast<double>(seeds.size());
    }
  }
  for (int n = 0; n < cycles; ++n) {
    EXPECT_LE(std::abs(mean_difference[static_cast<std::size_t>(n)]), 0.05) << "cycle " << n + 1;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace liqdem
