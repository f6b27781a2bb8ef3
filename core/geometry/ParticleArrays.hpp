#pragma once
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/geometry/Vec3.hpp"

namespace liqdem {

// The paper's element types (Fig. 4). Free is every element the torsion stage does not single out.
enum class ParticleType : std::uint8_t {
  Free = 0,
  Base = 1,         // touches the base wall; held fixed during shear
  LoadingPlate = 2, // above the plate level; carries the vertical stress and the shear history
  SideNegY = 3,     // outermost on the y = lo side; loaded by Fc = Pc * pi * r^2
  SidePosY = 4,     // outermost on the y = hi side
};

// The y component of a side element's inward normal: +1 on the y = lo side, -1 on the y = hi
// side, 0 for any other element.
inline double side_inward_y(ParticleType t) {
  return t == ParticleType::SideNegY ? 1.0 : t == ParticleType::SidePosY ? -1.0 : 0.0;
}

// Spheres as structure-of-arrays: one array per attribute, index = particle.
// Masses and inertias are derived from radius and density and cached because the step loop
// divides by them every step.
struct ParticleArrays {
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  std::vector<Vec3> force;
  std::vector<Vec3> torque;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;     // 0 for a particle whose motion is prescribed
  std::vector<double> inv_inertia;  // 0 likewise
  std::vector<ParticleType> type;
  std::vector<std::int32_t> group;  // rigid group index, -1 when the particle moves freely
  // Index the particle was added at: the simulation may reorder the arrays in space
  // (core/integration/SpatialOrder.hpp), and results and restarts name particles by it.
  // A new field must be added to apply_order there too (a static_assert below counts them).
  std::vector<std::uint32_t> id;

  std::size_t size() const { return radius.size(); }

  void add(const Vec3& x, double r, double density, const Vec3& v = Vec3::Zero()) {
    const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back(Vec3::Zero());
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * r * r));  // solid sphere: I = 2/5 m r^2
    type.push_back(ParticleType::Free);
    group.push_back(-1);
    id.push_back(static_cast<std::uint32_t>(id.size()));
  }

  double volume(std::size_t i) const {
    const double r = radius[i];
    return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
};
static_assert(sizeof(ParticleArrays) == 12 * sizeof(std::vector<double>),
              "a new per-particle array must be reordered in core/integration/SpatialOrder.cpp");

}  // namespace liqdem
