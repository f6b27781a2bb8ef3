#include "core/water/MembraneSurface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace liqdem {

MembraneSurface::MembraneSurface(const CellGrid& grid, int top_plane, double median_radius, double largest_diameter)
    : grid_(grid) {
  if (top_plane < 1 || top_plane > grid.n[2])
    throw std::invalid_argument("membrane: top plane " + std::to_string(top_plane) + " is not in the grid's 1.." +
                                std::to_string(grid.n[2]));
  if (!(median_radius > 0) || !(largest_diameter >= median_radius))
    throw std::invalid_argument("membrane: grain sizes must be > 0 m, got median radius " + std::to_string(median_radius) +
                                " and largest diameter " + std::to_string(largest_diameter));
  per_cell_ = static_cast<int>(std::ceil(grid.h / median_radius - 1e-9));
  a_ = grid.h / per_cell_;
  nx_ = grid.n[0] * per_cell_;
  nz_ = top_plane * per_cell_;
  bridge_ = reach_ = largest_diameter;
  for (int s = 0; s < 2; ++s) {
    height_[s].assign(static_cast<std::size_t>(nx_) * nz_, 0.0);
    winner_[s].assign(height_[s].size(), -1);
  }
  outside_.assign(grid.cell_count(), 0.0);
}

double MembraneSurface::outside_total() const { return std::accumulate(outside_.begin(), outside_.end(), 0.0); }

double MembraneSurface::max_area_per_grain() const {
  const double r = reach_ + a_ * std::numbers::sqrt2 / 2;
  return std::numbers::pi * r * r;
}

void MembraneSurface::drape(const ParticleArrays& particles) {
  rests_.clear();
  std::fill(outside_.begin(), outside_.end(), 0.0);
  for (int s = 0; s < 2; ++s) drape_side(particles, s);
}

namespace {

// floor(x) as an int for |x| < 2^31, without the library call.
int floor_to_int(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}

// std::round(x) for |x| < 2^31, without the library call: x - trunc(x) is exact.
double round_half_away(double x) {
  const double t = static_cast<double>(static_cast<int>(x)), f = x - t;
  return std::copysign(std::abs(t + (f >= 0.5) - (f <= -0.5)), x);
}

}  // namespace

double MembraneSurface::outer_depth(const ParticleArrays& p, std::size_t i, int side) const {
  const double in = side == 0 ? 1.0 : -1.0;
  const double boundary = side == 0 ? grid_.lo.y() : grid_.lo.y() + grid_.n[1] * grid_.h;
  return in * (p.position[i].y() - boundary) - p.radius[i];
}

std::array<double, 2> MembraneSurface::tile_coordinates(const ParticleArrays& p, std::size_t i) const {
  return {(p.position[i].x() - grid_.lo.x()) / a_ - 0.5, (p.position[i].z() - grid_.lo.z()) / a_ - 0.5};
}

// The tiles are the integer points of the disc d^2 = ((jx - gx)^2 + (k - gz)^2) a^2 <= reach^2.
// Each row's range comes from the disc's half-chord, widened beyond what the round-off of d^2
// and of the half-chord can move a tile's edge, so that the d^2 test alone decides which tiles
// are visited, as it did over the whole square around the grain. That round-off is about 1e-8
// of a tile per tile of reach at the disc's top and bottom (the chord is the square root of a
// difference of squares), so the widening is 1e-6 of a tile per tile of reach, at least 1e-6.
template <class Visit>
void MembraneSurface::for_tiles_near(double gx, double gz, Visit&& visit) const {
  const double margin = 1e-6 * std::max(1.0, reach_ / a_);
  const bool periodic = grid_.is_periodic(0);
  const double r2 = reach_ * reach_, reach_tiles = reach_ / a_ + margin;
  const int k_lo = std::max(floor_to_int(gz - reach_tiles) + 1, 0);
  const int k_hi = std::min(floor_to_int(gz + reach_tiles), nz_ - 1);
  for (int k = k_lo; k <= k_hi; ++k) {
    const double dz = (k - gz) * a_;
    const double half_chord = std::sqrt(std::max(r2 - dz * dz, 0.0)) / a_ + margin;
    int j_lo = floor_to_int(gx - half_chord) + 1, j_hi = floor_to_int(gx + half_chord);
    if (!periodic) j_lo = std::max(j_lo, 0), j_hi = std::min(j_hi, nx_ - 1);
    // Tile jx mod nx of row k, in runs of jx that do not wrap round the periodic side.
    for (int jx = j_lo; jx <= j_hi;) {
      const int tx = periodic ? ((jx % nx_) + nx_) % nx_ : jx;
      const int run_end = std::min(j_hi, jx + nx_ - 1 - tx);
      const long first = static_cast<long>(k) * nx_ + tx - jx;  // the tile of jx is first + jx
      for (; jx <= run_end; ++jx) {
        const double dx = (jx - gx) * a_;
        const double d2 = dx * dx + dz * dz;
        if (d2 <= r2) visit(static_cast<std::size_t>(first + jx), d2);
      }
    }
  }
}

