#include "core/integration/Simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/contact/ShearSpring.hpp"
#include "core/integration/StableTimeStep.hpp"

namespace liqdem {

Simulation::Simulation(Domain domain, ParticleArrays particles, const ContactParameters& contact,
                       std::vector<PlaneWall> walls, SimulationSettings settings)
    : domain_(domain),
      particles_(std::move(particles)),
      contact_(contact),
      walls_(std::move(walls)),
      settings_(settings),
      neighbours_([&] {
        if (settings.neighbour_skin > 0) return settings.neighbour_skin;
        double sum = 0;
        for (double r : particles_.radius) sum += 2 * r;
        const double mean = particles_.size() ? sum / particles_.size() : 1.0;
        return 0.2 * mean;
      }()) {
  threads_ = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  contact_.prepare(particles_);
  if (!(settings_.time_step_safety > 0 && settings_.time_step_safety <= 1))
    throw std::invalid_argument("time_step_safety must lie in (0, 1]");
}

void Simulation::add_model(std::unique_ptr<StepModel> model) {
  models_.push_back(std::move(model));
  prepared_ = false;
}

std::size_t Simulation::add_group(RigidGroup group) {
  for (std::uint32_t i : group.members) {
    if (i >= particles_.size())
      throw std::invalid_argument("group '" + group.name + "': member index out of range");
    if (particles_.group[i] >= 0)
      throw std::invalid_argument("group '" + group.name + "': particle " + std::to_string(i) +
                                  " already belongs to another group");
    particles_.group[i] = static_cast<std::int32_t>(groups_.size());
  }
  group.mass = 0;
  group.velocity.setZero();
  for (std::uint32_t i : group.members) {
    group.mass += particles_.mass[i];
    group.velocity += particles_.mass[i] * particles_.velocity[i];
  }
  if (group.mass > 0) group.velocity /= group.mass;
  groups_.push_back(std::move(group));
  prepared_ = false;
  return groups_.size() - 1;
}

void Simulation::remove_groups() {
  groups_.clear();
  std::fill(particles_.group.begin(), particles_.group.end(), -1);
  prepared_ = false;
}

void Simulation::remove_walls() {
  walls_.clear();
  prepared_ = false;
}

void Simulation::set_contact_parameters(const ContactParameters& contact) {
  contact_ = ContactLaw(contact);
  contact_.prepare(particles_);
  prepared_ = false;
}

double Simulation::stable_time_step() const {
  double added = 0;
  for (const auto& m : models_) added = std::max(added, m->added_stiffness(particles_));
  return explicit_stable_time_step(particles_, contact_, added);
}

void Simulation::set_time_step(double dt) {
  settings_.time_step = dt;
  prepared_ = false;
  prepare();
}

double Simulation::time_step() {
  if (!prepared_) prepare();
  return dt_;
}

void Simulation::prepare() {
  if (particles_.size() == 0) throw std::invalid_argument("simulation: the scene has no particles");
  const double limit = stable_time_step();
  if (settings_.time_step > 0) {
    if (settings_.time_step > limit) {
      std::ostringstream msg;
      msg << "time_step " << settings_.time_step << " s exceeds the stable limit " << limit
          << " s (from the stiffest contact and lightest particle"
          << (models_.empty() ? "" : ", water included") << ")";
      throw std::invalid_argument(msg.str());
    }
    dt_ = settings_.time_step;
  } else {
    dt_ = settings_.time_step_safety * limit;
  }
  const std::size_t n = particles_.size();
  // Below a few thousand particles a step is too short to repay waking threads.
  loop_threads_ = n >= kParallelParticles ? threads_ : 1;
  for (PlaneWall& w : walls_) w.shear.resize(n, Vec3::Zero());
  velocity_eval_.resize(n);
  angular_eval_.resize(n);
  group_eval_.resize(groups_.size());
  thread_force_.assign(loop_threads_ - 1, std::vector<Vec3>(n));
  thread_torque_.assign(loop_threads_ - 1, std::vector<Vec3>(n));
  rebuild_neighbours();
  if (pending_history_) apply_history();
  prepared_ = true;
  if (!forces_current_) {
    // Velocity Verlet needs the forces of the starting state; the shear springs do not advance.
    for (std::size_t i = 0; i < n; ++i) {
      velocity_eval_[i] = particles_.velocity[i];
      angular_eval_[i] = particles_.angular_velocity[i];
      particles_.force[i] = particles_.mass[i] * settings_.gravity;
      particles_.torque[i].setZero();
    }
    add_contact_forces(0.0);
    sum_group_forces();
    forces_current_ = true;
  }
  if (!energy_origin_set_) {
    initial_energy_ = energy();
    energy_origin_set_ = true;
  }
}

void Simulation::rebuild_neighbours() {
  neighbours_.build(particles_, domain_);
  // Per-pair spring and dashpot constants change only with the pair, so they are computed here
  // rather than in every step's pair loop.
  const std::size_t pairs = neighbours_.pair_count();
  pair_kn_.resize(pairs);
  pair_cn_.resize(pairs);
  const double two_zeta = 2.0 * contact_.damping_ratio();
  for (std::size_t i = 0; i + 1 < neighbours_.first.size(); ++i) {
    for (std::uint32_t k = neighbours_.first[i]; k < neighbours_.first[i + 1]; ++k) {
      const std::uint32_t j = neighbours_.neighbour[k];
      const double kn = contact_.normal_stiffness(i, j);
      const double meff = particles_.mass[i] * particles_.mass[j] / (particles_.mass[i] + particles_.mass[j]);
      pair_kn_[k] = kn;
      pair_cn_[k] = two_zeta * std::sqrt(meff * kn);
    }
  }
  // Split particles into ranges of equal pair counts so threads share the pair work evenly.
  const std::size_t n = particles_.size();
  const auto& first = neighbours_.first;
  thread_begin_.assign(loop_threads_ + 1, n);
  thread_begin_[0] = 0;
  for (int t = 1; t < loop_threads_; ++t) {
    const std::uint32_t target = static_cast<std::uint32_t>(neighbours_.pair_count() * t / loop_threads_);
    thread_begin_[t] = static_cast<std::size_t>(
        std::lower_bound(first.begin(), first.begin() + n, target) - first.begin());
  }
}

namespace {
// A group's velocity after a_dt more of its acceleration; prescribed components take their value
// at `time`.
Vec3 advanced_velocity(const RigidGroup& g, double a_dt, double time) {
  const Vec3 total = g.member_force + g.external_force;
  Vec3 v;
  for (int a = 0; a < 3; ++a)
    v[a] = g.is_prescribed(a) ? g.prescribed_velocity[a](time) : g.velocity[a] + a_dt * total[a] / g.mass;
  return v;
}
}  // namespace

void Simulation::advance_group_velocities(double a_dt, double time) {
  for (RigidGroup& g : groups_) g.velocity = advanced_velocity(g, a_dt, time);
}

void Simulation::kick_drift() {
  const double dt = dt_, h = 0.5 * dt_;
  advance_group_velocities(h, time_ + h);
  for (std::size_t g = 0; g < groups_.size(); ++g) group_eval_[g] = advanced_velocity(groups_[g], h, time_ + dt);
  ParticleArrays& p = particles_;
  const std::vector<Vec3>& x0 = neighbours_.built_positions();
  const Vec3 g = settings_.gravity;
  const std::size_t n = p.size();
  double max_d2 = 0;
#pragma omp parallel for num_threads(loop_threads_) schedule(static) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t grp = p.group[i];
    if (grp < 0) {
      const Vec3 dv = h * p.inv_mass[i] * p.force[i];
      const Vec3 dw = h * p.inv_inertia[i] * p.torque[i];
      p.velocity[i] += dv;
      p.angular_velocity[i] += dw;
      velocity_eval_[i] = p.velocity[i] + dv;
      angular_eval_[i] = p.angular_velocity[i] + dw;
    } else {
      p.velocity[i] = groups_[grp].velocity;
      p.angular_velocity[i].setZero();
      velocity_eval_[i] = group_eval_[grp];
      angular_eval_[i].setZero();
    }
    p.position[i] += dt * p.velocity[i];
    max_d2 = std::max(max_d2, (p.position[i] - x0[i]).squaredNorm());
    p.force[i] = p.mass[i] * g;
    p.torque[i].setZero();
  }
  time_ += dt;
  for (PlaneWall& w : walls_) w.point += dt * w.velocity;
  if (neighbours_.displacement_exceeds_skin(max_d2)) rebuild_neighbours();
}

