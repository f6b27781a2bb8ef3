// The torsion consolidation's end and sigma_v0 (ConsolidationWindows), on prescribed plate
// histories.
#include "core/stages/ConsolidationWindows.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace liqdem;

namespace {
constexpr double dt = 1e-5, window = 0.01, height = 0.02, period = 0.05;
}  // namespace

// A plate ringing at 200 Hz about 20 kPa (amplitude 1 kPa, two periods per window): the mean
// over the last window is 20 kPa to the sampling's round-off (1e-3 Pa over 1000 steps), while one
// sample is anywhere within 1 kPa, 0.05 of sigma_v0.
TEST(ConsolidationWindows, SigmaV0IsTheLastWindowsMeanNotASampleOfTheRinging) {
  ConsolidationWindows w(window, height, period, std::nullopt, std::nullopt);
  double t = 0;
  for (int n = 0; n < 3500; ++n, t += dt) EXPECT_FALSE(w.observe(t, 0.0, 2e4 + 1e3 * std::sin(2 * std::numbers::pi * 200 * t)));
  ASSERT_TRUE(w.mean_stress());
  EXPECT_NEAR(*w.mean_stress(), 2e4, 1.0);
}

// A plate creeping at a constant 0.004 1/s passes a rate limit of 0.01 1/s at the first window,
// but creeps 0.004 x 0.05 = 2e-4 per period: a creep limit of 1e-4 holds the cycles back for
// good, one of 3e-4 lets them start once the windows span a period (six boundaries, 0.05 s
// after the first step), with the creep measured over that period to 1 %.
TEST(ConsolidationWindows, TheCreepLimitBoundsThePlatesStrainOverAPeriod) {
  const double rate = 0.004;
  auto first_start = [&](std::optional<double> rate_limit, std::optional<double> creep_limit) {
    ConsolidationWindows w(window, height, period, rate_limit, creep_limit);
    for (int n = 0; n < 20000; ++n) {
      const double t = n * dt;
      if (w.observe(t, -rate * height * t, 2e4)) return t;
    }
    return -1.0;
  };
  EXPECT_NEAR(first_start(0.01, std::nullopt), window, 2 * dt);
  EXPECT_EQ(first_start(0.01, 1e-4), -1.0);
  EXPECT_NEAR(first_start(0.01, 3e-4), period, 2 * dt);
  ConsolidationWindows w(window, height, period, std::nullopt, 3e-4);
  for (int n = 0; n <= 5000; ++n) w.observe(n * dt, -rate * height * n * dt, 2e4);
  ASSERT_TRUE(w.creep_strain());
  EXPECT_NEAR(*w.creep_strain(), rate * period, 0.01 * rate * period);
}
