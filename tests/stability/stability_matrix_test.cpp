// The small stability matrix (core/verification/StabilityMatrix.hpp) through the real run path:
// every cell stable or refused before its first step, never a third outcome; the refusals name
// their limit. The full matrix runs under the ctest label `verification`.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "core/verification/StabilityMatrix.hpp"
#include "tests/support/ScratchDir.hpp"

namespace liqdem::verification {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path dir = test::scratch_dir("liqdem_stability_test");
  return dir;
}

const fs::path& specimen() {
  static const fs::path file = [] {
    const fs::path f = scratch() / "specimen.h5";
    pack_stability_specimen(f);
    return f;
  }();
  return file;
}

// Which cells must be refused, and the words their message must hold.
const char* expected_refusal(const std::string& cell) {
  if (cell.find("explicit") != std::string::npos && cell.find("Ew 2.2e+09") != std::string::npos) return "sub-steps";
  if (cell.find("0.3 s packing") != std::string::npos) return "steps, more than";
  if (cell.find("the scene's water") != std::string::npos) return "cannot drain while the grains settle";
  if (cell.find("time step 1e-4") != std::string::npos) return "exceeds the stable limit";
  const bool torsion = cell.find("torsion, Pc") != std::string::npos;
  if (torsion && (cell.find("Pc 1e+06") != std::string::npos || cell.find("E 1e+06") != std::string::npos))
    return "of its radius, beyond the limit";
  return nullptr;
}

TEST(StabilityMatrix, EveryCellIsStableOrRefusedUpFront) {
  for (const StabilityCell& cell : stability_cells(false)) {
    const StabilityOutcome o = run_stability_cell(cell, scratch(), specimen());
    std::printf("%-8s %-55s %6.2f s  %s\n", verdict_name(o.verdict), o.cell.c_str(), o.wall_seconds, o.message.c_str());
    const char* refusal = expected_refusal(cell.name);
    if (refusal) {
      EXPECT_EQ(o.verdict, StabilityVerdict::Refused) << cell.name << ": " << o.message;
      EXPECT_NE(o.message.find(refusal), std::string::npos) << cell.name << ": " << o.message;
    } else {
      EXPECT_EQ(o.verdict, StabilityVerdict::Stable) << cell.name << ": " << o.message;
      EXPECT_GT(o.steps, 0) << cell.name;
      EXPECT_LT(o.max_overlap_ratio, stable_overlap_limit()) << cell.name;
    }
  }
}

}  // namespace
}  // namespace liqdem::verification
