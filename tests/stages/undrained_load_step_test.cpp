// The B check's schedule and baseline (UndrainedLoadStep), on prescribed pore-pressure histories.
#include "core/stages/UndrainedLoadStep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

using namespace liqdem;

namespace {
constexpr double dt = 1e-5, frequency = 20, increment = 2000, sealed = 0.3;

UndrainedLoadStep stepped(const std::function<double(double, double)>& u_of_t_and_rise) {
  UndrainedLoadStep s{sealed, frequency, increment};
  for (double t = sealed; t < s.end(); t += dt) s.observe(t, u_of_t_and_rise(t, s.rise(t)));
  return s;
}
}  // namespace

TEST(UndrainedLoadStep, HoldsRisesHoldsFallsHolds) {
  const UndrainedLoadStep s{sealed, frequency, increment};
  const double T = 1 / frequency;
  EXPECT_DOUBLE_EQ(s.end(), sealed + 5 * T);
  EXPECT_EQ(s.rise(sealed + 0.9 * T), 0.0);
  EXPECT_NEAR(s.rise(sealed + 1.5 * T), 0.5 * increment, 1e-9);
  EXPECT_NEAR(s.rise(sealed + 2.5 * T), increment, 1e-9);
  EXPECT_NEAR(s.rise(sealed + 3.25 * T), 0.75 * increment, 1e-9);
  EXPECT_NEAR(s.rise(sealed + 4.5 * T), 0.0, 1e-9);
}

// u = B * rise + a drift of 25 Pa per period (about the 49 Pa session 9's unbaselined B of 1.013
// held over its two periods): against the hold before alone the rise reads 2 periods of drift
// too much, B 0.989 becomes 1.014; against the mean of the holds before and after the drift
// cancels, to the sampling's step: a window that takes one sample more than another (1 in 2500)
// moves its mean by about 2.5e-3 Pa of drift, so 1e-5 of B (0.02 Pa) and 0.01 Pa on the drift.
TEST(UndrainedLoadStep, ALinearDriftCancelsFromTheBaselinedRise) {
  const double B = 0.989, drift_per_s = 25 * frequency;
  const UndrainedLoadStep s = stepped([&](double t, double rise) { return 300 + B * rise + drift_per_s * (t - sealed); });
  EXPECT_NEAR(s.pore_pressure_rise() / increment, B, 1e-5);
  EXPECT_NEAR(s.unbaselined_rise() / increment, B + 2 * 25 / increment, 1e-5);
  EXPECT_NEAR(s.drift(), 4 * 25, 0.01);
}

// Ringing of the cap, 200 Pa, at frequencies that fit no whole number of cycles in a
// half-period window (about 10-11 cycles of 405-437 Hz in 25 ms): a window's mean keeps at most
// A / (pi N) of it, so du at most 2 A / (pi N), about 12 Pa (6e-3 of B); measured 1-6 Pa. Windows
// of a single step would keep up to the whole 200 Pa.
TEST(UndrainedLoadStep, TheWindowsAverageTheRinging) {
  const double B = 0.97, amplitude = 200, window = 0.5 / frequency;
  for (double ring : {405.0, 413.0, 437.0}) {
    const UndrainedLoadStep s = stepped([&](double t, double rise) {
      return B * rise + amplitude * std::sin(2 * std::numbers::pi * ring * (t - sealed) + 0.3);
    });
    const double cycles_per_window = ring * window;
    EXPECT_NEAR(s.pore_pressure_rise(), B * increment, 2 * amplitude / (std::numbers::pi * cycles_per_window))
        << ring << " Hz";
  }
}

// A drift that decays (a packing settling after the seal, 200 Pa with a time constant of 2
// periods) is not linear: the baseline interpolates the chord between the outer windows, and the
// curvature under it stays in du. The windows' means are about 62, 150 and 181 Pa of drift: against
// the hold before alone du carries 87 Pa of it, against the chord about 27, a third. For a
// monotone drift the middle window lies between the outer two, so what is left is at most half the
// drift between them (load_step_drift_pa, 119 Pa here).
TEST(UndrainedLoadStep, ADecayingDriftLeavesItsCurvature) {
  const double B = 0.989, tau = 2 / frequency;
  const UndrainedLoadStep s =
      stepped([&](double t, double rise) { return B * rise + 200 * (1 - std::exp(-(t - sealed) / tau)); });
  const double left = std::abs(s.pore_pressure_rise() - B * increment);
  const double unbaselined = std::abs(s.unbaselined_rise() - B * increment);
  EXPECT_NEAR(unbaselined, 87.0, 2.0);
  EXPECT_LT(left, 0.4 * unbaselined);
  EXPECT_LT(left, 0.5 * s.drift());
}
