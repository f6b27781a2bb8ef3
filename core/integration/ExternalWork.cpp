#include "core/integration/ExternalWork.hpp"

namespace liqdem {

void ExternalWorkMeter::begin_step(const std::vector<RigidGroup>& groups, const std::vector<PlaneWall>& walls) {
  group_v0_.resize(groups.size());
  group_force0_.resize(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    group_v0_[g] = groups[g].velocity;
    group_force0_[g] = groups[g].member_force;
  }
  wall_force0_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_force0_[w] = walls[w].force_on_wall;
}

void ExternalWorkMeter::mark_half_step(const std::vector<RigidGroup>& groups) {
  group_half_.resize(groups.size());
  for (std::size_t g = 0; g < groups.size(); ++g) group_half_[g] = groups[g].velocity;
}

void ExternalWorkMeter::save_forces(const ParticleArrays& p) {
  saved_force_ = p.force;
  saved_torque_ = p.torque;
}

void ExternalWorkMeter::add_model_work(const ParticleArrays& p, double dt) {
  const std::size_t n = p.size();
  // The first step's starting forces hold no model forces (the simulation evaluates only gravity
  // and contacts before it), so the previous model forces start at zero.
  if (model_force_.size() != n) {
    model_force_.assign(n, Vec3::Zero());
    model_torque_.assign(n, Vec3::Zero());
  }
  double w = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 f = p.force[i] - saved_force_[i];
    const Vec3 t = p.torque[i] - saved_torque_[i];
    w += 0.5 * dt * ((model_force_[i] + f).dot(p.velocity[i]) + (model_torque_[i] + t).dot(p.angular_velocity[i]));
    model_force_[i] = f;
    model_torque_[i] = t;
  }
  model_forces_zero_ = false;
  add(w);
}

void ExternalWorkMeter::add_idle_model_work(const ParticleArrays& p, double dt) {
  if (model_forces_zero_) return;
  double w = 0;
  for (std::size_t i = 0; i < model_force_.size(); ++i) {
    w += 0.5 * dt * (model_force_[i].dot(p.velocity[i]) + model_torque_[i].dot(p.angular_velocity[i]));
    model_force_[i].setZero();
    model_torque_[i].setZero();
  }
  model_forces_zero_ = true;
  add(w);
}

void ExternalWorkMeter::end_step(const std::vector<RigidGroup>& groups, const std::vector<PlaneWall>& walls,
                                 double dt) {
  if (walls.size() == wall_force0_.size())
    for (std::size_t w = 0; w < walls.size(); ++w)
      if (walls[w].velocity.squaredNorm() > 0)  // the wall pushes the grains with minus the force they exert
        add(-0.5 * (wall_force0_[w] + walls[w].force_on_wall).dot(dt * walls[w].velocity));
  if (groups.size() != group_half_.size() || groups.size() != group_v0_.size()) return;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const RigidGroup& grp = groups[g];
    double w = 0;
    for (int a = 0; a < 3; ++a) {
      const double dx = dt * group_half_[g][a];
      if (grp.is_prescribed(a)) {
        // The constraint supplies whatever the members' forces do not: the group's kinetic
        // energy change less the work of those forces.
        const double v0 = group_v0_[g][a], v1 = grp.velocity[a];
        w += 0.5 * grp.mass * (v1 * v1 - v0 * v0) - 0.5 * (group_force0_[g][a] + grp.member_force[a]) * dx;
      } else {
        w += grp.external_force[a] * dx;  // constant over the step: set between steps
      }
    }
    add(w);
  }
}

}  // namespace liqdem
