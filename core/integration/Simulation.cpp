#include "core/integration/Simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "core/contact/CundallContact.hpp"
#include "core/contact/NeighbourSkin.hpp"
#include "core/integration/SpatialOrder.hpp"
#include "core/integration/StableTimeStep.hpp"

namespace liqdem {

Simulation::Simulation(Domain domain, ParticleArrays particles, const ContactParameters& contact,
                       std::vector<PlaneWall> walls, SimulationSettings settings)
    : domain_(domain),
      particles_(std::move(particles)),
      contact_(contact),
      walls_(std::move(walls)),
      settings_(settings),
      neighbours_(settings.neighbour_skin > 0 ? settings.neighbour_skin : default_neighbour_skin(particles_.radius)) {
  threads_ = settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
  {
    // Results and restarts name particles by id, so the ids must be 0 .. n-1, each once.
    std::vector<char> seen(particles_.size(), 0);
    bool ids_ok = particles_.id.size() == particles_.size();
    for (std::size_t i = 0; ids_ok && i < particles_.id.size(); ++i) {
      const std::uint32_t id = particles_.id[i];
      ids_ok = id < seen.size() && !seen[id];
      if (ids_ok) seen[id] = 1;
    }
    if (!ids_ok)
      throw std::invalid_argument("simulation: particle ids must name 0 .. " + std::to_string(particles_.size()) +
                                  " - 1 once each");
  }
  if (settings_.reorder_interval < 0) throw std::invalid_argument("reorder_interval must be >= 0 steps");
  contact_.prepare(particles_);
  if (!(settings_.time_step_safety > 0 && settings_.time_step_safety <= 1))
    throw std::invalid_argument("time_step_safety must lie in (0, 1]");
}

ModelHandle Simulation::add_model(std::unique_ptr<StepModel> model) {
  const StepPhase phase = model->phase();
  const auto at = std::find_if(models_.begin(), models_.end(), [&](const auto& m) { return m->phase() > phase; });
  const auto index = at - models_.begin();
  models_.insert(at, std::move(model));
  model_ids_.insert(model_ids_.begin() + index, next_model_id_);
  prepared_ = false;
  return {next_model_id_++};
}

void Simulation::remove_model(ModelHandle handle) {
  const auto at = std::find(model_ids_.begin(), model_ids_.end(), handle.id);
  if (at == model_ids_.end())
    throw std::invalid_argument("simulation: no step model has handle " + std::to_string(handle.id));
  models_.erase(models_.begin() + (at - model_ids_.begin()));
  model_ids_.erase(at);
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
  // Pore water, membrane and cap may all act on one grain, so their springs add: the sum of each
  // model's largest bounds the largest sum on any grain.
  double added = 0;
  for (const auto& m : models_) added += m->added_stiffness(particles_);
  return explicit_stable_time_step(particles_, contact_, added);
}

void Simulation::set_time_step(double dt) {
  settings_.time_step = dt;
  prepared_ = false;
  prepare();
}

double Simulation::time_step() const {
  if (!prepared_) throw std::logic_error("simulation: the time step is known once prepare() has run on the current scene");
  return dt_;
}

void Simulation::prepare() {
  if (prepared_) return;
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
  spill_.assign(loop_threads_, ThreadSpill{{}, {}, std::vector<Vec3>(walls_.size())});
  range_max_d2_.assign(loop_threads_, 0.0);
  // A continued run takes the order its springs were saved in before the list is built.
  if (pending_history_ && !pending_history_->order.empty()) {
    const std::vector<std::uint32_t>& order = pending_history_->order;
    if (order.size() != n) throw std::invalid_argument("contact history: order names a different particle count");
    const std::vector<std::uint32_t> at = inverse_order(particles_.id);  // at[id] = index
    std::vector<std::uint32_t> new_to_old(n);
    for (std::size_t k = 0; k < n; ++k) new_to_old[k] = at[order[k]];
    reorder_particles(new_to_old);
  }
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

bool Simulation::reorder_due() const {
  // Never while preparing: a continued run must keep the order it was saved in.
  const long long every = settings_.reorder_interval;
  return prepared_ && every > 0 && steps_ % every == 0 && models_.empty();
}

void Simulation::rebuild_neighbours() {
  if (reorder_due()) {
    const double r_max = *std::max_element(particles_.radius.begin(), particles_.radius.end());
    const PairSprings springs =
        reorder_particles(spatial_order(particles_, domain_, 2.0 * r_max + neighbours_.skin()));
    neighbours_.build(particles_, domain_, loop_threads_);
    set_pair_springs(springs);
  } else {
    neighbours_.build(particles_, domain_, loop_threads_);
  }
  // Spring and dashpot constants change only with the pair, so they are computed here rather
  // than in every step's contact loop.
  const ParticleArrays& p = particles_;
  const std::size_t n = p.size();
  const auto& first = neighbours_.first;
  const std::size_t pairs = neighbours_.pair_count();
  pair_kn_.resize(pairs);
  pair_cn_.resize(pairs);
  const double two_zeta = 2.0 * contact_.damping_ratio();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
      const std::uint32_t j = neighbours_.neighbour[k];
      const double kn = contact_.normal_stiffness(i, j);
      const double meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      pair_kn_[k] = kn;
      pair_cn_[k] = two_zeta * std::sqrt(meff * kn);
    }
  }
  wall_kn_.resize(n);
  wall_cn_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    wall_kn_[i] = contact_.wall_normal_stiffness(i);
    wall_cn_[i] = two_zeta * std::sqrt(p.mass[i] * wall_kn_[i]);
  }
  // Ranges of equal pair counts so threads share the pair work evenly; each thread's spill
  // reaches its range's furthest partner.
  thread_begin_.assign(loop_threads_ + 1, n);
  thread_begin_[0] = 0;
  for (int t = 1; t < loop_threads_; ++t) {
    const auto target = static_cast<std::uint32_t>(pairs * t / loop_threads_);
    thread_begin_[t] = static_cast<std::size_t>(
        std::lower_bound(first.begin(), first.begin() + n, target) - first.begin());
  }
  for (int t = 0; t < loop_threads_; ++t) {
    const std::size_t end = thread_begin_[t + 1];
    std::size_t reach = end;
    for (std::uint32_t k = first[thread_begin_[t]]; k < first[end]; ++k)
      reach = std::max<std::size_t>(reach, neighbours_.neighbour[k] + 1);
    spill_[t].force.resize(reach - end);
    spill_[t].torque.resize(reach - end);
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

void Simulation::begin_step_bookkeeping() {
  work_.begin_step(groups_, walls_);
  advance_group_velocities(0.5 * dt_, time_ + 0.5 * dt_);
  for (std::size_t g = 0; g < groups_.size(); ++g)
    group_eval_[g] = advanced_velocity(groups_[g], 0.5 * dt_, time_ + dt_);
  work_.mark_half_step(groups_);
  time_ += dt_;
  for (PlaneWall& w : walls_) w.point += dt_ * w.velocity;
}

double Simulation::kick_drift_range(int t) {
  const double dt = dt_, h = 0.5 * dt_;
  ParticleArrays& p = particles_;
  const std::vector<Vec3>& x0 = neighbours_.built_positions();
  const Vec3 g = settings_.gravity;
  double max_d2 = 0;
  for (std::size_t i = thread_begin_[t]; i < thread_begin_[t + 1]; ++i) {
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
  return max_d2;
}

bool Simulation::list_outlived() const {
  return reorder_due() ||
         neighbours_.displacement_exceeds_skin(*std::max_element(range_max_d2_.begin(), range_max_d2_.end()));
}

Simulation::PairSprings Simulation::reorder_particles(std::span<const std::uint32_t> new_to_old) {
  const std::size_t n = particles_.size();
  const std::vector<std::uint32_t> old_to_new = inverse_order(new_to_old);
  PairSprings springs;
  const NeighbourList& nl = neighbours_;
  for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
      if (nl.shear[k].squaredNorm() == 0) continue;
      const std::uint32_t a = old_to_new[i], b = old_to_new[nl.neighbour[k]];
      // The spring is j's displacement relative to i: seen from j it is reversed.
      springs.pairs.insert(springs.pairs.end(), {std::min(a, b), std::max(a, b)});
      springs.shear.push_back(a < b ? nl.shear[k] : Vec3(-nl.shear[k]));
    }
  // The old list names the old indices: nothing of it may carry over into the next build. Its
  // memory goes too, or it would stay allocated beside the new list's.
  neighbours_.first = {};
  neighbours_.neighbour = {};
  neighbours_.image = {};
  neighbours_.shear = {};
  apply_order(particles_, new_to_old);
  for (std::vector<Vec3>* v : {&velocity_eval_, &angular_eval_})
    if (v->size() == n) apply_order(*v, new_to_old);
  for (PlaneWall& w : walls_)
    if (w.shear.size() == n) apply_order(w.shear, new_to_old);
  for (RigidGroup& g : groups_)
    for (std::uint32_t& m : g.members) m = old_to_new[m];
  contact_.prepare(particles_);  // it keeps per-particle stiffness
  return springs;
}

void Simulation::set_pair_springs(const PairSprings& springs) {
  NeighbourList& nl = neighbours_;
  for (std::size_t c = 0; c < springs.shear.size(); ++c) {
    const std::uint32_t i = springs.pairs[2 * c], j = springs.pairs[2 * c + 1];
    const auto begin = nl.neighbour.begin() + nl.first[i], end = nl.neighbour.begin() + nl.first[i + 1];
    const auto it = std::lower_bound(begin, end, j);
    if (it != end && *it == j) nl.shear[it - nl.neighbour.begin()] = springs.shear[c];
  }
}

void Simulation::kick_drift() {
  begin_step_bookkeeping();
#pragma omp parallel num_threads(loop_threads_) if (loop_threads_ > 1)
  for (int t = omp_get_thread_num(); t < loop_threads_; t += omp_get_num_threads())
    range_max_d2_[t] = kick_drift_range(t);
  if (list_outlived()) rebuild_neighbours();
}

void Simulation::add_range_contact_forces(int t, double shear_dt) {
  const double ratio = contact_.shear_ratio();
  const TangentialLaw pair_law{ratio, std::sqrt(ratio), contact_.parameters().friction};
  const TangentialLaw wall_law{ratio, std::sqrt(ratio), contact_.parameters().wall_friction};
  const double L = domain_.length_x();
  const std::size_t begin = thread_begin_[t], end = thread_begin_[t + 1];
  ThreadSpill& spill = spill_[t];
  std::fill(spill.force.begin(), spill.force.end(), Vec3::Zero());
  std::fill(spill.torque.begin(), spill.torque.end(), Vec3::Zero());
  std::fill(spill.wall_force.begin(), spill.wall_force.end(), Vec3::Zero());
  // Plain pointers: the compiler cannot tell that the force stores leave the vectors themselves
  // alone, and would reload every base address per pair.
  const Vec3* x = particles_.position.data();
  const double* r = particles_.radius.data();
  const Vec3* v = velocity_eval_.data();
  const Vec3* w = angular_eval_.data();
  Vec3* force = particles_.force.data();
  Vec3* torque = particles_.torque.data();
  const std::uint32_t* first = neighbours_.first.data();
  const std::uint32_t* partner = neighbours_.neighbour.data();
  const std::int8_t* image = neighbours_.image.data();
  const double* kn = pair_kn_.data();
  const double* cn = pair_cn_.data();
  Vec3* shear = neighbours_.shear.data();
  ContactForce c;

  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 xi = x[i];
    const ContactSide side_i{r[i], v[i], w[i]};
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero();
    for (std::uint32_t k0 = first[i]; k0 < first[i + 1]; k0 += kSiftChunk) {
      const std::uint32_t k1 = std::min<std::uint32_t>(k0 + kSiftChunk, first[i + 1]);
      // Sift out the touching pairs without branching: whether a listed pair touches is close to
      // a coin toss, so a branch would mispredict half the time. A pair that does not touch
      // (touching at zero overlap counts) forgets its spring: zero factor, not a branch.
      std::uint32_t touching[kSiftChunk];
      Vec3 separation[kSiftChunk];
      double separation2[kSiftChunk];
      std::uint32_t m = 0;
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = partner[k];
        // Built whole rather than shifting d.x() afterwards, which stalls store forwarding.
        const Vec3 d(x[j].x() + image[k] * L - xi.x(), x[j].y() - xi.y(), x[j].z() - xi.z());
        const double rsum = side_i.radius + r[j];
        const double d2 = d.squaredNorm();
        const bool touches = d2 <= rsum * rsum;
        touching[m] = k;
        separation[m] = d;
        separation2[m] = d2;
        m += touches;
        shear[k] *= static_cast<double>(touches);
      }
      for (std::uint32_t c_k = 0; c_k < m; ++c_k) {
        const std::uint32_t k = touching[c_k];
        const std::uint32_t j = partner[k];
        const ContactSide side_j{r[j], v[j], w[j]};
        if (!pair_contact_force(separation[c_k], separation2[c_k], side_i, side_j, kn[k], cn[k],
                                pair_law, shear_dt, shear[k], c))
          continue;
        fi += c.force;
        ti += side_i.radius * c.lever;
        const bool own = j < end;
        (own ? force[j] : spill.force[j - end]) -= c.force;
        (own ? torque[j] : spill.torque[j - end]) += side_j.radius * c.lever;
      }
    }
    for (std::size_t wi = 0; wi < walls_.size(); ++wi) {
      PlaneWall& wall = walls_[wi];
      const double overlap = side_i.radius - wall.distance(xi);
      if (overlap < 0) {
        wall.shear[i].setZero();
        continue;
      }
      const TangentialLaw law = wall.friction ? TangentialLaw{ratio, wall_law.sqrt_shear_ratio, *wall.friction} : wall_law;
      if (!wall_contact_force(overlap, wall.normal, side_i, wall.velocity, wall_kn_[i],
                              wall_cn_[i], law, shear_dt, wall.shear[i], c))
        continue;
      fi += c.force;
      ti += side_i.radius * c.lever;
      spill.wall_force[wi] -= c.force;
    }
    force[i] += fi;
    torque[i] += ti;
  }
}

