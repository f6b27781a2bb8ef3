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
// The travel, the membrane surface's (its outside volume's change over its area) against the
// grains' own outer surface's (the first sphere each tile's line meets,
// MembraneSurface::grain_surface: no bridging, no winners). Over the cycles at 1e-6 the sides
// hardly move (nanometres to a few tenths of a micrometre), so there a membrane that stayed put
// would agree with its grains as well as one that follows them; only the consolidation before
// the cycles, which squeezes the specimen under the newly full Pc, moves them far enough to tell.
// Since the stage's start, then: the grains' surface must have moved in at least 10
// micrometres (for the comparison to mean something), and the membrane at least half as far.
// The two part by the change of the membrane's mean sag over the hollows between the outer
// grains, roughly (the membrane's travel averages over every tile, the grains' over the tiles
// whose line meets a grain both times). Along a tile's line the surface is never inside a grain
// (d^2 / 2R <= r - sqrt(r^2 - d^2) for R = d_max >= r), so the sag is never negative; that bounds
// the membrane's travel from above (by the grains' travel plus the sag at the start), not from
// below. The lower bound of half the grains' travel is empirical: the sag shrank under
// consolidation in both packings measured, 45.9 against 32.0 micrometres (session 9) and 57.0
// against 14.7 (session 10, the B run's packing after the coupled solver's round-off changes),
// as the outermost grains the membrane rests on move in towards the recessed ones. The sag's
// share differs by packing, so no upper bound is set. A membrane that did not move (0) fails,
// as does one that lagged its grains by more than half their travel. Over the cycles the two
// must still agree within 1 micrometre (session 9: 0.34 over six cycles): sealed,
// 1 micrometre over the side area (8e-4 m^2) unmatched by the plate would raise u by
// Ew dV / PV, about 50 kPa.
// Measured (session 9, 48 min at a load of 14-19): max |ru| 0.0054, stops 0.0096 of Pc; since
// the stage's start membrane 45.9 and grain surface 32.0 micrometres, over the cycles 0.052 and
// 0.388. Session 10 (23 min at a load of 7-10): max |ru| 0.0012, stops 0.0154 of Pc; since the
// start 57.0 and 14.7 micrometres, over the cycles 0.0215 and 0.0094. Session 11 (branch
// membrane-plate: the packing run until settled, 0.72 s, the membrane draped over the base's and
// the plate's grains too; 24.5 min at a load of 11-16): max |ru| 0.0014, stops 0.0022 of Pc;
// since the start 47.3 and 7.41 micrometres, so the 10 micrometre floor then failed (the settled
// specimen squeezes in less); over the cycles 0.0146 and -0.368. With the ram taking off the
// membrane's push on the plate (main, 7.9 min at a load of 6-10): max |ru| 0.0008, stops 0.0007,
// grains' load 20,060 Pa; since the start 46.9 and 5.84, over the cycles 0.021 and -0.123.
TEST(ReferenceBoundaries, NullTestMembrane) {
  const nlohmann::json c = wet_shear(1e-6, 6);
  const fs::path f = run(c, "null_membrane");
  const RuHistory h = ru_history(f, c["stages"][0]["control"]["frequency"], 6);
  const ResultReader r(f);
  const double stops = number(r, "shear/side_wall_load_fraction");
  std::printf("null, membrane: max |ru| %.4f; stops %.4f of Pc; loaded area %.3f; membrane force over (Pc - u) A "
              "%.4f; the membrane's vertical force on the plate over sigma_v A %.3g; start kinetic-energy ratio %.3g; "
              "tiles on no grain %.4f, lines meeting no grain %ld\n",
              h.largest_abs, stops, number(r, "shear/loaded_area_ratio"), number(r, "shear/membrane_lateral_force_ratio"),
              number(r, "shear/membrane_plate_vertical_force_ratio"), number(r, "shear/start_kinetic_energy_ratio"),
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
  EXPECT_LT(stops, 0.02);
  // The grains carry sigma_v and the plate's weight: the ram takes off the membrane's push on the
  // plate's spherical flanks (0.018 sigma_v A on this packing, which the grains carried less
  // before). Left: the window's ringing and the water's forces on the plate's grains, 0.2 Pa
  // measured; 0.1 % of sigma_v bounds them, a twentieth of the uncorrected shortfall.
  const double weight = number(r, "shear/plate_weight_stress_pa");
  std::printf("  the plate's grain load over the last consolidation window: %.1f Pa, its weight over its area %.1f Pa\n",
              number(r, "shear/consolidation_grain_vertical_stress_pa"), weight);
  EXPECT_NEAR(number(r, "shear/consolidation_grain_vertical_stress_pa"), 20e3 + weight, 1e-3 * 20e3);
  // The floor keeps the half-travel bound able to fail: over the cycles, where the grains barely
  // move, the grain surface's measure reads within 0.4 micrometres of the membrane's, so 5 is
  // more than ten times its noise. (It was 10 until the packing ran until settled, session 11,
  // whose specimen squeezes in 7.41.)
  const double grains = number(r, "shear/grain_surface_inward_travel_m");
  ASSERT_GE(grains, 5e-6) << "the sides moved too little since the stage's start to compare the membrane with them";
  EXPECT_GE(number(r, "shear/membrane_inward_travel_m"), 0.5 * grains);
  EXPECT_NEAR(number(r, "shear/cycles_membrane_inward_travel_m"), number(r, "shear/cycles_grain_surface_inward_travel_m"),
              1e-6);
}

// Undrained B with the membrane: once sealed, sigma_v and Pc raised together by 2 kPa and
// lowered again (the stage's undrained_load_step: holds of one period before the rise, at the
// raised loads and after the fall, du the raised hold's mean excess pressure over the mean of the
// other two, so a drift of the sealed packing's pressure linear in time cancels). Skempton's
// B = 1 / (1 + n K / Ew), n the interior porosity and K the skeleton's bulk modulus when sealed
// (SkeletonBulkModulus, the Voigt estimate), Ew the water's 2.2e8 Pa.
// The bound is one-sided where the physics is: an elastic skeleton takes a share of the step, so
// B <= 1 whatever its stiffness (docs/liquefaction.md, "Undrained B"); 0.005 above 1 (10 Pa of
// the 2 kPa) is left for what the baseline cannot remove: the cap's and plate's ringing over a
// half-period window and a drift that is not linear over the four periods between the outer
// windows (the session 9 run drifted 49 Pa, without a baseline, from the seal to its hold). A
// drift that keeps its direction leaves at most half of itself in du, so the margin holds only
// for a drift of at most 20 Pa between the outer holds, which the test asks too. Below, the formula's
// estimate less 0.03: the loading is not isotropic (x periodic) and the Voigt K is an upper bound,
// so the true B lies between 1 / (1 + 1.36 n K / Ew) and 1 (the docs' reasoning; about 0.015 on
// this strip) and a membrane that let water out would pull B far below.
// Measured (session 9, a rise without a baseline, 33 min at a load of 14-19): 1.013 against
// 0.989 (n 0.399, K 5.95e6 Pa). Session 10, with the baseline, on the packing the code builds
// since the coupled solver's round-off changes (23 min at a load of 6-10): 0.983 (0.984 without
// the baseline, drift 5.4 Pa) against 0.990 (n 0.395, K 5.83e6 Pa).
TEST(ReferenceBoundaries, UndrainedBWithTheMembrane) {
  nlohmann::json c = wet_shear(1e-6, 1);
  c["stages"][0]["undrained_load_step"] = 2000.0;
  const ResultReader r(run(c, "undrained_b"));
  const double measured = number(r, "shear/load_step_B"), expected = number(r, "shear/load_step_expected_B");
  std::printf("undrained B: du / dsigma %.4f (du %.1f Pa; against the hold before alone %.1f Pa; drift from the hold "
              "before to the hold after %.1f Pa), 1 / (1 + n K / Ew) %.4f with n %.4f, K %.4g Pa; stops %.4f of Pc\n",
              measured, number(r, "shear/load_step_pore_pressure_rise_pa"),
              number(r, "shear/load_step_unbaselined_rise_pa"), number(r, "shear/load_step_drift_pa"), expected,
              number(r, "shear/load_step_interior_porosity"), number(r, "shear/load_step_skeleton_bulk_modulus_pa"),
              number(r, "shear/side_wall_load_fraction"));
  std::printf("  travel since the stage's start: membrane %.3g m, grain surface %.3g m\n",
              number(r, "shear/membrane_inward_travel_m"), number(r, "shear/grain_surface_inward_travel_m"));
  EXPECT_LE(std::abs(number(r, "shear/load_step_drift_pa")), 20.0) << "the 0.005 margin above B = 1 assumes a small drift";
  EXPECT_LE(measured, 1.005);
  EXPECT_GE(measured, expected - 0.03);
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
// Measured (session 10, 32 min at a load of 6-10): max |ru| 0.0018, ru after cycle 1 0.0011,
// after cycle 10 0.0014.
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
