#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry/Vec3.hpp"

namespace liqdem {

// Particles moved as one rigid body without rotation (the paper's base plate, type 1, and
// loading plate, type 2). Each velocity component is either prescribed as a function of time or
// free, in which case Newton's law acts on the group as a whole: M a = sum of member forces +
// external_force.
struct RigidGroup {
  using VelocityHistory = std::function<double(double time)>;

  std::string name;
  std::vector<std::uint32_t> members;
  std::array<VelocityHistory, 3> prescribed_velocity;  // empty: that component is free
  Vec3 external_force = Vec3::Zero();                  // e.g. the vertical load on the plate
  Vec3 velocity = Vec3::Zero();
  double mass = 0;                                     // set by the simulation
  Vec3 member_force = Vec3::Zero();  // sum of contact and body forces on members, last step

  // A group that does not move at all.
  static RigidGroup fixed(std::string name, std::vector<std::uint32_t> members);
  bool is_prescribed(int axis) const { return static_cast<bool>(prescribed_velocity[axis]); }
};

}  // namespace liqdem
