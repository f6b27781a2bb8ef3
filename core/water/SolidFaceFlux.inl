#pragma once
// Template part of SolidFaceFlux.hpp.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "core/water/Arctangent.hpp"
#include "core/water/SolidVolumeInCell.hpp"

namespace liqdem {

template <class Section>
void for_each_face_section(const CellGrid& grid, const Vec3& centre, double r, Section&& section) {
  const auto wrap_or_clamp = [&](int axis, int& lo, int& hi) {
    if (grid.is_periodic(axis)) return;
    lo = std::max(lo, 0);
    hi = std::min(hi, grid.n[axis] - 1);
  };
  // One plane m of axis d strictly inside the sphere: its disc's part in each face square. The
  // axis is a compile-time constant, so indexing by it and its periodicity cost nothing.
  const auto plane = [&]<int d>(std::integral_constant<int, d>, int m) {
    constexpr int e1 = d == 2 ? 0 : d + 1, e2 = d == 0 ? 2 : d - 1;
    const double t = grid.lo[d] + m * grid.h - centre[d];
    const double rho2 = r * r - t * t;
    if (rho2 <= 0.0) return;
    const double rho = std::sqrt(rho2);
    // Squares of the plane the disc covers, along e1 and e2.
    int lo1 = detail::floor_to_int((centre[e1] - rho - grid.lo[e1]) * grid.inv_h);
    int hi1 = detail::floor_to_int((centre[e1] + rho - grid.lo[e1]) * grid.inv_h);
    int lo2 = detail::floor_to_int((centre[e2] - rho - grid.lo[e2]) * grid.inv_h);
    int hi2 = detail::floor_to_int((centre[e2] + rho - grid.lo[e2]) * grid.inv_h);
    // Most discs lie inside one square: their whole area, no quadrant terms. Most others are
    // cut by one line: the segment beyond it, rho^2 acos(s / rho) - s sqrt(rho^2 - s^2), s = |t|.
    // Most of the rest by one line each way: with Q the part beyond both, the four squares
    // take A - S1 - S2 + Q, S1 - Q, S2 - Q and Q (S the segments beyond each line).
    const bool one_square = lo1 == hi1 && lo2 == hi2;
    const bool one_line = (hi1 - lo1) + (hi2 - lo2) == 1;
    const bool two_lines = hi1 - lo1 == 1 && hi2 - lo2 == 1;
    const double disc = std::numbers::pi * rho2;
    // The disc's area on the high side of the line at offset s from its centre.
    const auto beyond_line = [&](double s) {
      const double a = std::abs(s), q = std::sqrt(std::max(0.0, rho2 - a * a));
      const double beyond = rho2 * arctangent(q, a) - a * q;
      return s >= 0.0 ? beyond : disc - beyond;
    };
    const int line_axis = hi1 > lo1 ? e1 : e2, line = hi1 > lo1 ? hi1 : hi2;
    double above_line = 0.0;   // one line: the disc's area on its high side
    double above[2] = {0, 0};  // two lines: beyond each, and beyond both
    double both = 0.0;
    if (one_line) above_line = beyond_line(grid.lo[line_axis] + line * grid.h - centre[line_axis]);
    if (two_lines) {
      const double s = grid.lo[e1] + hi1 * grid.h - centre[e1], t = grid.lo[e2] + hi2 * grid.h - centre[e2];
      above[0] = beyond_line(s);
      above[1] = beyond_line(t);
      const double corner = detail::disc_corner_area(rho, std::abs(s), std::abs(t));
      both = s >= 0.0 ? (t >= 0.0 ? corner : above[0] - corner)
                      : (t >= 0.0 ? above[1] - corner : above[0] + above[1] - disc + corner);
    }
    const int line1 = hi1, line2 = hi2;  // before clamping: the squares' high indices
    wrap_or_clamp(e1, lo1, hi1);
    wrap_or_clamp(e2, lo2, hi2);
    const bool high_boundary = !grid.is_periodic(d) && m == grid.n[d];
    int ijk[3];
    ijk[d] = grid.is_periodic(d) ? detail::wrap_index(m, grid.n[d]) : (high_boundary ? m - 1 : m);
    for (int j = lo2; j <= hi2; ++j)
      for (int i = lo1; i <= hi1; ++i) {
        double area = disc;
        if (one_line) {
          const bool high_side = (line_axis == e1 ? i : j) == line;
          area = high_side ? above_line : area - above_line;
        } else if (two_lines) {
          const bool high1 = i == line1, high2 = j == line2;
          area = high1 ? (high2 ? both : above[0] - both) : (high2 ? above[1] - both : disc - above[0] - above[1] + both);
        } else if (!one_square) {
          const double a0 = grid.lo[e1] + i * grid.h - centre[e1], a1 = a0 + grid.h;
          const double b0 = grid.lo[e2] + j * grid.h - centre[e2], b1 = b0 + grid.h;
          area = disc_quadrant_area(rho, a0, b0) - disc_quadrant_area(rho, a1, b0) - disc_quadrant_area(rho, a0, b1) +
                 disc_quadrant_area(rho, a1, b1);
        }
        ijk[e1] = grid.is_periodic(e1) ? detail::wrap_index(i, grid.n[e1]) : i;
        ijk[e2] = grid.is_periodic(e2) ? detail::wrap_index(j, grid.n[e2]) : j;
        section(d, grid.index(ijk[0], ijk[1], ijk[2]), high_boundary, area);
      }
  };
  // The planes strictly inside the sphere, axis by axis.
  const auto planes_of = [&]<int d>(std::integral_constant<int, d> axis) {
    const double u = (centre[d] - grid.lo[d]) * grid.inv_h;
    int first = detail::floor_to_int(u - r * grid.inv_h) + 1;
    int last = detail::floor_to_int(u + r * grid.inv_h);
    if (!grid.is_periodic(d)) {
      first = std::max(first, 0);
      last = std::min(last, grid.n[d]);
    }
    for (int m = first; m <= last; ++m) plane(axis, m);
  };
  planes_of(std::integral_constant<int, 0>{});
  planes_of(std::integral_constant<int, 1>{});
  planes_of(std::integral_constant<int, 2>{});
}

}  // namespace liqdem
