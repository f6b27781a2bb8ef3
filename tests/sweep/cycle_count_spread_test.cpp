// N_L per specimen state over its seeds, from a sweep table: mean and sample standard deviation
// over the liquefied children, run-outs and failures counted apart.
#include <cmath>

#include <gtest/gtest.h>

#include "core/sweep/CycleCountSpread.hpp"
#include "core/sweep/SweepTable.hpp"

namespace liqdem {
namespace {

SweepRow torsion_row(std::size_t child, std::vector<nlohmann::json> values, double cycles_to_liquefaction) {
  const nlohmann::json run_case{{"stages", {{{"type", "torsion_shear"}, {"name", "shear"},
                                             {"control", {{"mode", "strain"}, {"amplitude", 0.005}, {"cycles", 6}}}}}}};
  return {child, std::move(values), std::nullopt, "succeeded", "", run_case,
          {{"shear/cycles_to_liquefaction", cycles_to_liquefaction}}};
}

TEST(CycleCountSpread, MeanAndSdPerStateOverItsSeedsWithRunOutsApart) {
  const std::vector<SweepAxis> axes{{"friction", "/stages/0/friction", {0.6, 0.05}},
                                    {"seed", "/scene/particles/seed", {1, 2, 3}}};
  std::vector<SweepRow> rows;
  rows.push_back(torsion_row(0, {0.6, 1}, 1.5));
  rows.push_back(torsion_row(1, {0.6, 2}, 2.0));
  rows.push_back(torsion_row(2, {0.6, 3}, 3.1));
  rows.push_back(torsion_row(3, {0.05, 1}, 4.0));
  rows.push_back(torsion_row(4, {0.05, 2}, -1.0));  // ran its 6 cycles without liquefying
  rows.push_back({5, {0.05, 3}, std::nullopt, "failed", "boom", rows[0].run_case, nullptr});
  const auto table = sweep_table_json(axes, rows);
  EXPECT_EQ(table["seed_axes"], nlohmann::json::array({"seed"}));
  const auto& states = table["states"];
  ASSERT_EQ(states.size(), 2u);

  EXPECT_EQ(states[0]["values"], (nlohmann::json{{"friction", 0.6}}));
  EXPECT_EQ(states[0]["children"], 3);
  EXPECT_EQ(states[0]["liquefied"], 3);
  EXPECT_EQ(states[0]["run_outs"], 0);
  const double mean = (1.5 + 2.0 + 3.1) / 3.0;
  const double sd = std::sqrt((std::pow(1.5 - mean, 2) + std::pow(2.0 - mean, 2) + std::pow(3.1 - mean, 2)) / 2.0);
  EXPECT_NEAR(states[0]["mean_cycles"].get<double>(), mean, 1e-12);
  EXPECT_NEAR(states[0]["sd_cycles"].get<double>(), sd, 1e-12);
  EXPECT_EQ(states[0]["min_cycles"], 1.5);
  EXPECT_EQ(states[0]["max_cycles"], 3.1);
  EXPECT_TRUE(states[0]["mean_cycles_lower_bound"].is_null());

  // One liquefied: a mean but no sd; the run-out bounds the mean from below at its 6 cycles.
  EXPECT_EQ(states[1]["liquefied"], 1);
  EXPECT_EQ(states[1]["run_outs"], 1);
  EXPECT_EQ(states[1]["without_result"], 1);
  EXPECT_EQ(states[1]["mean_cycles"], 4.0);
  EXPECT_TRUE(states[1]["sd_cycles"].is_null());
  EXPECT_NEAR(states[1]["mean_cycles_lower_bound"].get<double>(), 5.0, 1e-12);
}

TEST(CycleCountSpread, SpecimensGivenByStartFromAreSeedsAndNoSeedAxisMakesOneStatePerRow) {
  EXPECT_TRUE(is_seed_axis_pointer("/start_from/result"));
  EXPECT_TRUE(is_seed_axis_pointer("/scene/particles/seed"));
  EXPECT_FALSE(is_seed_axis_pointer("/stages/1/control/cyclic_stress_ratio"));
  const std::vector<SweepAxis> axes{{"specimen", "/start_from/result", {"a.h5", "b.h5"}}};
  auto table = sweep_table_json(axes, {torsion_row(0, {"a.h5"}, 2.0), torsion_row(1, {"b.h5"}, -1.0)});
  ASSERT_EQ(table["states"].size(), 1u);
  EXPECT_EQ(table["states"][0]["values"], nlohmann::json::object());
  EXPECT_EQ(table["states"][0]["mean_cycles"], 2.0);
  EXPECT_EQ(table["states"][0]["mean_cycles_lower_bound"], 4.0);
  // Without the seed axis every row is its own state.
  const auto states = cycle_count_spreads(table, {});
  EXPECT_EQ(states.size(), 2u);
  EXPECT_FALSE(states[1].mean_cycles);
  EXPECT_EQ(states[1].run_outs, 1);
  // Only run-outs: no mean, but the bound from the cycles they ran.
  ASSERT_TRUE(states[1].mean_cycles_lower_bound);
  EXPECT_EQ(*states[1].mean_cycles_lower_bound, 6.0);
}

}  // namespace
}  // namespace liqdem