void Simulation::add_spills(int t) {
  ParticleArrays& p = particles_;
  const std::size_t begin = thread_begin_[t], end = thread_begin_[t + 1];
  for (int u = 0; u < t; ++u) {
    const ThreadSpill& s = spill_[u];
    const std::size_t from = thread_begin_[u + 1];
    for (std::size_t i = std::max(begin, from); i < std::min(end, from + s.force.size()); ++i) {
      p.force[i] += s.force[i - from];
      p.torque[i] += s.torque[i - from];
    }
  }
}

void Simulation::sum_wall_forces() {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    walls_[w].force_on_wall.setZero();
    for (const ThreadSpill& s : spill_) walls_[w].force_on_wall += s.wall_force[w];
  }
}

void Simulation::add_contact_forces(double shear_dt) {
  // Should OpenMP grant fewer threads than ranges, a thread takes several: the results depend on
  // the ranges only.
#pragma omp parallel num_threads(loop_threads_) if (loop_threads_ > 1)
  {
    const int first_range = omp_get_thread_num(), stride = omp_get_num_threads();
    for (int t = first_range; t < loop_threads_; t += stride) add_range_contact_forces(t, shear_dt);
#pragma omp barrier
    for (int t = first_range; t < loop_threads_; t += stride) add_spills(t);
  }
  sum_wall_forces();
}