// Cundall's linear spring-dashpot with Coulomb slip and no tension, for pairs i < j in
// [begin, end). Forces on i go to force/torque; so do the reactions on j.
void Simulation::add_pair_forces_range(std::size_t begin, std::size_t end, Vec3* force,
                                       Vec3* torque, double shear_dt) {
  const ParticleArrays& p = particles_;
  const NeighbourList& nl = neighbours_;
  const double ratio = contact_.shear_ratio();
  const double sqrt_ratio = std::sqrt(ratio);
  const double mu = contact_.parameters().friction;
  const double L = domain_.length_x();
  std::vector<Vec3>& shear = neighbours_.shear;

  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 xi = p.position[i];
    const Vec3 vi = velocity_eval_[i];
    const Vec3 wi = angular_eval_[i];
    const double ri = p.radius[i];
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      Vec3 d = p.position[j] - xi;
      d.x() += nl.image[k] * L;
      const double rj = p.radius[j];
      const double rsum = ri + rj;
      const double d2 = d.squaredNorm();
      // Touching (zero overlap) counts: an approaching pair feels its dashpot from first contact.
      if (d2 > rsum * rsum) {
        shear[k].setZero();
        continue;
      }
      const double dist = std::sqrt(d2);
      const Vec3 nrm = d / dist;  // from i to j
      const double overlap = rsum - dist;
      const double kn = pair_kn_[k];
      const double cn = pair_cn_[k];
      const Vec3 vrel = velocity_eval_[j] - vi - (ri * wi + rj * angular_eval_[j]).cross(nrm);
      const double vn = vrel.dot(nrm);
      const double fn = kn * overlap - cn * vn;
      if (fn <= 0) {  // no tension: the contact carries nothing and forgets its shear spring
        shear[k].setZero();
        continue;
      }
      const Vec3 vt = vrel - vn * nrm;
      // On i, along the motion of j relative to i.
      const Vec3 ft = shear_spring_force(shear[k], nrm, vt, shear_dt, ratio * kn, sqrt_ratio * cn, mu * fn);
      const Vec3 f = ft - fn * nrm;
      const Vec3 tq = nrm.cross(ft);
      fi += f;
      ti += ri * tq;
      force[j] -= f;
      torque[j] += rj * tq;
    }
    force[i] += fi;
    torque[i] += ti;
  }
}

