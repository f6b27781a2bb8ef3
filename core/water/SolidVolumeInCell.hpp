#pragma once
// Exact volume of a sphere inside axis-aligned boxes (sphere-box intersection, closed form) and
// its distribution over the cells of a CellGrid. See docs/water.md for the derivation.
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"

namespace liqdem {

// Volume of the sphere of radius r centred at the origin inside {x >= a, y >= b, z >= c}.
// Any argument may be infinite; an argument <= -r does not cut the sphere.
double sphere_orthant_volume(double r, double a, double b, double c);

// Volume of the sphere (centre, r) inside the box [lo, hi]; 0..6 of its faces may cut the sphere.
double sphere_box_volume(const Vec3& centre, double r, const Vec3& lo, const Vec3& hi);

// Calls share(cell, volume) for each cell of the grid that the sphere overlaps, with the exact
// volume of the sphere inside that cell. Periodic x: the part beyond an x face goes to the cells
// on the other side. Non-periodic faces: the part outside the grid is not passed to anyone.
// The shares sum to the sphere's volume inside the grid to round-off; a share can be a
// round-off-sized negative number for a sphere that barely touches a cell.
template <class Share>
void for_each_cell_share(const CellGrid& grid, const Vec3& centre, double r, Share&& share);

// Each particle's volume in each cell it overlaps, as compressed rows: particle p's shares are
// entries [offset[p], offset[p + 1]).
struct ParticleCellShares {
  std::vector<std::size_t> offset;  // particles + 1
  std::vector<std::size_t> cell;
  std::vector<double> volume;

  double volume_in_grid(std::size_t p) const {
    double v = 0.0;
    for (std::size_t e = offset[p]; e < offset[p + 1]; ++e) v += volume[e];
    return v;
  }
};

// Solid volume per cell of all particles (cell_solid is resized to grid.cell_count()) and the
// shares of every particle. The particles are shared out among `threads` OpenMP threads; the
// result is the same bits for any number of threads (the cell sums run in particle order).
void accumulate_solid_volume(const CellGrid& grid, const ParticleArrays& particles, std::vector<double>& cell_solid,
                             ParticleCellShares& shares, int threads = 1);

namespace detail {

// Volume of the sphere of radius r centred at the origin inside {x >= a, y >= b, z >= c} for
// 0 <= a, b, c (a corner of the sphere; 0 where nothing cuts, times the mirror factor).
double sphere_corner_volume(double r, double a, double b, double c);

// Per axis: the first cell the sphere touches and the offsets (relative to the centre) of the
// planes bounding the touched cells; the outer offsets are infinite where no plane cuts.
struct AxisCuts {
  int first = 0;
  int count = 0;               // cells touched along this axis
  std::vector<double> offset;  // count + 1 plane offsets
};

inline int floor_to_int(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}

// The cells the sphere spans along one axis, clamped to the grid unless the axis is periodic.
// Returns false if the sphere lies outside the grid along this axis.
inline bool axis_span(const CellGrid& grid, int axis, double centre, double r, int& first, int& last) {
  const double lo = grid.lo[axis];
  first = floor_to_int((centre - r - lo) * grid.inv_h);
  last = floor_to_int((centre + r - lo) * grid.inv_h);
  if (grid.is_periodic(axis)) return true;
  first = std::max(first, 0);
  last = std::min(last, grid.n[axis] - 1);
  return first <= last;
}

inline void axis_cuts(const CellGrid& grid, int axis, double centre, double r, int first, int last, AxisCuts& cuts) {
  cuts.first = first;
  cuts.count = last - first + 1;
  cuts.offset.resize(static_cast<std::size_t>(cuts.count) + 1);
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int m = 0; m <= cuts.count; ++m) cuts.offset[m] = grid.lo[axis] + (first + m) * grid.h - centre;
  if (cuts.offset.front() <= -r) cuts.offset.front() = -inf;
  if (cuts.offset.back() >= r) cuts.offset.back() = inf;
}

// Volume of the sphere (radius r, volume v) above the plane x = t, |t| < r: the cap
// pi/3 (r - |t|)^2 (2 r + |t|) beyond |t|, or the rest of the sphere for t < 0.
inline double cap_above(double r, double t, double v) {
  const double a = std::abs(t);
  const double cap = std::numbers::pi / 3.0 * (r - a) * (r - a) * (2.0 * r + a);
  return t >= 0.0 ? cap : v - cap;
}

inline int wrap_index(int i, int n) {
  if (i >= 0 && i < n) return i;
  const int m = i % n;
  return m < 0 ? m + n : m;
}

// True if the sphere lies inside one cell of the grid with at least margin[d] to spare from its
// faces along each axis d; cell is then that cell's flat index. Most spheres do.
inline bool lies_inside_one_cell(const CellGrid& grid, const Vec3& centre, double r, const Vec3& margin,
                                 std::size_t& cell) {
  int home[3];
  for (int d = 0; d < 3; ++d) {
    const double u = centre[d] - grid.lo[d];
    home[d] = floor_to_int(u * grid.inv_h);
    const double x = u - home[d] * grid.h;
    if (!(x >= r + margin[d] && x <= grid.h - r - margin[d] &&
          (grid.is_periodic(d) || (home[d] >= 0 && home[d] < grid.n[d]))))
      return false;
  }
  cell = grid.index(wrap_index(home[0], grid.n[0]), home[1], home[2]);
  return true;
}

// The half-space {x >= t} of one axis as a combination of the sphere's mirror-symmetric pieces:
// "free" (no cut, leaf 0) and "beyond |t|" (leaf m + 1 for plane m):
// t >= 0: beyond; t < 0: free - beyond; t = -inf: free; t = +inf: empty.
struct AxisTerms {
  int leaf[2];
  double coef[2];
  int size;
};

inline AxisTerms axis_terms(double t, int m) {
  if (std::isinf(t)) return t < 0 ? AxisTerms{{0, 0}, {1.0, 0.0}, 1} : AxisTerms{{0, 0}, {0.0, 0.0}, 0};
  if (t >= 0.0) return AxisTerms{{m + 1, 0}, {1.0, 0.0}, 1};
  return AxisTerms{{0, m + 1}, {1.0, -1.0}, 2};
}

}  // namespace detail

