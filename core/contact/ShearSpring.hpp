#pragma once
#include <cmath>

#include "core/geometry/Vec3.hpp"

namespace liqdem {

// Cundall's incremental tangential spring with dashpot and Coulomb slip, shared by pair and wall
// contacts. `spring` is the stored shear displacement of the partner relative to the particle;
// it is rotated into the plane normal to `axis` (keeping its length), advanced by vt * dt, and
// the force ks * spring + cs * vt is capped at |F| <= mu Fn, the spring then being reset to carry
// exactly the capped force. Returns that force, which acts on the particle along vt. The axis
// need not be a unit vector (inv_axis2 = 1 / |axis|^2), so a pair's rotation need not wait for
// the square root of its distance.
inline Vec3 shear_spring_force(Vec3& spring, const Vec3& axis, double inv_axis2, const Vec3& vt,
                               double dt, double ks, double cs, double max_force) {
  Vec3 us = spring;
  const double len2 = us.squaredNorm();
  if (len2 > 0) {
    us -= (us.dot(axis) * inv_axis2) * axis;
    const double proj2 = us.squaredNorm();
    if (proj2 > 0) us *= std::sqrt(len2 / proj2);
  }
  us += dt * vt;
  Vec3 ft = ks * us + cs * vt;
  const double ft2 = ft.squaredNorm();
  if (ft2 > max_force * max_force) {
    ft *= max_force / std::sqrt(ft2);
    us = ks > 0 ? Vec3((ft - cs * vt) / ks) : Vec3::Zero();
  }
  spring = us;
  return ft;
}

}  // namespace liqdem
