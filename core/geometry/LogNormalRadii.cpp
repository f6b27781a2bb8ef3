#include "core/geometry/LogNormalRadii.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace liqdem {

void LogNormalRadii::check() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("radii: " + what); };
  if (!(median > 0)) fail("median must be > 0, got " + std::to_string(median));
  if (!(log_std >= 0)) fail("log_std must be >= 0, got " + std::to_string(log_std));
  if (!(min > 0) || !(max >= min))
    fail("clip range must satisfy 0 < min <= max, got [" + std::to_string(min) + ", " +
         std::to_string(max) + "]");
  if (median < min || median > max)
    fail("median " + std::to_string(median) + " lies outside the clip range");
  if (accepted_fraction() < kLeastAcceptedFraction)
    fail("log_std " + std::to_string(log_std) + " spreads the radii so far beyond the clip range that only " +
         std::to_string(accepted_fraction()) + " of the draws fall inside it (at least " +
         std::to_string(kLeastAcceptedFraction) + " needed)");
}

double LogNormalRadii::accepted_fraction() const {
  if (log_std == 0) return 1;
  const auto below = [this](double r) { return 0.5 * std::erfc(-std::log(r / median) / (log_std * std::sqrt(2.0))); };
  return below(max) - below(min);
}

std::vector<double> LogNormalRadii::draw(std::size_t n, std::uint64_t seed) const {
  check();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(std::log(median), log_std);
  std::vector<double> radii;
  radii.reserve(n);
  // check() asks that at least kLeastAcceptedFraction of the draws fall inside the clip range,
  // so the redraw loop ends.
  while (radii.size() < n) {
    const double r = log_std == 0 ? median : std::exp(normal(rng));
    if (r >= min && r <= max) radii.push_back(r);
  }
  return radii;
}

}  // namespace liqdem
