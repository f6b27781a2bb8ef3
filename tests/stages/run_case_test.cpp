// Whole cases through run_case: a run continued from a result equals the uninterrupted run, and
// the torsion stage's measurements obey what its loading imposes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/output/ResultReader.hpp"
#include "core/scene/CaseDescription.hpp"
#include "core/run/RunCase.hpp"
#include "core/stages/ElementTyping.hpp"
#include "core/stages/RunLimits.hpp"
#include "core/water/SkeletonBulkModulus.hpp"
#include "tests/support/ScratchDir.hpp"

namespace liqdem {
namespace {

namespace fs = std::filesystem;

nlohmann::json test_case(const std::string& name) {
  std::ifstream in(fs::path(LIQDEM_SOURCE_DIR) / "tests/scene/data" / name);
  return nlohmann::json::parse(in);
}

fs::path scratch(const std::string& name) {
  const fs::path dir = test::scratch_dir("liqdem_stages_test");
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
// contact springs all restored, and with water the pore pressures and the last pore volumes
// (the next water step's PV(t-1)).
void expect_continuation_is_exact(nlohmann::json pack, const std::string& tag) {
  pack["stages"][0]["end"] = {{"time", 0.02}};
  nlohmann::json whole = pack;
  whole["stages"].push_back(hold_stage(0.005));
  RunOptions o;
  o.result_file = scratch(tag + "_whole.h5");
  run_case(whole, o);
  fs::remove_all(scratch(tag + "_fresh"));
  o.result_file = scratch(tag + "_fresh") / "pack.h5";  // a folder that does not exist yet is made
  run_case(pack, o);

  nlohmann::json rest = pack;
  rest["scene"]["particles"].erase("lattice");
  rest["scene"]["particles"].erase("radius");
  rest["scene"]["particles"].erase("seed");
  rest["start_from"] = {{"result", (scratch(tag + "_fresh") / "pack.h5").string()}};
  rest["stages"] = nlohmann::json::array({hold_stage(0.005)});
  o.result_file = scratch(tag + "_rest.h5");
  const RunSummary s = run_case(rest, o);
  EXPECT_GT(s.steps, 0);

  const RestartState a = ResultReader(scratch(tag + "_whole.h5")).final_state();
  const RestartState b = ResultReader(scratch(tag + "_rest.h5")).final_state();
  EXPECT_DOUBLE_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_EQ(a.particles.velocity, b.particles.velocity);
  EXPECT_EQ(a.array("contacts/shear"), b.array("contacts/shear"));
  if (pack["scene"].contains("water")) {
    EXPECT_EQ(a.array("water/pressure"), b.array("water/pressure"));
    EXPECT_EQ(a.array("water/pore_volume"), b.array("water/pore_volume"));
  }
}

TEST(RunCase, ContinuingADryRunEqualsTheUninterruptedRun) {
  nlohmann::json pack = test_case("packing_small.json");
  pack["scene"].erase("water");
  pack["stages"][0].erase("water");
  pack["stages"][0]["records"].erase("cell_series");
  pack["stages"][0]["records"].erase("cells");
  expect_continuation_is_exact(pack, "dry");
}

TEST(RunCase, ContinuingAWetRunEqualsTheUninterruptedRun) {
  // The packing stage's small Ew and large k, then the scene's (Ew 2.2e8 Pa, k 1e-7 m/s) in the
  // hold: the water state crosses the restart with a parameter change and live pressures.
  nlohmann::json pack = test_case("packing_small.json");
  expect_continuation_is_exact(pack, "wet");
  const RestartState b = ResultReader(scratch("wet_rest.h5")).final_state();
  const auto& p = std::get<std::vector<double>>(b.array("water/pressure").values);
  EXPECT_TRUE(std::any_of(p.begin(), p.end(), [](double v) { return v != 0.0; })) << "the test needs live pressures";
}

// Every wet stage reports how undrained it was. The packing stage packs with a small Ew, 2e5 Pa,
// as the paper does: against the packed skeleton's bulk modulus (measured ~1e6 Pa from its
// contacts) B is well below 1, the packing is not undrained. The hold after it runs with the
// scene's Ew (2.2e8 Pa) and must report B near 1. So that the test is fast, four layers of grains
// (192) start with gaps of at most 0.3 mm (radii 0.9 .. 1.1 mm, spacing 2.3 mm) and pack for
// 0.1 s.
TEST(RunCase, WetStagesReportSkemptonsB) {
  nlohmann::json whole = test_case("packing_small.json");
  auto& particles = whole["scene"]["particles"];
  particles["lattice"]["counts"] = {8, 6, 4};
  particles["lattice"]["spacing"] = 0.0023;
  particles["radius"] = {{"median", 0.001}, {"log_std", 0.05}, {"clip", {0.0009, 0.0011}}};
  whole["stages"][0]["end"] = {{"time", 0.1}};
  whole["stages"][0]["water"]["bulk_modulus"] = 2e5;
  whole["stages"].push_back(hold_stage(0.002));
  RunOptions o;
  o.result_file = scratch("skempton.h5");
  run_case(whole, o);
  const ResultReader result(o.result_file);
  const auto diagnostics = result.diagnostics();
  auto value = [&](const std::string& key) {
    const auto found = diagnostics.find(key);
    if (found == diagnostics.end()) throw std::out_of_range("no diagnostic " + key);
    return std::get<double>(found->second);
  };
  for (const std::string stage : {"pack", "hold"}) {
    const double B = value(stage + "/skempton_B"), K = value(stage + "/skeleton_bulk_modulus_pa");
    const double n = value(stage + "/bed_porosity"), Ew = value(stage + "/water_bulk_modulus_pa");
    std::printf("%s: B = %.4f (K = %.4g Pa, n = %.4f, Ew = %.3g Pa)\n", stage.c_str(), B, K, n, Ew);
    EXPECT_GT(K, 0.0) << stage;
    // Skempton's formula for the reported values; round-off only.
    EXPECT_NEAR(B, 1 / (1 + n * K / Ew), 1e-12) << stage;
  }
  EXPECT_EQ(value("pack/water_bulk_modulus_pa"), 2e5);
  EXPECT_EQ(value("hold/water_bulk_modulus_pa"), 2.2e8);
  EXPECT_LT(value("pack/skempton_B"), 0.5);
  EXPECT_GT(value("hold/skempton_B"), 0.99);
  // The automatic coupling interval: the soft packing water lets the water's force act once every
  // several steps; the hold's 1100 times stiffer water allows fewer (docs/water.md).
  const auto interval = [&](const std::string& stage) {
    return std::get<std::int64_t>(diagnostics.at(stage + "/water_coupling_interval"));
  };
  std::printf("coupling interval: pack %lld, hold %lld steps\n", static_cast<long long>(interval("pack")),
              static_cast<long long>(interval("hold")));
  EXPECT_GT(interval("pack"), 1);
  EXPECT_LT(interval("hold"), interval("pack"));

  // The reported modulus is that of the run's own contacts: recomputed from the final state
  // (the end of the hold) with a fresh neighbour list. The list's skin does not matter (only
  // touching pairs count), so the two agree to round-off of the summation order.
  const CaseDescription c = parse_case(whole);
  RestartState final = result.final_state();
  NeighbourList neighbours(0.1e-3);
  neighbours.build(final.particles, c.scene.domain.box);
  ContactLaw law(c.scene.contact);
  law.prepare(final.particles);
  const Domain& box = c.scene.domain.box;
  const double volume = box.size().x() * box.size().y() * bed_height(final.particles, box.lo.z());
  const double K = skeleton_bulk_modulus(final.particles, neighbours, law, box.length_x(), volume);
  EXPECT_NEAR(value("hold/skeleton_bulk_modulus_pa"), K, 1e-9 * K);
}

TEST(RunCase, AnExplicitWaterStepOverAGivenIntervalIsRefusedBeforeTheRun) {
  // The explicit update's sub-steps cover one water step; a given coupling interval makes that
  // step span n DEM steps. Accepted every step and automatically, refused at 1000 steps.
  nlohmann::json c = test_case("packing_small.json");
  c["scene"]["water"]["update"] = "explicit";
  auto limits_of = [&](const nlohmann::json& water) {
    nlohmann::json v = c;
    v["stages"][0]["water"].update(water);
    const CaseDescription d = parse_case(v);
    RunnableScene scene = build_scene(d, nullptr, 1);
    refuse_beyond_limits(d, scene);
  };
  EXPECT_NO_THROW(limits_of({{"coupling_interval", 1}}));
  EXPECT_NO_THROW(limits_of({{"coupling_interval", "auto"}}));
  try {
    limits_of({{"coupling_interval", 1000}});
    FAIL() << "expected the interval's water step to be refused";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("refused before the run"), std::string::npos) << m;
    EXPECT_NE(m.find("coupling_interval 1000 steps"), std::string::npos) << m;
    EXPECT_NE(m.find("sub-steps, more than the maximum"), std::string::npos) << m;
  }
}

// Dry constant-volume cycles in strain control: the imposed shear strain has double amplitude
// 2 x 0.01 (to round-off of the integrated plate velocity), the soil resists the imposed
// displacement (shear stress and strain are positively correlated), and the effective vertical
// stress before the cycles is the applied vertical stress.
TEST(RunCase, StrainControlledTorsionImposesItsStrainHistory) {
  nlohmann::json c = test_case("torsion_constant_volume_small.json");  // packed until settled (0.24 s)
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

// The settling criterion ends the consolidation at the first window (consolidation_time / 20)
// after the load ramp (its first half) over which the plate's strain rate stays below it; the
// cycles then run in full. The 288-element bed packed here (until settled, 0.24 s) settles under 20 kPa within one
// window at 1e-2 1/s, while no window gets below 1e-30 1/s (a plate displacement of 5e-35 m over a
// window, below the round-off of its integrated travel), so that one consolidates for the whole
// time. (1e-12 1/s, which the plate on a bed packed for 0.12 s never reached, the plate on the
// settled bed reaches at 0.09 s.)
TEST(RunCase, ConsolidationEndsOnceThePlateSettles) {
  nlohmann::json pack = test_case("torsion_constant_volume_small.json");
  nlohmann::json shear = pack["stages"][1];
  shear.erase("consolidation_creep_strain");  // the rate alone here (the creep: consolidation_windows_test)
  pack["stages"] = nlohmann::json::array({pack["stages"][0]});
  RunOptions o;
  o.result_file = scratch("settle_pack.h5");
  run_case(pack, o);

  shear["consolidation_time"] = 0.1;
  shear["control"]["frequency"] = 40;
  shear["control"]["cycles"] = 1;
  shear["plate_level"] = 0.7;
  nlohmann::json c = pack;
  c["scene"]["particles"] = {{"density", 2650}};
  c["start_from"] = {{"result", o.result_file.string()}};
  auto consolidation = [&](double rate) {
    c["stages"] = nlohmann::json::array({shear});
    c["stages"][0]["consolidation_strain_rate"] = rate;
    RunOptions s;
    s.result_file = scratch("settle_shear.h5");
    run_case(c, s);
    const auto d = ResultReader(s.result_file).diagnostics();
    EXPECT_NEAR(std::get<double>(d.at("shear/max_double_amplitude_strain")), 0.02, 1e-3) << rate;
    const double consolidated = std::get<double>(d.at("shear/consolidation_time_s"));
    EXPECT_NEAR(std::get<double>(d.at("shear/time_s")), consolidated + 1.0 / 40, 1e-4) << rate;
    return consolidated;
  };
  const double settled = consolidation(1e-2);
  EXPECT_GE(settled, 0.05 + 0.005 - 1e-6);
  EXPECT_LT(settled, 0.1 - 0.005);
  EXPECT_NEAR(consolidation(1e-30), 0.1, 1e-4);
}

// A torsion stage types its plate from the bed it is handed, so a bed still falling is refused
// before the stage runs, against the settling criterion's kinetic-energy ratio (1e-5), with the
// limit and the measured value in the message (docs/liquefaction.md: a wet bed packed for 0.1 s,
// still falling at 0.18 m/s, let its plate sink into it and the membrane through a cell). The
// test's wet strip packed for 0.01 s has fallen about g t^2 / 2 = 0.5 mm and moves at about
// g t = 0.1 m/s, a ratio of about v^2 / (2 g 2 r) = 0.25; packed until it settles it starts, and
// its result reports the ratio it started at, below the limit.
TEST(RunCase, ATorsionStageRefusesABedStillInMotion) {
  nlohmann::json falling = test_case("torsion_small.json");
  falling["stages"][0]["end"] = {{"time", 0.01}};
  falling["stages"][1]["control"]["cycles"] = 1;
  RunOptions o;
  o.result_file = scratch("falling.h5");
  try {
    run_case(falling, o);
    ADD_FAILURE() << "a torsion stage started on a falling bed";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("stage 'shear': the bed is still moving"), std::string::npos) << m;
    EXPECT_NE(m.find("above the limit 1e-05"), std::string::npos) << m;
    EXPECT_NE(m.find("kinetic-energy ratio KE / sum(m |g| 2 r) is 0."), std::string::npos) << m;
  }

  nlohmann::json settled = test_case("torsion_small.json");
  settled["stages"][1]["consolidation_time"] = 0.005;
  settled["stages"][1]["control"]["cycles"] = 1;
  settled["stages"][1]["control"]["frequency"] = 200;
  o.result_file = scratch("settled.h5");
  run_case(settled, o);
  const auto d = ResultReader(o.result_file).diagnostics();
  EXPECT_EQ(std::get<std::int64_t>(d.at("pack/settled")), 1);
  const double ratio = std::get<double>(d.at("shear/start_kinetic_energy_ratio"));
  std::printf("settled start: kinetic-energy ratio %.3g\n", ratio);
  EXPECT_GT(ratio, 0.0);
  EXPECT_LE(ratio, 1e-5);
}

}  // namespace
}  // namespace liqdem
