#pragma once
#include <cmath>

#include "core/geometry/Vec3.hpp"

namespace liqdem {

// The calculation region: an axis-aligned box [lo, hi]. Only x may be periodic (the paper's
// hollow-cylinder strip joins its x faces); y and z are bounded by walls or left open.
struct Domain {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Ones();
  bool periodic_x = false;

  Vec3 size() const { return hi - lo; }
  double length_x() const { return hi.x() - lo.x(); }

  // Periodic image of an x coordinate in [lo.x, hi.x).
  double wrap_x(double x) const {
    if (!periodic_x) return x;
    const double L = length_x();
    double r = x - lo.x();
    r -= L * std::floor(r / L);
    if (r >= L) r -= L;  // floor can leave r == L for tiny negative inputs
    return lo.x() + r;
  }

  // Minimum-image separation in x.
  double min_image_dx(double dx) const {
    if (!periodic_x) return dx;
    const double L = length_x();
    return dx - L * std::nearbyint(dx / L);
  }
};

}  // namespace liqdem
