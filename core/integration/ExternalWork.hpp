#pragma once
// Work done on the grains by what lies outside them, W = sum over steps of (F_n + F_{n+1}) / 2 . dx,
// the trapezoid rule velocity Verlet itself applies to every force. Outside the grains: step
// models (pore water, confining pressure), moving walls, loads on rigid groups and the constraint
// forces that hold prescribed group velocities. Gravity and the contacts are inside: their
// energy is in Simulation::energy().
#include <vector>

#include "core/boundaries/PlaneWall.hpp"
#include "core/boundaries/RigidGroup.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

class ExternalWorkMeter {
 public:
  // Step start: group velocities and member forces, wall forces (state n).
  void begin_step(const std::vector<RigidGroup>& groups, const std::vector<PlaneWall>& walls);
  // After the drift: the groups' half-step velocities, which move their members this step.
  void mark_half_step(const std::vector<RigidGroup>& groups);
  // Around the step models: forces before them, then the work of what they added (velocities
  // are still the half-step ones).
  void save_forces(const ParticleArrays& p);
  void add_model_work(const ParticleArrays& p, double dt);
  // A step on which the models added nothing: only the previous step's model forces do work.
  void add_idle_model_work(const ParticleArrays& p, double dt);
  // Step end (state n + 1): walls and groups.
  void end_step(const std::vector<RigidGroup>& groups, const std::vector<PlaneWall>& walls, double dt);

  double total() const { return total_; }          // J, signed
  double magnitude() const { return magnitude_; }  // J, sum of |work| per step and source

 private:
  void add(double w) {
    total_ += w;
    magnitude_ += w < 0 ? -w : w;
  }

  double total_ = 0, magnitude_ = 0;
  std::vector<Vec3> group_v0_, group_force0_, group_half_, wall_force0_;
  std::vector<Vec3> saved_force_, saved_torque_, model_force_, model_torque_;
  bool model_forces_zero_ = true;  // model_force_ and model_torque_ hold only zeros
};

}  // namespace liqdem