double MembraneSurface::bound_near(double gx, double gz) const {
  // The disc's tiles lie within reach_tiles + 1 of (gx, gz) whatever the round-off.
  const double reach_tiles = reach_ / a_ + 1;
  const int columns = grid_.n[0];
  const int k_lo = std::max(floor_to_int(gz - reach_tiles), 0), k_hi = std::min(floor_to_int(gz + reach_tiles), nz_ - 1);
  int j_lo = floor_to_int(gx - reach_tiles), j_hi = floor_to_int(gx + reach_tiles);
  if (!grid_.is_periodic(0)) j_lo = std::max(j_lo, 0), j_hi = std::min(j_hi, nx_ - 1);
  if (k_lo > k_hi || j_lo > j_hi) return -std::numeric_limits<double>::infinity();  // no tile within reach
  // Column indices from tile indices, j_lo possibly negative on a periodic side: shifted by whole periods first.
  const int shift = nx_ * (1 + std::max(0, -j_lo) / nx_);
  double bound = -std::numeric_limits<double>::infinity();
  for (int ck = k_lo / per_cell_; ck <= k_hi / per_cell_; ++ck)
    for (int c = (j_lo + shift) / per_cell_; c <= (j_hi + shift) / per_cell_; ++c)
      bound = std::max(bound, bound_[static_cast<std::size_t>(ck) * columns + c % columns]);
  return bound;
}

double MembraneSurface::mean_depth(int side) const {
  const std::vector<double>& depth = height_[side];
  return std::accumulate(depth.begin(), depth.end(), 0.0) / static_cast<double>(depth.size());
}

std::vector<double> MembraneSurface::grain_surface(const ParticleArrays& p) const {
  const std::size_t tiles = height_[0].size();
  std::vector<double> first(2 * tiles, std::numeric_limits<double>::infinity());
  for (int s = 0; s < 2; ++s)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double e = outer_depth(p, i, s), r2 = p.radius[i] * p.radius[i];
      const auto [gx, gz] = tile_coordinates(p, i);
      for_tiles_near(gx, gz, [&](std::size_t t, double d2) {
        double& D = first[s * tiles + t];
        if (d2 < r2) D = std::min(D, e + p.radius[i] - std::sqrt(r2 - d2));
      });
    }
  return first;
}

