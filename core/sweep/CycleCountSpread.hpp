#pragma once
// N_L of one specimen state over its seeds: the children of a sweep table that differ only in
// their seed (or in the specimen they start from) are one state; per state the arithmetic mean
// and sample standard deviation of N_L over the children that liquefied, the run-outs counted
// apart (their N_L is only a lower bound) and the failures apart again.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqdem {

struct CycleCountSpread {
  nlohmann::json values = nlohmann::json::object();  // the state: every axis value but the seed axes'
  int children = 0;
  int liquefied = 0;
  int run_outs = 0;
  int without_result = 0;  // no N_L at all: failed, cancelled, unfinished, or no torsion stage
  // Over the liquefied children; nullopt when none liquefied (sd: when fewer than two did).
  std::optional<double> mean_cycles, sd_cycles, min_cycles, max_cycles;
  // With run-outs: the mean counting each at the cycles it ran, a lower bound of the true mean.
  std::optional<double> mean_cycles_lower_bound;
};

// The axes whose values make the seeds of one state: over /scene/particles/seed or /start_from/result.
bool is_seed_axis_pointer(const std::string& pointer);

// From a sweep table's rows (sweep_table_json) and the names of its seed axes; states in the
// order of their first child.
std::vector<CycleCountSpread> cycle_count_spreads(const nlohmann::json& table,
                                                  const std::vector<std::string>& seed_axes);

nlohmann::json cycle_count_spread_json(const std::vector<CycleCountSpread>& states);

}  // namespace liqdem
