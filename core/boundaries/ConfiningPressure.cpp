#include "core/boundaries/ConfiningPressure.hpp"

#include <numbers>
#include <stdexcept>

namespace liqdem {

ConfiningPressure::ConfiningPressure(double pressure) { set_pressure(pressure); }

void ConfiningPressure::set_pressure(double pressure) {
  if (!(pressure >= 0)) throw std::invalid_argument("confining_pressure must be >= 0 Pa");
  pressure_ = pressure;
}

void ConfiningPressure::add_forces(StepContext& ctx) {
  ParticleArrays& p = ctx.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double side = p.type[i] == ParticleType::SideNegY ? 1.0
                        : p.type[i] == ParticleType::SidePosY ? -1.0
                                                              : 0.0;
    if (side != 0.0) p.force[i].y() += side * pressure_ * std::numbers::pi * p.radius[i] * p.radius[i];
  }
}

}  // namespace liqdem
