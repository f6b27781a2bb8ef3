#pragma once
#include <algorithm>

namespace liqdem {

// Skempton's B check on a sealed specimen with a baseline, du = u_raised - (u_before + u_after) / 2:
// a hold of one period at the sealed loads, a linear rise by `increment` over one period, a hold,
// a linear fall back over one, a hold. u is averaged over the second half of each hold (the cap
// and the plate ring as a ramp ends); the three windows are two periods apart, so the mean of
// the outer two is the pressure the sealed specimen would have drifted to at the middle one
// without the step, and a drift linear in time cancels from du.
struct UndrainedLoadStep {
  UndrainedLoadStep() = default;
  UndrainedLoadStep(double start_s, double frequency_per_s, double increment_pa)
      : start(start_s), frequency(frequency_per_s), increment(increment_pa) {}

  double start = 0;      // s, when sealed
  double frequency = 0;  // 1/s, the loading's: one period is 1 / frequency
  double increment = 0;  // Pa, on sigma_v and Pc

  static constexpr double periods = 5;  // from the seal to the cycles' start
  double end() const { return start + periods / frequency; }
  // The step's rise on sigma_v and Pc at t [Pa].
  double rise(double t) const {
    const double phase = (t - start) * frequency;
    return increment * (std::clamp(phase - 1, 0.0, 1.0) - std::clamp(phase - 3, 0.0, 1.0));
  }
  // One step's specimen excess pressure u [Pa] at t.
  void observe(double t, double u) {
    const double phase = (t - start) * frequency;
    for (int hold = 0; hold < 3; ++hold)
      if (phase >= 2 * hold + 0.5 && phase < 2 * hold + 1) {
        sum_[hold] += u;
        ++steps_[hold];
      }
  }
  double mean(int hold) const { return sum_[hold] / static_cast<double>(std::max(1L, steps_[hold])); }
  double pore_pressure_rise() const { return mean(1) - 0.5 * (mean(0) + mean(2)); }  // du
  double unbaselined_rise() const { return mean(1) - mean(0); }  // against the hold before alone
  double drift() const { return mean(2) - mean(0); }             // from the hold before to the one after

 private:
  double sum_[3] = {0, 0, 0};
  long steps_[3] = {0, 0, 0};
};

}  // namespace liqdem
