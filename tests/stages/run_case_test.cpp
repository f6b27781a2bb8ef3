// Whole cases through run_case: a run continued from a result equals the uninterrupted run, and
// the torsion stage's measurements obey what its loading imposes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/output/ResultReader.hpp"
#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseRun.hpp"

namespace liqdem {
namespace {

namespace fs = std::filesystem;

nlohmann::json test_case(const std::string& name) {
  std::ifstream in(fs::path(LIQDEM_SOURCE_DIR) / "tests/scene/data" / name);
  return nlohmann::json::parse(in);
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "liqdem_stages_test";
  fs::create_directories(dir);
  return dir / name;
}

nlohmann::json hold_stage(double time) {
  return {{"type", "hold"},
          {"name", "hold"},
          {"end", {{"time", time}}},
          {"records", {{"interval", 0.001}, {"series", {"kinetic_energy"}}}}};
}

// Packing 0.02 s then holding 0.005 s in one case, or the same hold started from the packing
// result: the final states must agree bit for bit, which needs the clock, the forces and the
// contact springs all restored.
TEST(RunCase, ContinuingFromAResultEqualsTheUninterruptedRun) {
  nlohmann::json pack = test_case("packing_small.json");
  pack["stages"][0]["end"] = {{"time", 0.02}};
  // Dry: the pore-water grid does not yet store its last pore volumes in the result, so a
  // continued wet run matches only to round-off of the first water step.
  pack["scene"].erase("water");
  pack["stages"][0].erase("water");
  pack["stages"][0]["records"].erase("cell_series");
  pack["stages"][0]["records"].erase("cells");
  nlohmann::json whole = pack;
  whole["stages"].push_back(hold_stage(0.005));
  RunOptions o;
  o.result_file = scratch("whole.h5");
  run_case(whole, o);
  fs::remove_all(scratch("fresh"));
  o.result_file = scratch("fresh") / "pack.h5";  // a folder that does not exist yet is made
  run_case(pack, o);

  nlohmann::json rest = pack;
  rest["scene"]["particles"].erase("lattice");
  rest["scene"]["particles"].erase("radius");
  rest["scene"]["particles"].erase("seed");
  rest["start_from"] = {{"result", (scratch("fresh") / "pack.h5").string()}};
  rest["stages"] = nlohmann::json::array({hold_stage(0.005)});
  o.result_file = scratch("rest.h5");
  const RunSummary s = run_case(rest, o);
  EXPECT_GT(s.steps, 0);

  const RestartState a = ResultReader(scratch("whole.h5")).final_state();
  const RestartState b = ResultReader(scratch("rest.h5")).final_state();
  EXPECT_DOUBLE_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_EQ(a.particles.velocity, b.particles.velocity);
  EXPECT_EQ(a.array("contacts/shear"), b.array("contacts/shear"));
}

// Dry constant-volume cycles in strain control: the imposed shear strain has double amplitude
// 2 x 0.01 (to round-off of the integrated plate velocity), the soil resists the imposed
// displacement (shear stress and strain are positively correlated), and the effective vertical
// stress before the cycles is the applied vertical stress.
TEST(RunCase, StrainControlledTorsionImposesItsStrainHistory) {
  nlohmann::json c = test_case("torsion_constant_volume_small.json");
  c["stages"][0]["end"] = {{"time", 0.12}};
  c["stages"][1]["control"]["cycles"] = 1;
  c["stages"][1]["plate_level"] = 0.7;
  RunOptions o;
  o.result_file = scratch("torsion_cv.h5");
  run_case(c, o);
  const ResultReader r(o.result_file);
  const auto d = r.diagnostics();
  EXPECT_NEAR(std::get<double>(d.at("shear/max_double_amplitude_strain")), 0.02, 1e-3);
  const SeriesData strain = r.series("shear/shear_strain");
  const SeriesData stress = r.series("shear/shear_stress");
  const SeriesData sigma = r.series("shear/effective_normal_stress");
  ASSERT_EQ(strain.time.size(), stress.time.size());
  const double t_cycles = strain.time.front() + 0.02;  // consolidation_time
  double sxy = 0, sxx = 0, syy = 0, sigma_before = 0;
  int before = 0;
  for (std::size_t k = 0; k < strain.time.size(); ++k) {
    const double g = strain.columns[0].values[k], t = stress.columns[0].values[k];
    if (strain.time[k] < t_cycles) {
      if (strain.time[k] > t_cycles - 0.005) {
        sigma_before += sigma.columns[0].values[k];
        ++before;
      }
      continue;
    }
    sxy += g * t;
    sxx += g * g;
    syy += t * t;
  }
  EXPECT_GT(sxy / std::sqrt(sxx * syy), 0.3) << "shear stress must follow the imposed strain";
  ASSERT_GT(before, 0);
  // Plate weight and the last oscillations of the load ramp: within 20% of 20 kPa.
  EXPECT_NEAR(sigma_before / before, 20000.0, 4000.0);
}

}  // namespace
}  // namespace liqdem
