#pragma once
// Per-cycle figures of a torsion result's "shear" stage, for the tests that compare runs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/output/ResultReader.hpp"

namespace liqdem::test_support {

struct TorsionCycle {
  double peak_ru = 0, tau_amplitude = 0, min_sigma = std::numeric_limits<double>::infinity();
};

struct TorsionCycles {
  std::vector<TorsionCycle> cycles;
  double sigma0 = 0;  // effective normal stress just before the cycles
  bool liquefied = false;
};

// `count` cycles at `frequency`, from the end of the consolidation; the last record, at the end
// of the last cycle, belongs to it. Prints them under `label`.
inline TorsionCycles torsion_cycles(const std::filesystem::path& result, double frequency, std::size_t count,
                                    const std::string& label) {
  const ResultReader r(result);
  const auto d = r.diagnostics();
  TorsionCycles run;
  run.liquefied = std::get<std::int64_t>(d.at("shear/liquefied")) == 1;
  const SeriesData ru = r.series("shear/pore_pressure_ratio"), tau = r.series("shear/shear_stress"),
                   sigma = r.series("shear/effective_normal_stress");
  const double t_cycles = ru.time.front() + std::get<double>(d.at("shear/consolidation_time_s"));
  run.cycles.resize(count);
  for (std::size_t k = 0; k < ru.time.size(); ++k) {
    const double phase = (ru.time[k] - t_cycles) * frequency;
    if (phase < 0) {
      run.sigma0 = sigma.columns[0].values[k];
      continue;
    }
    TorsionCycle& c = run.cycles[std::min(static_cast<std::size_t>(phase), count - 1)];
    c.peak_ru = std::max(c.peak_ru, ru.columns[0].values[k]);
    c.tau_amplitude = std::max(c.tau_amplitude, std::abs(tau.columns[0].values[k]));
    c.min_sigma = std::min(c.min_sigma, sigma.columns[0].values[k]);
  }
  for (std::size_t n = 0; n < count; ++n)
    std::printf("%s cycle %zu: ru peak %.3f, |tau| %.0f Pa, sigma' min %.0f Pa\n", label.c_str(), n + 1,
                run.cycles[n].peak_ru, run.cycles[n].tau_amplitude, run.cycles[n].min_sigma);
  return run;
}

// ru at the end of each of `count` cycles at `frequency` after the consolidation: the record
// nearest that time (the series' interval, 1 ms in the campaign's cases, is 2 % of a cycle).
inline std::vector<double> ru_at_cycle_ends(const std::filesystem::path& result, double frequency, int count) {
  const ResultReader r(result);
  const SeriesData ru = r.series("shear/pore_pressure_ratio");
  const double t_cycles = ru.time.front() + std::get<double>(r.diagnostics().at("shear/consolidation_time_s"));
  std::vector<double> out;
  for (int n = 1; n <= count; ++n) {
    const double t = t_cycles + n / frequency;
    std::size_t best = 0;
    for (std::size_t k = 0; k < ru.time.size(); ++k) {
      if (std::abs(ru.time[k] - t) < std::abs(ru.time[best] - t)) best = k;
    }
    out.push_back(ru.columns[0].values[best]);
  }
  return out;
}

}  // namespace liqdem::test_support