void Simulation::run_fused_steps(long long steps) {
  const double h = 0.5 * dt_;
  // Groups and models need every force of the step before the closing kick.
  const bool grouped = !groups_.empty(), serial_part = grouped || !models_.empty();
  long long done = 0;
  bool drifted = false;  // the current step has drifted but has no forces yet (list rebuilt)
  // An exception may not leave the parallel region (the runtime would terminate the process, and
  // a daemon with it). What the serial parts call (models, a group's prescribed velocity) is run
  // through `guarded`: the exception is kept, every thread leaves at the next barrier, and it is
  // thrown after.
  std::exception_ptr step_failure;
  const auto guarded = [&step_failure](auto&& serial_part_of_step) {
    try {
      serial_part_of_step();
    } catch (...) {
      step_failure = std::current_exception();
    }
  };
  while (done < steps) {
    const long long start = done;
    const bool drift_first = !drifted;
#pragma omp parallel num_threads(loop_threads_) if (loop_threads_ > 1)
    {
      const int first_range = omp_get_thread_num(), stride = omp_get_num_threads();
      long long s = start;
      bool drift = drift_first;
      for (;;) {
        if (drift) {
#pragma omp masked
          guarded([this] { begin_step_bookkeeping(); });
          // The drift of a group's members reads the velocity the bookkeeping just gave it. Without
          // groups the bookkeeping calls nothing that can throw.
          if (grouped) {
#pragma omp barrier
            if (step_failure) break;
          }
          for (int t = first_range; t < loop_threads_; t += stride) range_max_d2_[t] = kick_drift_range(t);
#pragma omp barrier
          // Every thread reads the same maxima, so all leave together.
          if (list_outlived()) break;
        }
        drift = true;
        for (int t = first_range; t < loop_threads_; t += stride) add_range_contact_forces(t, dt_);
#pragma omp barrier
        if (serial_part) {
          for (int t = first_range; t < loop_threads_; t += stride) add_spills(t);
#pragma omp barrier
#pragma omp masked
          {
            // In the order of the per-step loop (run_steps_in_own_regions), for the same bits.
            sum_wall_forces();
            guarded([&] {
              if (!models_.empty()) add_model_forces();
              sum_group_forces();
              advance_group_velocities(h, time_);
            });
          }
#pragma omp barrier
          if (step_failure) break;
          for (int t = first_range; t < loop_threads_; t += stride)
            for (std::size_t i = thread_begin_[t]; i < thread_begin_[t + 1]; ++i) close_kick(i, h);
        } else {
          for (int t = first_range; t < loop_threads_; t += stride) {
            add_spills(t);
            for (std::size_t i = thread_begin_[t]; i < thread_begin_[t + 1]; ++i) close_kick(i, h);
          }
        }
        // The spills read here are next written after the next step's drift barrier.
#pragma omp masked
        {
          if (!serial_part) sum_wall_forces();
          work_.end_step(groups_, walls_, dt_);
          ++steps_;
        }
        // The next bookkeeping changes the groups' velocities, which the closing kick reads.
        if (grouped) {
#pragma omp barrier
        }
        if (++s == steps) break;
      }
#pragma omp masked
      {
        drifted = s < steps;
        done = s;
      }
    }
    if (step_failure) std::rethrow_exception(step_failure);
    if (drifted) rebuild_neighbours();
  }
}