template <class Share>
void for_each_cell_share(const CellGrid& grid, const Vec3& centre, double r, Share&& share) {
  const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto cell = [&](int i, int j, int k) { return grid.index(detail::wrap_index(i, grid.n[0]), j, k); };

  int first[3], last[3];
  for (int d = 0; d < 3; ++d)
    if (!detail::axis_span(grid, d, centre[d], r, first[d], last[d])) return;

  // Fast paths: no plane cuts the sphere, exactly one does (a cap on either side), or two
  // interior planes of different axes do (an edge). Which planes cut is close to a coin toss per
  // axis, so the bookkeeping below selects rather than branches.
  int planes = 0, cut_axis = 0, edges = 0, edge_axis[2] = {0, 0};
  double cut_offset = 0.0, edge_offset[2] = {0.0, 0.0};
  bool keep_above = true;  // for a grid face cutting the sphere: which side is inside the grid
  for (int d = 0; d < 3; ++d) {
    const double below = grid.lo[d] + first[d] * grid.h - centre[d];
    const double above = grid.lo[d] + (last[d] + 1) * grid.h - centre[d];
    const int inner = last[d] - first[d];
    const bool low = below > -r, high = above < r, one_inner = inner == 1;
    planes += inner + low + high;
    const int slot = std::min(edges, 1);
    edge_axis[slot] = one_inner ? d : edge_axis[slot];
    edge_offset[slot] = one_inner ? below + grid.h : edge_offset[slot];
    edges += one_inner;
    const bool cut = one_inner || low || high;
    cut_axis = cut ? d : cut_axis;
    cut_offset = one_inner ? below + grid.h : (low ? below : (high ? above : cut_offset));
    keep_above = one_inner ? keep_above : (low || (!high && keep_above));
  }
  if (planes == 0) {
    share(cell(first[0], first[1], first[2]), volume);
    return;
  }
  if (planes == 1) {
    const double beyond = detail::cap_above(r, cut_offset, volume);  // above the plane
    if (last[cut_axis] == first[cut_axis]) {  // a grid face: the other part is outside the grid
      share(cell(first[0], first[1], first[2]), keep_above ? beyond : volume - beyond);
      return;
    }
    share(cell(first[0], first[1], first[2]), volume - beyond);
    int upper_cell[3] = {first[0], first[1], first[2]};
    upper_cell[cut_axis] = last[cut_axis];
    share(cell(upper_cell[0], upper_cell[1], upper_cell[2]), beyond);
    return;
  }
  if (planes == 2 && edges == 2) {
    // Q = volume above both planes from the corner beyond |s|, |t| and the caps above each plane.
    const double s = edge_offset[0], t = edge_offset[1];
    const double cs = detail::cap_above(r, s, volume), ct = detail::cap_above(r, t, volume);
    const double corner = 2.0 * detail::sphere_corner_volume(r, std::abs(s), std::abs(t), 0.0);
    const double q = s >= 0.0 ? (t >= 0.0 ? corner : cs - corner) : (t >= 0.0 ? ct - corner : cs + ct - volume + corner);
    int c[3] = {first[0], first[1], first[2]};
    share(cell(c[0], c[1], c[2]), volume - cs - ct + q);
    c[edge_axis[0]] = last[edge_axis[0]];
    share(cell(c[0], c[1], c[2]), cs - q);
    c[edge_axis[0]] = first[edge_axis[0]];
    c[edge_axis[1]] = last[edge_axis[1]];
    share(cell(c[0], c[1], c[2]), ct - q);
    c[edge_axis[0]] = last[edge_axis[0]];
    share(cell(c[0], c[1], c[2]), q);
    return;
  }

  thread_local detail::AxisCuts cuts[3];
  for (int d = 0; d < 3; ++d) detail::axis_cuts(grid, d, centre[d], r, first[d], last[d], cuts[d]);

  // Leaves: sphere_corner_volume at |offset| (or free) per axis, each evaluated once. With two
  // or three axes free a leaf is a cap beyond one plane or the whole sphere: closed forms.
  thread_local std::vector<double> leaves;
  thread_local std::vector<double> upper;
  const int lx = cuts[0].count + 2, ly = cuts[1].count + 2, lz = cuts[2].count + 2;
  leaves.assign(static_cast<std::size_t>(lx) * ly * lz, std::numeric_limits<double>::quiet_NaN());
  auto leaf = [&](int i, int j, int k) {
    double& v = leaves[i + lx * (j + ly * k)];
    if (std::isnan(v)) {
      const double a = i == 0 ? 0.0 : std::abs(cuts[0].offset[i - 1]);
      const double b = j == 0 ? 0.0 : std::abs(cuts[1].offset[j - 1]);
      const double c = k == 0 ? 0.0 : std::abs(cuts[2].offset[k - 1]);
      const int free_axes = (i == 0) + (j == 0) + (k == 0);
      if (free_axes == 3) {
        v = volume;
      } else if (free_axes == 2) {
        const double t = a + b + c;  // the one cutting offset
        v = t >= r ? 0.0 : detail::cap_above(r, t, volume);
      } else {
        const double mirror = (i == 0 ? 2.0 : 1.0) * (j == 0 ? 2.0 : 1.0) * (k == 0 ? 2.0 : 1.0);
        v = mirror * detail::sphere_corner_volume(r, a, b, c);
      }
    }
    return v;
  };

  // Upper-orthant volume at every triple of planes, then each cell by inclusion-exclusion of
  // its 8 corners.
  const int px = cuts[0].count + 1, py = cuts[1].count + 1, pz = cuts[2].count + 1;
  upper.resize(static_cast<std::size_t>(px) * py * pz);
  for (int k = 0; k < pz; ++k) {
    const detail::AxisTerms tz = detail::axis_terms(cuts[2].offset[k], k);
    for (int j = 0; j < py; ++j) {
      const detail::AxisTerms ty = detail::axis_terms(cuts[1].offset[j], j);
      for (int i = 0; i < px; ++i) {
        const detail::AxisTerms tx = detail::axis_terms(cuts[0].offset[i], i);
        double w = 0.0;
        for (int c = 0; c < tz.size; ++c)
          for (int b = 0; b < ty.size; ++b)
            for (int a = 0; a < tx.size; ++a)
              w += tx.coef[a] * ty.coef[b] * tz.coef[c] * leaf(tx.leaf[a], ty.leaf[b], tz.leaf[c]);
        upper[i + px * (j + py * k)] = w;
      }
    }
  }
  auto U = [&](int i, int j, int k) { return upper[i + px * (j + py * k)]; };
  for (int k = 0; k < cuts[2].count; ++k)
    for (int j = 0; j < cuts[1].count; ++j)
      for (int i = 0; i < cuts[0].count; ++i) {
        const double v = U(i, j, k) - U(i + 1, j, k) - U(i, j + 1, k) + U(i + 1, j + 1, k) - U(i, j, k + 1) +
                         U(i + 1, j, k + 1) + U(i, j + 1, k + 1) - U(i + 1, j + 1, k + 1);
        share(cell(cuts[0].first + i, cuts[1].first + j, cuts[2].first + k), v);
      }
}

}  // namespace liqdem