void Simulation::add_contact_forces(double shear_dt) {
  add_pair_forces(shear_dt);
  if (!walls_.empty()) add_wall_forces(shear_dt);
}

void Simulation::add_pair_forces(double shear_dt) {
  ParticleArrays& p = particles_;
  if (loop_threads_ == 1) {
    add_pair_forces_range(0, p.size(), p.force.data(), p.torque.data(), shear_dt);
    return;
  }
  const std::size_t n = p.size();
#pragma omp parallel num_threads(loop_threads_)
  {
    const int t = omp_get_thread_num();
    Vec3* f = p.force.data();
    Vec3* tq = p.torque.data();
    if (t > 0) {
      std::fill(thread_force_[t - 1].begin(), thread_force_[t - 1].end(), Vec3::Zero());
      std::fill(thread_torque_[t - 1].begin(), thread_torque_[t - 1].end(), Vec3::Zero());
      f = thread_force_[t - 1].data();
      tq = thread_torque_[t - 1].data();
    }
    add_pair_forces_range(thread_begin_[t], thread_begin_[t + 1], f, tq, shear_dt);
#pragma omp barrier
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      for (int b = 0; b < loop_threads_ - 1; ++b) {
        p.force[i] += thread_force_[b][i];
        p.torque[i] += thread_torque_[b][i];
      }
    }
  }
}

// The same Cundall law against each plane wall; the wall is an identical mirror particle of
// infinite mass, so kn = s_i / 2 and m_eff = m_i.
void Simulation::add_wall_forces(double shear_dt) {
  ParticleArrays& p = particles_;
  const std::vector<double>& s = contact_.half_link_stiffness();
  const double two_zeta = 2.0 * contact_.damping_ratio();
  const double ratio = contact_.shear_ratio();
  const double sqrt_ratio = std::sqrt(ratio);
  const double mu = contact_.parameters().wall_friction;
  const std::size_t n = p.size();
  for (PlaneWall& w : walls_) {
    const Vec3 nrm = w.normal;
    double fx = 0, fy = 0, fz = 0;
#pragma omp parallel for num_threads(loop_threads_) schedule(static) reduction(+ : fx, fy, fz)
    for (std::size_t i = 0; i < n; ++i) {
      const double overlap = p.radius[i] - w.distance(p.position[i]);
      if (overlap < 0) {
        w.shear[i].setZero();
        continue;
      }
      const double kn = 0.5 * s[i];
      const double cn = two_zeta * std::sqrt(p.mass[i] * kn);
      const Vec3 vrel = velocity_eval_[i] - p.radius[i] * angular_eval_[i].cross(nrm) - w.velocity;
      const double vn = vrel.dot(nrm);
      const double fn = kn * overlap - cn * vn;
      if (fn <= 0) {
        w.shear[i].setZero();
        continue;
      }
      const Vec3 vt = vrel - vn * nrm;
      // The spring holds the particle's displacement relative to the wall, so the force is reversed.
      const Vec3 ft = -shear_spring_force(w.shear[i], nrm, vt, shear_dt, ratio * kn, sqrt_ratio * cn, mu * fn);
      const Vec3 f = fn * nrm + ft;
      p.force[i] += f;
      p.torque[i] += (-p.radius[i] * nrm).cross(ft);
      fx -= f.x();
      fy -= f.y();
      fz -= f.z();
    }
    w.force_on_wall = Vec3(fx, fy, fz);
  }
}