void Simulation::sum_group_forces() {
  for (RigidGroup& g : groups_) {
    g.member_force.setZero();
    for (std::uint32_t i : g.members) g.member_force += particles_.force[i];
  }
}

void Simulation::close_kick(std::size_t i, double h) {
  ParticleArrays& p = particles_;
  const std::int32_t grp = p.group[i];
  if (grp < 0) {
    p.velocity[i] += h * p.inv_mass[i] * p.force[i];
    p.angular_velocity[i] += h * p.inv_inertia[i] * p.torque[i];
  } else {
    p.velocity[i] = groups_[grp].velocity;
  }
}

void Simulation::finish_kick() {
  sum_group_forces();
  const double h = 0.5 * dt_;
  advance_group_velocities(h, time_);
  const std::size_t n = particles_.size();
#pragma omp parallel for num_threads(loop_threads_) schedule(static)
  for (std::size_t i = 0; i < n; ++i) close_kick(i, h);
}

void Simulation::add_model_forces() {
  // The work meter copies every force around the models; a step on which none of them adds one
  // (the water between its updates) needs no copy.
  const bool acting =
      std::any_of(models_.begin(), models_.end(), [](const auto& m) { return m->adds_forces_this_step(); });
  if (acting) work_.save_forces(particles_);
  StepContext ctx{particles_, domain_, settings_.gravity, time_, dt_, loop_threads_};
  for (auto& m : models_) m->add_forces(ctx);
  if (acting)
    work_.add_model_work(particles_, dt_);
  else
    work_.add_idle_model_work(particles_, dt_);
}

