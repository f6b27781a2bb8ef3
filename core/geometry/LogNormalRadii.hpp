#pragma once
#include <cstdint>
#include <vector>

namespace liqdem {

// Grain radii: log-normal with the given median and standard deviation of ln r, clipped to
// [min, max] by redrawing (so the shape inside the clip range is the log-normal's, not a pile-up
// at the bounds).
struct LogNormalRadii {
  double median = 1e-3;  // m
  double log_std = 0.25; // standard deviation of ln r
  double min = 0.6e-3;   // m
  double max = 1.6e-3;   // m

  // The share of log-normal draws inside [min, max]: Phi(ln(max / median) / log_std) -
  // Phi(ln(min / median) / log_std), 1 without spread.
  double accepted_fraction() const;
  // The least accepted_fraction drawn by redrawing: below it the redraws (on average one over
  // the fraction per radius) would make a validation or a run hang on a spread far wider than
  // its clip range.
  static constexpr double kLeastAcceptedFraction = 0.01;

  // Throws std::invalid_argument naming the field when the distribution cannot be drawn.
  void check() const;

  // n radii from a seeded generator: the same seed gives the same radii, bit for bit.
  std::vector<double> draw(std::size_t n, std::uint64_t seed) const;
};

}  // namespace liqdem
