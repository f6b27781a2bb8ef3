// Label `verification` (CI skips it; 11 minutes wall measured at a load of 6, one thread).
// With water far stiffer than the skeleton (Skempton's B near 1) an undrained specimen keeps its
// volume, so undrained shear is a constant-volume test: the pore pressure takes up what the
// skeleton sheds. The README's strip (examples/torsion_quick.json), packed dry once, is sheared
// both ways between the y walls for three strain cycles.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/output/ResultReader.hpp"
#include "core/run/RunCase.hpp"
#include "../support/TorsionCycles.hpp"
#include "tests/support/ScratchDir.hpp"

namespace liqdem {
namespace {

namespace fs = std::filesystem;

// Measured (one thread, 21 December 2026): ru peaks 0.710, 1.000, 1.000 at constant volume
// against 0.675, 1.005, 1.004 undrained; shear-stress amplitudes 3828, 1776, 75 Pa against 4117,
// 1674, 34 Pa (4034, 1545, 85 Pa before the water's geometry changed at round-off, 017e3be).
// The tolerances, 0.05 on ru and 20 % on the amplitude, allow for B < 1 and for the water's drag
// on the consolidation, and still fail a specimen that drains through its cap (that bug gave
// 0.08 against 0.62 in the first cycle, on the wet-packed strip).
TEST(UndrainedEquivalence, UndrainedShearWithStiffWaterIsAConstantVolumeTest) {
  const fs::path dir = test::scratch_dir("liqdem_undrained_equivalence");
  std::ifstream in(fs::path(LIQDEM_SOURCE_DIR) / "examples" / "torsion_quick.json");
  const nlohmann::json example = nlohmann::json::parse(in);
  nlohmann::json pack = example;
  pack["scene"]["domain"]["cell_size"] = 0.005;
  pack["stages"] = nlohmann::json::array({example["stages"][0]});
  RunOptions o;
  o.threads = 1;
  o.result_file = dir / "pack.h5";
  run_case(pack, o);

  const int cycles = 3;
  nlohmann::json c = pack;
  c["scene"]["particles"] = {{"density", example["scene"]["particles"]["density"]}};
  c["start_from"] = {{"result", o.result_file.string()}};
  c["stages"] = nlohmann::json::array({example["stages"][1]});
  c["stages"][0]["control"]["cycles"] = cycles;
  o.result_file = dir / "constant_volume.h5";
  run_case(c, o);
  const fs::path constant_volume = o.result_file;
  c["scene"]["water"] = {{"bulk_modulus", 2.2e8}, {"permeability", 1e-7}, {"drained_faces", nlohmann::json::array()}};
  c["stages"][0]["drainage"] = "undrained";
  c["stages"][0]["sides"] = "walls";
  c["stages"][0]["water"] = {{"permeability", 1e-3}};
  o.result_file = dir / "undrained.h5";
  run_case(c, o);

  EXPECT_GT(std::get<double>(ResultReader(o.result_file).diagnostics().at("shear/skempton_B")), 0.98);
  const double f = example["stages"][1]["control"]["frequency"];
  const auto dry = test_support::torsion_cycles(constant_volume, f, cycles, "constant volume");
  const auto wet = test_support::torsion_cycles(o.result_file, f, cycles, "undrained");
  // Once the constant-volume run has liquefied (ru >= 0.95 in an earlier cycle) what is left of
  // the shear stress is a residue of 1-2 % of the first cycle's, which round-off alone moves by
  // more than half (85 Pa, then 34 Pa, when the water's geometry changed at round-off): a
  // cycle after liquefaction asks that both have lost their strength, under 5 % of the first
  // cycle's amplitude, rather than a 20 % agreement of two residues.
  const auto collapsed = [](const test_support::TorsionCycles& run, int n) {
    return run.cycles[n].tau_amplitude < 0.05 * run.cycles[0].tau_amplitude;
  };
  for (int n = 0; n < cycles; ++n) {
    EXPECT_NEAR(wet.cycles[n].peak_ru, dry.cycles[n].peak_ru, 0.05) << "cycle " << n + 1;
    if (n > 0 && dry.cycles[n - 1].peak_ru >= 0.95) {
      EXPECT_TRUE(collapsed(dry, n) && collapsed(wet, n))
          << "cycle " << n + 1 << " after liquefaction: |tau| " << wet.cycles[n].tau_amplitude << " Pa undrained, "
          << dry.cycles[n].tau_amplitude << " Pa at constant volume";
      continue;
    }
    EXPECT_NEAR(wet.cycles[n].tau_amplitude, dry.cycles[n].tau_amplitude, 0.2 * dry.cycles[n].tau_amplitude)
        << "cycle " << n + 1;
  }
  EXPECT_TRUE(wet.liquefied);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace liqdem