void Simulation::run_steps_in_own_regions(long long steps) {
  for (long long s = 0; s < steps; ++s) {
    kick_drift();
    add_contact_forces(dt_);
    if (!models_.empty()) add_model_forces();
    finish_kick();
    work_.end_step(groups_, walls_, dt_);
    ++steps_;
  }
}

void Simulation::run(long long steps) {
  if (!prepared_)
    throw std::logic_error("simulation: the scene changed since it was prepared; call prepare() before stepping");
  if (!failed_step_.empty())
    throw std::logic_error("simulation: a step threw (" + failed_step_ +
                           ") and left the state part way through that step; it cannot be stepped again");
  const bool fused = loop_threads_ == 1 || std::all_of(models_.begin(), models_.end(), [](const auto& m) {
                       return m->runs_inside_parallel_region();
                     });
  try {
    if (fused)
      run_fused_steps(steps);
    else
      run_steps_in_own_regions(steps);
  } catch (const std::exception& e) {
    failed_step_ = e.what();
    throw;
  }
}

ContactHistory Simulation::contact_history() const {
  ContactHistory h;
  const NeighbourList& nl = neighbours_;
  const std::vector<std::uint32_t>& id = particles_.id;
  for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k)
      if (nl.shear[k].squaredNorm() > 0) {
        const std::uint32_t a = id[i], b = id[nl.neighbour[k]];
        h.pairs.push_back(static_cast<std::int32_t>(std::min(a, b)));
        h.pairs.push_back(static_cast<std::int32_t>(std::max(a, b)));
        h.shear.push_back(a < b ? nl.shear[k] : Vec3(-nl.shear[k]));
      }
  const bool in_id_order = std::is_sorted(id.begin(), id.end());
  for (const PlaneWall& w : walls_) {
    h.wall_shear.push_back(w.shear);
    if (!in_id_order && w.shear.size() == id.size())
      for (std::size_t i = 0; i < id.size(); ++i) h.wall_shear.back()[id[i]] = w.shear[i];
  }
  if (!in_id_order) h.order = id;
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
  const std::size_t n = particles_.size();
  const std::vector<std::uint32_t>& id = particles_.id;
  const std::vector<std::uint32_t> at = inverse_order(id);  // at[id] = index
  PairSprings springs;
  for (std::size_t c = 0; c < h.shear.size(); ++c) {
    const auto a = static_cast<std::size_t>(h.pairs[2 * c]), b = static_cast<std::size_t>(h.pairs[2 * c + 1]);
    if (a >= n || b >= n) throw std::invalid_argument("contact history: particle id out of range");
    const std::uint32_t i = at[a], j = at[b];
    springs.pairs.insert(springs.pairs.end(), {std::min(i, j), std::max(i, j)});
    springs.shear.push_back(i < j ? h.shear[c] : Vec3(-h.shear[c]));
  }
  set_pair_springs(springs);
  for (std::size_t w = 0; w < std::min(walls_.size(), h.wall_shear.size()); ++w)
    if (h.wall_shear[w].size() == n)
      for (std::size_t i = 0; i < n; ++i) walls_[w].shear[i] = h.wall_shear[w][id[i]];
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
