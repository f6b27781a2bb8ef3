#include "core/boundaries/ConfiningPressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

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
  for (std::size_t i = 0; i < p.size(); ++i) {
    ParticleType& t = p.type[i];
    if (t == ParticleType::Base || t == ParticleType::LoadingPlate) continue;
    t = ParticleType::Free;
    const std::size_t c = column_of(p.position[i]);
    const double y = p.position[i].y();
    if (lowest_[c] < 0 || y < p.position[lowest_[c]].y()) lowest_[c] = static_cast<int>(i);
    if (highest_[c] < 0 || y > p.position[highest_[c]].y()) highest_[c] = static_cast<int>(i);
  }
  const double mid = 0.5 * (d.lo.y() + d.hi.y());
  for (std::size_t c = 0; c < lowest_.size(); ++c) {
    if (lowest_[c] < 0) continue;
    // A lone grain in its column is pushed back towards the middle from the side it is on.
    if (lowest_[c] == highest_[c]) {
      p.type[lowest_[c]] = p.position[lowest_[c]].y() < mid ? ParticleType::SideNegY : ParticleType::SidePosY;
      continue;
    }
    p.type[lowest_[c]] = ParticleType::SideNegY;
    p.type[highest_[c]] = ParticleType::SidePosY;
  }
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
