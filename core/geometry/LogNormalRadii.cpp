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
}

std::vector<double> LogNormalRadii::draw(std::size_t n, std::uint64_t seed) const {
  check();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(std::log(median), log_std);
  std::vector<double> radii;
  radii.reserve(n);
  // The median lies inside the clip range, so at least half of all draws are accepted and the
  // redraw loop ends quickly.
  while (radii.size() < n) {
    const double r = log_std == 0 ? median : std::exp(normal(rng));
    if (r >= min && r <= max) radii.push_back(r);
  }
  return radii;
}

}  // namespace liqdem
