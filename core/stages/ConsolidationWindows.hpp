#pragma once
// The end of a torsion specimen's consolidation, judged on windows of the plate's motion once the
// loads are up (a window, not the instant: the plate rings on the bed's contacts). The plate's
// mean strain rate over the last window (consolidation_strain_rate) and its strain over the last
// loading period (consolidation_creep_strain: what the specimen would creep in one cycle) must
// both be below their limits, where given; the soil's vertical stress on the plate is averaged
// over the same windows, the sigma_v0 a constant-volume run counts ru from.
#include <deque>
#include <optional>
#include <utility>

namespace liqdem {

class ConsolidationWindows {
 public:
  // window [s], specimen height [m], loading period [s]; the limits [1/s] and [1] as given.
  ConsolidationWindows(double window, double height, double period, std::optional<double> strain_rate,
                       std::optional<double> creep_strain);
  // One step under the full loads at time t: the plate's settlement since the stage start (m,
  // positive up) and the soil's vertical stress on it (Pa). True when a window closes here and
  // every given limit holds (never without a limit).
  bool observe(double t, double plate_dz, double soil_stress);
  // Mean soil stress over the last closed window, or over the steps since the first if none
  // closed yet; nullopt before any step.
  std::optional<double> mean_stress() const;
  // The plate's strain over the last whole loading period, from the window boundaries (the span
  // is at least one period, at most one period and a window); nullopt until the windows span one.
  std::optional<double> creep_strain() const { return creep_; }

 private:
  double window_, height_, period_;
  std::optional<double> rate_limit_, creep_limit_;
  std::deque<std::pair<double, double>> boundaries_;  // (t, plate_dz) at the windows' starts
  double stress_sum_ = 0;
  long stress_steps_ = 0;
  std::optional<double> closed_stress_, creep_;
};

}  // namespace liqdem