// height_ holds the surface's depth in from the side's boundary, D_t = min_i [e_i + d^2 / (2 R)],
// e_i the depth of grain i's outer extent; the same form on both sides. Each tile takes the
// smallest (D, grain index) over the grains within reach, which no order of offers changes. The
// last drape's winners offer first; a grain whose e_i then exceeds the largest best in every cell
// column its reach touches cannot win anywhere (its D >= e_i), so the grains inside the specimen
// are passed over without visiting their tiles.
void MembraneSurface::drape_side(const ParticleArrays& p, int side) {
  const double in = side == 0 ? 1.0 : -1.0;
  const double length_x = grid_.n[0] * grid_.h;
  const bool periodic = grid_.is_periodic(0);
  std::vector<double>& depth = height_[side];
  std::vector<long>& winner = winner_[side];
  // A drape runs every water step: its scratch is kept, not allocated each time.
  std::vector<double>& best = best_;
  best.assign(depth.size(), std::numeric_limits<double>::infinity());
  offered_.assign(p.size(), 0);
  last_winners_.clear();
  for (const long w : winner)
    if (w >= 0 && static_cast<std::size_t>(w) < p.size() && !offered_[static_cast<std::size_t>(w)]) {
      offered_[static_cast<std::size_t>(w)] = 1;
      last_winners_.push_back(static_cast<std::size_t>(w));
    }
  std::fill(winner.begin(), winner.end(), -1);
  const double inv_2r = 0.5 / bridge_;
  const auto offer = [&](std::size_t i, double e, double gx, double gz) {
    const long grain = static_cast<long>(i);
    for_tiles_near(gx, gz, [&](std::size_t t, double d2) {
      const double v = e + d2 * inv_2r;
      if (v < best[t] || (v == best[t] && grain < winner[t])) {
        best[t] = v;
        winner[t] = grain;
      }
    });
  };
  for (const std::size_t i : last_winners_) {
    const auto [gx, gz] = tile_coordinates(p, i);
    offer(i, outer_depth(p, i, side), gx, gz);
  }
  const int columns = grid_.n[0];
  bound_.assign(static_cast<std::size_t>(columns) * (nz_ / per_cell_), -std::numeric_limits<double>::infinity());
  double deepest = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < nz_; ++k)
    for (int ci = 0; ci < columns; ++ci) {
      double& b = bound_[static_cast<std::size_t>(k / per_cell_) * columns + ci];
      for (int tx = ci * per_cell_; tx < (ci + 1) * per_cell_; ++tx) b = std::max(b, best[static_cast<std::size_t>(k) * nx_ + tx]);
      deepest = std::max(deepest, b);
    }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (offered_[i]) continue;
    const double e = outer_depth(p, i, side);
    if (e > deepest) continue;  // deeper than every tile's best: the cheap test first
    const auto [gx, gz] = tile_coordinates(p, i);
    if (e > bound_near(gx, gz)) continue;
    offer(i, e, gx, gz);
  }
  const int ny = grid_.n[1];
  const double tile_area = a_ * a_;
  for (int k = 0; k < nz_; ++k) {
    const int ck = k / per_cell_;
    const double z_tile = grid_.lo.z() + (k + 0.5) * a_;
    for (int ci = 0; ci < columns; ++ci)
      for (int tx = ci * per_cell_; tx < (ci + 1) * per_cell_; ++tx) {
        const std::size_t t = static_cast<std::size_t>(k) * nx_ + tx;
        if (winner[t] >= 0) depth[t] = best[t];
        const double D = depth[t];
        // Layer 0 takes the depth down to h, negative where a grain presses past the boundary
        // (into the stop), so that the volume stays linear in the grains' positions there too.
        for (int j = 0; j < ny; ++j) {
          const double piece = j == 0 ? std::min(D, grid_.h) : std::clamp(D - j * grid_.h, 0.0, grid_.h);
          if (piece == 0.0) break;
          outside_[grid_.index(ci, side == 0 ? j : ny - 1 - j, ck)] += tile_area * piece;
        }
        if (winner[t] < 0) continue;
        const std::size_t g = static_cast<std::size_t>(winner[t]);
        const int layer = std::clamp(floor_to_int(D / grid_.h), 0, ny - 1);
        double dx = grid_.lo.x() + (tx + 0.5) * a_ - p.position[g].x();
        if (periodic) dx -= length_x * round_half_away(dx / length_x);
        rests_.push_back({t, g, grid_.index(ci, side == 0 ? layer : ny - 1 - layer, ck), in, dx, z_tile - p.position[g].z()});
      }
  }
}

}  // namespace liqdem
