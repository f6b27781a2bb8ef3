#pragma once
#include <cmath>

#include "core/contact/ShearSpring.hpp"
#include "core/geometry/Vec3.hpp"

namespace liqdem {

// What every contact shares in the tangential direction.
struct TangentialLaw {
  double shear_ratio;       // ks / kn
  double sqrt_shear_ratio;  // cs / cn: the shear dashpot has the normal one's damping ratio
  double friction;          // Coulomb coefficient
};

// A sphere's side of a contact: radius and the (predicted) velocities its dashpots see.
struct ContactSide {
  double radius;
  const Vec3& velocity;
  const Vec3& angular_velocity;
};

// Force and lever of one contact: the force acts on the particle, and its torque is radius x
// lever (the partner sphere gets -force and its own radius x lever).
struct ContactForce {
  Vec3 force;
  Vec3 lever;  // n x ft
};

// The part pairs and walls share: normal force fn = kn overlap - cn vn from the relative velocity
// vrel along the unit normal nrm (vn > 0 separating), and the shear spring's force from the
// tangential part of vrel (axis, inv_axis2: the spring's rotation axis and 1 / |axis|^2).
// Returns false, forgetting the shear spring, when the dashpot would pull (no tension).
inline bool spring_dashpot(const Vec3& vrel, const Vec3& nrm, double overlap, const Vec3& axis,
                           double inv_axis2, double kn, double cn, const TangentialLaw& law,
                           double shear_dt, Vec3& shear, double& fn, Vec3& ft) {
  const double vn = vrel.dot(nrm);
  fn = kn * overlap - cn * vn;
  if (fn <= 0) {
    shear.setZero();
    return false;
  }
  const Vec3 vt = vrel - vn * nrm;
  ft = shear_spring_force(shear, axis, inv_axis2, vt, shear_dt, law.shear_ratio * kn,
                          law.sqrt_shear_ratio * cn, law.friction * fn);
  return true;
}

// Cundall's linear spring-dashpot with Coulomb slip and no tension between spheres i and j:
// Fn = kn overlap - cn vn >= 0, Ft = ks us + cs vt capped at mu Fn. d = x_j - x_i with
// d2 = |d|^2 <= (ri + rj)^2. Returns false, forgetting the shear spring, when the dashpot would
// pull (no tension).
inline bool pair_contact_force(const Vec3& d, double d2, const ContactSide& i, const ContactSide& j,
                               double kn, double cn, const TangentialLaw& law, double shear_dt,
                               Vec3& shear, ContactForce& out) {
  // One division and one square root, issued together: 1 / |d| = |d| / d2.
  const double inv_d2 = 1.0 / d2;
  const double dist = std::sqrt(d2);
  const Vec3 nrm = d * (dist * inv_d2);  // from i to j
  const double overlap = i.radius + j.radius - dist;
  const Vec3 vrel = j.velocity - i.velocity -
                    (i.radius * i.angular_velocity + j.radius * j.angular_velocity).cross(nrm);
  double fn;
  Vec3 ft;  // on i, along the motion of j relative to i
  if (!spring_dashpot(vrel, nrm, overlap, d, inv_d2, kn, cn, law, shear_dt, shear, fn, ft)) return false;
  out.force = ft - fn * nrm;
  out.lever = nrm.cross(ft);
  return true;
}

// The same law against a plane wall with unit normal `nrm` into the granular region, moving at
// wall_velocity; overlap >= 0. The wall is an identical mirror particle of infinite mass, so the
// caller passes kn = s_i / 2 and cn from m_eff = m_i. The lever is (-nrm) x ft.
inline bool wall_contact_force(double overlap, const Vec3& nrm, const ContactSide& i,
                               const Vec3& wall_velocity, double kn, double cn,
                               const TangentialLaw& law, double shear_dt, Vec3& shear,
                               ContactForce& out) {
  const Vec3 vrel = i.velocity - i.radius * i.angular_velocity.cross(nrm) - wall_velocity;
  double fn;
  Vec3 spring;
  if (!spring_dashpot(vrel, nrm, overlap, nrm, 1.0, kn, cn, law, shear_dt, shear, fn, spring)) return false;
  // The spring holds the particle's displacement relative to the wall, so the force is reversed.
  const Vec3 ft = -spring;
  out.force = fn * nrm + ft;
  out.lever = (-nrm).cross(ft);
  return true;
}

}  // namespace liqdem
