#include "core/stages/ConsolidationWindows.hpp"

#include <cmath>

namespace liqdem {

ConsolidationWindows::ConsolidationWindows(double window, double height, double period,
                                           std::optional<double> strain_rate, std::optional<double> creep_strain)
    : window_(window), height_(height), period_(period), rate_limit_(strain_rate), creep_limit_(creep_strain) {}

bool ConsolidationWindows::observe(double t, double plate_dz, double soil_stress) {
  stress_sum_ += soil_stress;
  ++stress_steps_;
  if (boundaries_.empty()) {
    boundaries_.emplace_back(t, plate_dz);
    return false;
  }
  if (t < boundaries_.back().first + window_) return false;
  closed_stress_ = stress_sum_ / static_cast<double>(stress_steps_);
  stress_sum_ = 0;
  stress_steps_ = 0;
  const double rate = std::abs(plate_dz - boundaries_.back().second) / ((t - boundaries_.back().first) * height_);
  boundaries_.emplace_back(t, plate_dz);
  // The latest boundary at least one period back; older ones are no longer needed.
  while (boundaries_.size() > 2 && boundaries_[1].first <= t - period_) boundaries_.pop_front();
  if (boundaries_.front().first <= t - period_) creep_ = std::abs(plate_dz - boundaries_.front().second) / height_;
  if (!rate_limit_ && !creep_limit_) return false;
  const bool slow = !rate_limit_ || rate < *rate_limit_;
  const bool little = !creep_limit_ || (creep_ && *creep_ < *creep_limit_);
  return slow && little;
}

std::optional<double> ConsolidationWindows::mean_stress() const {
  if (closed_stress_) return closed_stress_;
  if (stress_steps_ > 0) return stress_sum_ / static_cast<double>(stress_steps_);
  return std::nullopt;
}

}  // namespace liqdem
