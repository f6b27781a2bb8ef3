#pragma once
// atan2(y, x) for the closed forms of SolidVolumeInCell and SolidFaceFlux: Cephes' rational
// approximation of atan on [0, 0.66] (relative error 2e-16) after an exact octant reduction.
// Within 2 ulps of std::atan2 (tests/water/SolidVolumeInCell_test.cpp measures it); a third of
// its instructions, and no call: the geometry sweep takes several per grain and step. For
// normal finite arguments whose sum |x| + |y| does not overflow (the geometry's are lengths of a
// cell's size): with subnormal or overflowing ones it is wrong, and no caller passes them.
#include <cmath>
#include <numbers>

namespace liqdem {

inline double arctangent(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  if (!(hi > 0.0) || !std::isfinite(hi)) return std::atan2(y, x);  // zeros, infinities, NaN
  // atan(lo / hi) in [0, pi/4]; above tan = 0.66 as pi/4 + atan((lo - hi) / (lo + hi)), whose
  // argument is formed without rounding lo / hi first.
  const bool upper = lo > 0.66 * hi;
  const double t = upper ? (lo - hi) / (lo + hi) : lo / hi;
  const double z = t * t;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  double a = t + t * (z * p / q);
  if (upper) a += std::numbers::pi / 4;
  // The folds add back the parts of pi/2 and pi below their doubles' last bits.
  if (ay > ax) a = (std::numbers::pi / 2 - a) + 6.123233995736765886130e-17;
  if (x < 0.0) a = (std::numbers::pi - a) + 1.224646799147353177226e-16;
  return std::signbit(y) ? -a : a;
}

}  // namespace liqdem
