#include "core/boundaries/ConfiningPressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace liqdem {

ConfiningPressure::ConfiningPressure(double pressure, double column) : column_(column) {
  if (!(column > 0)) throw std::invalid_argument("confining pressure: column size must be > 0 m, got " + std::to_string(column));
  set_pressure(pressure);
}

void ConfiningPressure::set_pressure(double pressure) {
  if (!(pressure >= 0)) throw std::invalid_argument("confining_pressure must be >= 0 Pa");
  pressure_ = pressure;
}

void ConfiningPressure::select_outermost(ParticleArrays& p, const Domain& d) {
  const Vec3 extent = d.size();
  const int nx = std::max(1, static_cast<int>(extent.x() / column_));
  const int nz = std::max(1, static_cast<int>(extent.z() / column_));
  lowest_.assign(static_cast<std::size_t>(nx) * nz, -1);
  highest_.assign(lowest_.size(), -1);
  auto column_of = [&](const Vec3& x) {
    // Grains above the domain's top still belong to its top row of columns.
    const int i = std::clamp(static_cast<int>((x.x() - d.lo.x()) / extent.x() * nx), 0, nx - 1);
    const int k = std::clamp(static_cast<int>((x.z() - d.lo.z()) / extent.z() * nz), 0, nz - 1);
    return static_cast<std::size_t>(k) * nx + i;
  };
  double reach = 0;  // the largest free grain's radius
  for (std::size_t i = 0; i < p.size(); ++i) {
    ParticleType& t = p.type[i];
    if (t == ParticleType::Base || t == ParticleType::LoadingPlate) continue;
    t = ParticleType::Free;
    reach = std::max(reach, p.radius[i]);
    const std::size_t c = column_of(p.position[i]);
    const double y = p.position[i].y();
    if (lowest_[c] < 0 || y < p.position[lowest_[c]].y()) lowest_[c] = static_cast<int>(i);
    if (highest_[c] < 0 || y > p.position[highest_[c]].y()) highest_[c] = static_cast<int>(i);
  }
  // The side's envelope: the median outer extent of the columns' outermost grains. In a column
  // the specimen does not fill (under the plate, or a hole in its surface) the outermost grain
  // lies inside the specimen; pushed, it would be driven through, and in water its patch of
  // membrane would sweep the water out of the cells it crosses. So a grain is a side element only
  // within one largest radius of the envelope, about as far as a real membrane, bridging from
  // grain to grain, reaches into the surface.
  envelope_.clear();
  for (std::size_t c = 0; c < lowest_.size(); ++c)
    if (lowest_[c] >= 0) envelope_.push_back(p.position[lowest_[c]].y() - p.radius[lowest_[c]]);
  if (envelope_.empty()) return;
  // The columns' median outer extent (the envelope) and their mean.
  auto median_and_mean = [this] {
    const double mean = std::accumulate(envelope_.begin(), envelope_.end(), 0.0) / static_cast<double>(envelope_.size());
    const auto mid = envelope_.begin() + static_cast<std::ptrdiff_t>(envelope_.size() / 2);
    std::nth_element(envelope_.begin(), mid, envelope_.end());
    return std::pair{*mid, mean};
  };
  std::tie(envelope_lo_, mean_lo_) = median_and_mean();
  const double lo_side = envelope_lo_;
  envelope_.clear();
  for (std::size_t c = 0; c < highest_.size(); ++c)
    if (highest_[c] >= 0) envelope_.push_back(p.position[highest_[c]].y() + p.radius[highest_[c]]);
  std::tie(envelope_hi_, mean_hi_) = median_and_mean();
  const double hi_side = envelope_hi_;
  for (std::size_t c = 0; c < lowest_.size(); ++c) {
    if (lowest_[c] < 0) continue;
    const std::size_t lo = static_cast<std::size_t>(lowest_[c]), hi = static_cast<std::size_t>(highest_[c]);
    const double lo_gap = p.position[lo].y() - p.radius[lo] - lo_side;  // how far in from the envelope
    const double hi_gap = hi_side - p.position[hi].y() - p.radius[hi];
    // A lone grain in its column belongs to the side it is nearer to.
    if (lo == hi) {
      if (std::min(lo_gap, hi_gap) <= reach) p.type[lo] = lo_gap <= hi_gap ? ParticleType::SideNegY : ParticleType::SidePosY;
      continue;
    }
    if (lo_gap <= reach) p.type[lo] = ParticleType::SideNegY;
    if (hi_gap <= reach) p.type[hi] = ParticleType::SidePosY;
  }
}

double side_loaded_area(const ParticleArrays& p) {
  double area = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (side_inward_y(p.type[i]) != 0.0) area += std::numbers::pi * p.radius[i] * p.radius[i];
  return area;
}

void ConfiningPressure::add_forces(StepContext& ctx) {
  ParticleArrays& p = ctx.particles;
  select_outermost(p, ctx.domain);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double in = side_inward_y(p.type[i]);
    if (in == 0.0) continue;
    p.force[i].y() += in * pressure_ * std::numbers::pi * p.radius[i] * p.radius[i];
  }
}

}  // namespace liqdem
