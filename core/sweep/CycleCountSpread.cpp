#include "core/sweep/CycleCountSpread.hpp"

#include <algorithm>
#include <cmath>

namespace liqdem {

namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(); }

}  // namespace

bool is_seed_axis_pointer(const std::string& pointer) {
  return pointer == "/scene/particles/seed" || pointer == "/start_from/result";
}

std::vector<CycleCountSpread> cycle_count_spreads(const json& table, const std::vector<std::string>& seed_axes) {
  std::vector<CycleCountSpread> states;
  std::vector<std::vector<double>> liquefied_cycles, run_out_cycles;
  for (const auto& row : table.at("rows")) {
    json values = row.at("values");
    for (const auto& axis : seed_axes) values.erase(axis);
    auto found = std::find_if(states.begin(), states.end(), [&](const CycleCountSpread& s) { return s.values == values; });
    if (found == states.end()) {
      states.push_back({});
      states.back().values = values;
      liquefied_cycles.emplace_back();
      run_out_cycles.emplace_back();
      found = states.end() - 1;
    }
    const auto k = static_cast<std::size_t>(found - states.begin());
    CycleCountSpread& state = *found;
    ++state.children;
    const auto& liquefied = row.at("liquefied");
    if (!liquefied.is_boolean() || row.at("state") != "succeeded") {
      ++state.without_result;
    } else if (liquefied.get<bool>()) {
      ++state.liquefied;
      liquefied_cycles[k].push_back(row.at("cycles_to_liquefaction").get<double>());
    } else {
      ++state.run_outs;
      const auto& applied = row.at("cycles_applied");
      run_out_cycles[k].push_back(applied.is_number() ? applied.get<double>() : 0.0);
    }
  }
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto& n = liquefied_cycles[k];
    double sum = 0.0;
    for (double v : n) sum += v;
    if (!run_out_cycles[k].empty()) {
      double bound = sum;
      for (double v : run_out_cycles[k]) bound += v;
      states[k].mean_cycles_lower_bound = bound / static_cast<double>(n.size() + run_out_cycles[k].size());
    }
    if (n.empty()) continue;
    const double mean = sum / static_cast<double>(n.size());
    states[k].mean_cycles = mean;
    states[k].min_cycles = *std::min_element(n.begin(), n.end());
    states[k].max_cycles = *std::max_element(n.begin(), n.end());
    if (n.size() >= 2) {
      double squares = 0.0;
      for (double v : n) squares += (v - mean) * (v - mean);
      states[k].sd_cycles = std::sqrt(squares / static_cast<double>(n.size() - 1));
    }
  }
  return states;
}

json cycle_count_spread_json(const std::vector<CycleCountSpread>& states) {
  json out = json::array();
  for (const auto& s : states) {
    out.push_back({{"values", s.values},
                   {"children", s.children},
                   {"liquefied", s.liquefied},
                   {"run_outs", s.run_outs},
                   {"without_result", s.without_result},
                   {"mean_cycles", optional_json(s.mean_cycles)},
                   {"sd_cycles", optional_json(s.sd_cycles)},
                   {"min_cycles", optional_json(s.min_cycles)},
                   {"max_cycles", optional_json(s.max_cycles)},
                   {"mean_cycles_lower_bound", optional_json(s.mean_cycles_lower_bound)}});
  }
  return out;
}

}  // namespace liqdem
