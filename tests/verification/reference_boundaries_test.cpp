// Label `verification` (CI skips it; each run is the README's strip, on one thread 8-48 minutes
// of wall time on the shared machine of session 9, the wet membrane cases the longest). Issue 14's null tests: boundaries that add no water. The wet strip of
// examples/torsion_quick_wet.json, packed once, is sheared undrained at strain amplitudes far
// below the ~1e-4 threshold strain of sands, where a granular skeleton answers elastically and
// builds no pore pressure: whatever ru the run shows is the boundaries' own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/output/ResultReader.hpp"
#include "core/run/RunCase.hpp"
#include "tests/support/ScratchDir.hpp"

namespace liqdem {
namespace {

namespace fs = std::filesystem;

double number(const ResultReader& r, const std::string& key) { return std::get<double>(r.diagnostics().at(key)); }

nlohmann::json example(const char* name) {
  std::ifstream in(fs::path(LIQDEM_SOURCE_DIR) / "examples" / name);
  return nlohmann::json::parse(in);
}

// The wet strip packed once (its packing stage alone), shared by the runs below.
const fs::path& wet_pack() {
  static const fs::path file = [] {
    const fs::path dir = test::scratch_dir("liqdem_reference_boundaries");
    nlohmann::json c = example("torsion_quick_wet.json");
    c["stages"] = nlohmann::json::array({c["stages"][0]});
    RunOptions o;
    o.threads = 1;
    o.result_file = dir / "pack.h5";
    run_case(c, o);
    return o.result_file;
  }();
  return file;
}

// The shear stage of torsion_quick_wet from the shared packing, at `amplitude` for `cycles`.
nlohmann::json wet_shear(double amplitude, int cycles) {
  nlohmann::json base = example("torsion_quick_wet.json");
  nlohmann::json c = base;
  c["scene"]["particles"] = {{"density", base["scene"]["particles"]["density"]}};
  c["start_from"] = {{"result", wet_pack().string()}};
  c["stages"] = nlohmann::json::array({base["stages"][1]});
  c["stages"][0]["control"]["amplitude"] = amplitude;
  c["stages"][0]["control"]["cycles"] = cycles;
  return c;
}

struct RuHistory {
  double largest_abs = 0;           // over the cycles
  std::vector<double> at_cycle_end; // ru at each cycle's end, from the record nearest it
};

RuHistory ru_history(const fs::path& result, double frequency, int cycles) {
  const ResultReader r(result);
  const SeriesData ru = r.series("shear/pore_pressure_ratio");
  const double t0 = ru.time.front() + number(r, "shear/consolidation_time_s");
  RuHistory h;
  h.at_cycle_end.assign(cycles, 0.0);
  std::vector<double> gap(cycles, 1e9);
  for (std::size_t k = 0; k < ru.time.size(); ++k) {
    const double phase = (ru.time[k] - t0) * frequency;
    if (phase < 0) continue;
    h.largest_abs = std::max(h.largest_abs, std::abs(ru.columns[0].values[k]));
    for (int n = 0; n < cycles; ++n)
      if (std::abs(phase - (n + 1)) < gap[n]) {
        gap[n] = std::abs(phase - (n + 1));
        h.at_cycle_end[n] = ru.columns[0].values[k];
      }
  }
  return h;
}

fs::path run(const nlohmann::json& c, const std::string& name) {
  RunOptions o;
  o.threads = 1;
  o.result_file = test::scratch_dir("liqdem_reference_boundaries") / (name + ".h5");
  run_case(c, o);
  return o.result_file;
}

// Null test, membrane: Pc = sigma_v = 20 kPa, amplitude 1e-6 for 6 cycles. |ru| <= 0.02: 0.02 of
// sigma'_0 is 400 Pa, the pressure a volume change of 400 / Ew_eff = 2e-6 (B near 1, Ew / n about
// 4.5e8 Pa) would give, about 0.2 % of the elastic strain a 1e-6 shear may couple to at most;
// the issue measured 0.001 with the old membrane. The stops take under 2 % of Pc (the issue's
// goal).
// The travel: over the cycles (from their start; the consolidation before them squeezes the
// specimen under the newly full Pc and is no part of a null test), the membrane surface's travel
// (its outside volume's change over its area) and the grains' own outer surface's (the first
// sphere each tile's line meets, MembraneSurface::grain_surface: no bridging, no winners) agree
// within 2 micrometres, 0.14 % of the smallest grain's diameter. Sealed, the specimen cannot
// change volume: 2 micrometres of travel over the side area (8e-4 m^2) unmatched by the plate
// would raise u by Ew dV / PV, about 100 kPa. What the bound catches is a surface that moves
// while the grains under it do not (or the reverse): a membrane whose water is tied to no
// surface, like the per-grain integral of session 7 (28 against 139 micrometres at rest).
// Measured (session 9, 48 min at a load of 14-19): max |ru| 0.0054, stops 0.0096 of Pc, over the
// cycles membrane 0.052 and grain surface 0.388 micrometres.
TEST(ReferenceBoundaries, NullTestMembrane) {
  const nlohmann::json c = wet_shear(1e-6, 6);
  const fs::path f = run(c, "null_membrane");
  const RuHistory h = ru_history(f, c["stages"][0]["control"]["frequency"], 6);
  const ResultReader r(f);
  const double stops = number(r, "shear/side_wall_load_fraction");
  std::printf("null, membrane: max |ru| %.4f; stops %.4f of Pc; loaded area %.3f; membrane force over (Pc - u) A "
              "%.4f; tiles on no grain %.4f, lines meeting no grain %ld\n",
              h.largest_abs, stops, number(r, "shear/loaded_area_ratio"), number(r, "shear/membrane_lateral_force_ratio"),
              number(r, "shear/membrane_unsupported_tile_fraction"),
              static_cast<long>(std::get<std::int64_t>(r.diagnostics().at("shear/grain_surface_missed_tiles"))));
  for (const char* over : {"", "cycles_"}) {
    const std::string k = std::string("shear/") + over;
    std::printf("  travel in %s: membrane %.3g m, grain surface %.3g m, envelope median %.3g m, mean %.3g m\n",
                *over ? "over the cycles" : "since the stage's start", number(r, k + "membrane_inward_travel_m"),
                number(r, k + "grain_surface_inward_travel_m"), number(r, k + "side_envelope_inward_travel_m"),
                number(r, k + "side_mean_envelope_inward_travel_m"));
  }
  EXPECT_LE(h.largest_abs, 0.02);
  EXPECT_NEAR(number(r, "shear/cycles_membrane_inward_travel_m"), number(r, "shear/cycles_grain_surface_inward_travel_m"),
              2e-6);
  EXPECT_LT(stops, 0.02);
}

// Undrained B with the membrane: once sealed, sigma_v and Pc raised together by 2 kPa (the
// stage's undrained_load_step: a rise over one period, a hold over another, du the specimen's
// mean excess pressure over the hold's second half). Skempton's B = 1 / (1 + n K / Ew), n the
// interior porosity and K the skeleton's bulk modulus when sealed (SkeletonBulkModulus, the Voigt
// estimate), Ew the water's 2.2e8 Pa. Within 0.03: see the bound's reasoning in
// docs/liquefaction.md, "Undrained B". Measured (session 9, 33 min at a load of 14-19): 1.013
// against 0.989 (n 0.399, K 5.95e6 Pa). Above 1, which an elastic skeleton cannot give: likely
// the pore pressure's drift after the seal, measured without a baseline (docs/liquefaction.md).
TEST(ReferenceBoundaries, UndrainedBWithTheMembrane) {
  nlohmann::json c = wet_shear(1e-6, 1);
  c["stages"][0]["undrained_load_step"] = 2000.0;
  const ResultReader r(run(c, "undrained_b"));
  const double measured = number(r, "shear/load_step_B"), expected = number(r, "shear/load_step_expected_B");
  std::printf("undrained B: du / dsigma %.4f (du %.1f Pa), 1 / (1 + n K / Ew) %.4f with n %.4f, K %.4g Pa; stops %.4f "
              "of Pc\n",
              measured, number(r, "shear/load_step_pore_pressure_rise_pa"), expected,
              number(r, "shear/load_step_interior_porosity"), number(r, "shear/load_step_skeleton_bulk_modulus_pa"),
              number(r, "shear/side_wall_load_fraction"));
  EXPECT_NEAR(measured, expected, 0.03);
}

// Null test between the rigid y walls (frictionless): the cells see every volume change, so any
// ru is the skeleton's own; same bound and reason as above. Measured (session 9): 0.0016.
TEST(ReferenceBoundaries, NullTestWalls) {
  nlohmann::json c = wet_shear(1e-6, 6);
  c["stages"][0]["sides"] = "walls";
  c["stages"][0].erase("confining_pressure");
  c["stages"][0]["wall_friction"] = 0.0;
  const RuHistory h = ru_history(run(c, "null_walls"), c["stages"][0]["control"]["frequency"], 6);
  std::printf("null, walls: max |ru| %.4f\n", h.largest_abs);
  EXPECT_LE(h.largest_abs, 0.02);
}

// Null test dry at constant volume (examples/torsion_quick.json at 1e-6): ru = 1 - sigma_v /
// sigma_v0 with sigma_v0 the plate's mean over the last consolidation window. One sample of the
// ringing plate could be off by more than 0.02 of sigma_v0; the mean is not. Measured (session
// 9): 0.0003.
TEST(ReferenceBoundaries, NullTestDryConstantVolume) {
  nlohmann::json c = example("torsion_quick.json");
  c["stages"][1]["control"]["amplitude"] = 1e-6;
  c["stages"][1]["control"]["cycles"] = 6;
  const RuHistory h = ru_history(run(c, "null_constant_volume"), c["stages"][1]["control"]["frequency"], 6);
  std::printf("null, dry constant volume: max |ru| %.4f\n", h.largest_abs);
  EXPECT_LE(h.largest_abs, 0.02);
}

// Elastic threshold: 1e-5 for 10 cycles, a tenth of the ~1e-4 threshold strain of sands, builds
// (almost) no pore pressure: ru_max <= 0.03 and no drift, ru after cycle 10 minus after cycle 1
// <= 0.01 (the bounds; a consolidation still creeping at 5e-4 strain per cycle would add
// about 0.17 per cycle, and a membrane that leaks or pumps water shows as such a drift).
TEST(ReferenceBoundaries, ElasticThresholdMembrane) {
  const nlohmann::json c = wet_shear(1e-5, 10);
  const RuHistory h = ru_history(run(c, "elastic_membrane"), c["stages"][0]["control"]["frequency"], 10);
  std::printf("elastic, membrane: max |ru| %.4f; ru after cycle 1 %.4f, after cycle 10 %.4f\n", h.largest_abs,
              h.at_cycle_end[0], h.at_cycle_end[9]);
  EXPECT_LE(h.largest_abs, 0.03);
  EXPECT_LE(h.at_cycle_end[9] - h.at_cycle_end[0], 0.01);
}

}  // namespace
}  // namespace liqdem
