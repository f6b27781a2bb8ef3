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
  draped_ = true;
}

template <class Visit>
void MembraneSurface::for_tiles_in_reach(const ParticleArrays& p, int side, double skip, Visit&& visit) const {
  const double in = side == 0 ? 1.0 : -1.0;
  const double boundary = side == 0 ? grid_.lo.y() : grid_.lo.y() + grid_.n[1] * grid_.h;
  const bool periodic = grid_.is_periodic(0);
  const int span = static_cast<int>(std::ceil(reach_ / a_)) + 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] == ParticleType::Base || p.type[i] == ParticleType::LoadingPlate) continue;
    const double e = in * (p.position[i].y() - boundary) - p.radius[i];
    if (e > skip) continue;
    const double gx = (p.position[i].x() - grid_.lo.x()) / a_ - 0.5, gz = (p.position[i].z() - grid_.lo.z()) / a_ - 0.5;
    const int cx = static_cast<int>(std::lround(gx)), cz = static_cast<int>(std::lround(gz));
    for (int k = std::max(cz - span, 0); k <= std::min(cz + span, nz_ - 1); ++k) {
      const double dz = (k - gz) * a_;
      for (int jx = cx - span; jx <= cx + span; ++jx) {
        int tx = jx;
        if (periodic) tx = ((jx % nx_) + nx_) % nx_;
        else if (jx < 0 || jx >= nx_) continue;
        const double dx = (jx - gx) * a_;
        const double d2 = dx * dx + dz * dz;
        if (d2 > reach_ * reach_) continue;
        visit(static_cast<std::size_t>(k) * nx_ + tx, d2, e, i);
      }
    }
  }
}

double MembraneSurface::mean_depth(int side) const {
  const std::vector<double>& depth = height_[side];
  return std::accumulate(depth.begin(), depth.end(), 0.0) / static_cast<double>(depth.size());
}

std::vector<double> MembraneSurface::grain_surface(const ParticleArrays& p) const {
  const std::size_t tiles = height_[0].size();
  std::vector<double> first(2 * tiles, std::numeric_limits<double>::infinity());
  for (int s = 0; s < 2; ++s)
    for_tiles_in_reach(p, s, std::numeric_limits<double>::infinity(),
                       [&](std::size_t t, double d2, double e, std::size_t i) {
                         const double r2 = p.radius[i] * p.radius[i];
                         double& D = first[s * tiles + t];
                         if (d2 < r2) D = std::min(D, e + p.radius[i] - std::sqrt(r2 - d2));
                       });
  return first;
}

// height_ holds the surface's depth in from the side's boundary, D_t = min_i [e_i + d^2 / (2 R)],
// e_i the depth of grain i's outer extent; the same form on both sides.
void MembraneSurface::drape_side(const ParticleArrays& p, int side) {
  const double in = side == 0 ? 1.0 : -1.0;
  const double length_x = grid_.n[0] * grid_.h;
  const bool periodic = grid_.is_periodic(0);
  std::vector<double>& depth = height_[side];
  std::vector<long>& winner = winner_[side];
  // A drape runs every water step: its scratch is kept, not allocated each time.
  std::vector<double>& best = best_;
  best.assign(depth.size(), std::numeric_limits<double>::infinity());
  std::fill(winner.begin(), winner.end(), -1);
  // A grain deeper than the surface's deepest tile of the last drape plus a reach cannot win:
  // no surface moves a grain's diameter in one step.
  const double skip = draped_ ? deepest_[side] + reach_ : std::numeric_limits<double>::infinity();
  const double inv_2r = 0.5 / bridge_;
  for_tiles_in_reach(p, side, skip, [&](std::size_t t, double d2, double e, std::size_t i) {
    const double v = e + d2 * inv_2r;
    if (v < best[t]) {
      best[t] = v;
      winner[t] = static_cast<long>(i);
    }
  });
  deepest_[side] = -std::numeric_limits<double>::infinity();
  const int ny = grid_.n[1];
  for (int k = 0; k < nz_; ++k)
    for (int tx = 0; tx < nx_; ++tx) {
      const std::size_t t = static_cast<std::size_t>(k) * nx_ + tx;
      if (winner[t] >= 0) depth[t] = best[t];
      const double D = depth[t];
      deepest_[side] = std::max(deepest_[side], D);
      const int ci = tx / per_cell_, ck = k / per_cell_;
      // Layer 0 takes the depth down to h, negative where a grain presses past the boundary
      // (into the stop), so that the volume stays linear in the grains' positions there too.
      for (int j = 0; j < ny; ++j) {
        const double piece = j == 0 ? std::min(D, grid_.h) : std::clamp(D - j * grid_.h, 0.0, grid_.h);
        if (piece == 0.0) break;
        outside_[grid_.index(ci, side == 0 ? j : ny - 1 - j, ck)] += a_ * a_ * piece;
      }
      if (winner[t] < 0) continue;
      const std::size_t g = static_cast<std::size_t>(winner[t]);
      const int layer = std::clamp(static_cast<int>(std::floor(D / grid_.h)), 0, ny - 1);
      double dx = grid_.lo.x() + (tx + 0.5) * a_ - p.position[g].x();
      if (periodic) dx -= length_x * std::round(dx / length_x);
      const double dz = grid_.lo.z() + (k + 0.5) * a_ - p.position[g].z();
      rests_.push_back({t, g, grid_.index(ci, side == 0 ? layer : ny - 1 - layer, ck), in, dx, dz});
    }
}

}  // namespace liqdem