void Simulation::sum_group_forces() {
  for (RigidGroup& g : groups_) {
    g.member_force.setZero();
    for (std::uint32_t i : g.members) g.member_force += particles_.force[i];
  }
}

void Simulation::finish_kick() {
  ParticleArrays& p = particles_;
  sum_group_forces();
  const double h = 0.5 * dt_;
  advance_group_velocities(h, time_);
  const std::size_t n = p.size();
#pragma omp parallel for num_threads(loop_threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t grp = p.group[i];
    if (grp < 0) {
      p.velocity[i] += h * p.inv_mass[i] * p.force[i];
      p.angular_velocity[i] += h * p.inv_inertia[i] * p.torque[i];
    } else {
      p.velocity[i] = groups_[grp].velocity;
    }
  }
}

void Simulation::step() {
  if (!prepared_) prepare();
  work_.begin_step(groups_, walls_);
  kick_drift();
  work_.mark_half_step(groups_);
  add_contact_forces(dt_);
  if (!models_.empty()) {
    work_.save_forces(particles_);
    StepContext ctx{particles_, domain_, settings_.gravity, time_, dt_, loop_threads_};
    for (auto& m : models_) m->add_forces(ctx);
    work_.add_model_work(particles_, dt_);
  }
  finish_kick();
  work_.end_step(groups_, walls_, dt_);
  ++steps_;
}

void Simulation::run(long long steps) {
  for (long long s = 0; s < steps; ++s) step();
}

ContactHistory Simulation::contact_history() const {
  ContactHistory h;
  const NeighbourList& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k)
      if (nl.shear[k].squaredNorm() > 0) {
        h.pairs.push_back(static_cast<std::int32_t>(i));
        h.pairs.push_back(static_cast<std::int32_t>(nl.neighbour[k]));
        h.shear.push_back(nl.shear[k]);
      }
  for (const PlaneWall& w : walls_) h.wall_shear.push_back(w.shear);
  return h;
}

void Simulation::restore_contact_history(ContactHistory history) {
  if (history.pairs.size() != 2 * history.shear.size())
    throw std::invalid_argument("contact history: pairs and shear springs differ in count");
  pending_history_ = std::move(history);
  prepared_ = false;
}

void Simulation::apply_history() {
  const ContactHistory& h = *pending_history_;
  NeighbourList& nl = neighbours_;
  const std::size_t n = particles_.size();
  for (std::size_t c = 0; c < h.shear.size(); ++c) {
    const auto i = static_cast<std::size_t>(h.pairs[2 * c]);
    const auto j = static_cast<std::uint32_t>(h.pairs[2 * c + 1]);
    if (i >= n || j >= n) throw std::invalid_argument("contact history: particle index out of range");
    const auto begin = nl.neighbour.begin() + nl.first[i], end = nl.neighbour.begin() + nl.first[i + 1];
    const auto it = std::lower_bound(begin, end, j);
    if (it != end && *it == j) nl.shear[it - nl.neighbour.begin()] = h.shear[c];
  }
  for (std::size_t w = 0; w < std::min(walls_.size(), h.wall_shear.size()); ++w)
    if (h.wall_shear[w].size() == n) walls_[w].shear = h.wall_shear[w];
  pending_history_.reset();
}

EnergyBudget Simulation::energy() const {
  const ParticleArrays& p = particles_;
  EnergyBudget e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    if (p.inv_inertia[i] > 0)
      e.rotational += 0.5 * p.angular_velocity[i].squaredNorm() / p.inv_inertia[i];
    e.gravitational -= p.mass[i] * settings_.gravity.dot(p.position[i]);
  }
  const double ratio = contact_.shear_ratio();
  for_each_overlap([&](std::size_t i, std::size_t j, double overlap, const Vec3& shear) {
    const double kn = j == kWall ? contact_.wall_normal_stiffness(i) : contact_.normal_stiffness(i, j);
    e.elastic += 0.5 * kn * (overlap * overlap + ratio * shear.squaredNorm());
  });
  return e;
}

std::size_t Simulation::contact_count() const {
  std::size_t count = 0;
  for_each_overlap([&](std::size_t, std::size_t j, double, const Vec3&) { count += j != kWall; });
  return count;
}

Simulation::Overlap Simulation::deepest_overlap() const {
  const std::vector<double>& r = particles_.radius;
  Overlap worst;
  for_each_overlap([&](std::size_t i, std::size_t j, double overlap, const Vec3&) {
    const double ratio = overlap / (j == kWall ? r[i] : std::min(r[i], r[j]));
    if (ratio > worst.ratio) worst = {ratio, i, j};
  });
  return worst;
}

}  // namespace liqdem
