#pragma once
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/boundaries/PlaneWall.hpp"
#include "core/boundaries/RigidGroup.hpp"
#include "core/contact/ContactLaw.hpp"
#include "core/contact/NeighbourList.hpp"
#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"
#include "core/integration/ExternalWork.hpp"
#include "core/integration/StableTimeStep.hpp"
#include "core/step/StepModel.hpp"

namespace liqdem {

struct SimulationSettings {
  Vec3 gravity{0.0, 0.0, -9.81};
  double neighbour_skin = 0;       // m; 0 picks 0.2 x the mean particle diameter
  double time_step = 0;            // s; 0 picks time_step_safety x the stable limit
  double time_step_safety = kDefaultTimeStepSafety;  // fraction of the stable limit used by default
  int threads = 0;                 // 0: OpenMP's default
  // Steps between spatial reorders of the particles (core/integration/SpatialOrder.hpp), done at
  // the neighbour rebuild of each step whose count of steps done is a multiple; 0: never. Only a
  // run without step models reorders (they keep per-particle state that would not follow).
  long long reorder_interval = 0;
};

// Shear springs of a run, to continue it exactly from a result file. Particles are named by
// their id (ParticleArrays::id), whatever order the simulation holds them in.
struct ContactHistory {
  std::vector<std::int32_t> pairs;          // ids i < j of each touching pair
  std::vector<Vec3> shear;                  // the pair's tangential spring
  std::vector<std::vector<Vec3>> wall_shear;  // per wall (in order), per particle in id order
  // The ids in the simulation's order when it has reordered its particles (empty: id order), so
  // a continued run sums its forces in the same order and repeats bit for bit.
  std::vector<std::uint32_t> order;
};

struct EnergyBudget {
  double translational = 0;  // 1/2 m v^2
  double rotational = 0;     // 1/2 I w^2
  double gravitational = 0;  // -m g . x
  double elastic = 0;        // 1/2 kn overlap^2 + 1/2 ks |shear|^2 over contacts and walls
  double total() const { return translational + rotational + gravitational + elastic; }
};

// A step model's place in the loop, for removing it (Simulation::remove_model).
struct ModelHandle {
  std::uint64_t id = 0;
};

// The DEM step loop: velocity Verlet over spheres, Cundall contacts between neighbour-listed
// pairs and with plane walls, rigid groups, and whatever StepModels the scene declared. Parts a
// scene does not have (walls, groups, water) cost nothing.
//
// Its life: construct, set the scene up (models, groups, walls, contact law), prepare(), then
// run. A change the simulation sees (a model or group added or removed, the walls, the contact
// law, the time step, a contact history) leaves it unprepared, and run() refuses to step until
// prepare() is called again; a change to a model's own parameters it cannot see, so whoever
// makes one calls model_parameters_changed().
class Simulation {
 public:
  Simulation(Domain domain, ParticleArrays particles, const ContactParameters& contact,
             std::vector<PlaneWall> walls, SimulationSettings settings);

  // The loop calls models by phase (StepPhase), and within a phase in the order they were added.
  ModelHandle add_model(std::unique_ptr<StepModel> model);
  void remove_model(ModelHandle handle);  // std::invalid_argument for a handle not in the loop
  // Say so after changing a model's parameters (a stage's water): the next prepare() works the
  // stable step and, when it is the default, the step itself out again.
  void model_parameters_changed() { prepared_ = false; }
  std::size_t add_group(RigidGroup group);
  void remove_groups();
  void remove_walls();
  void set_contact_parameters(const ContactParameters& contact);

  // Works out the stable and the actual step, lists the neighbours and, on the first call,
  // evaluates the starting forces; does nothing when nothing changed since the last call.
  // Throws std::invalid_argument for a requested step above the stable limit.
  void prepare();
  bool prepared() const { return prepared_; }
  // Explicit stable limit for the current particles, contacts and models (docs/contact.md).
  double stable_time_step() const;
  // Requests a step and prepares for it; 0 restores the default. Refused (std::invalid_argument
  // naming the limit) when above the stable limit.
  void set_time_step(double dt);
  double time_step() const;  // std::logic_error when not prepared

  // Steps of a prepared simulation (std::logic_error otherwise). A run of several steps keeps one
  // OpenMP parallel region open (left only to rebuild the neighbour list) unless a model cannot
  // run inside it (StepModel::runs_inside_parallel_region) and the run uses several threads. What a
  // step throws leaves run() as that exception; such a simulation refuses to run again.
  void step() { run(1); }
  void run(long long steps);

  // Continues a run from a restart state: its clock, and the forces the particles carry are
  // those of that state (so they are not evaluated again, which would differ in round-off).
  void resume_from(double time, long long steps) {
    time_ = time;
    steps_ = steps;
    forces_current_ = true;
  }
  double time() const { return time_; }
  long long steps_done() const { return steps_; }
  int threads() const { return loop_threads_; }  // what the step loops use

  ParticleArrays& particles() { return particles_; }
  const ParticleArrays& particles() const { return particles_; }
  const Domain& domain() const { return domain_; }
  std::vector<PlaneWall>& walls() { return walls_; }
  const std::vector<PlaneWall>& walls() const { return walls_; }
  std::vector<RigidGroup>& groups() { return groups_; }
  // In the order the loop calls them.
  const std::vector<std::unique_ptr<StepModel>>& models() const { return models_; }
  const NeighbourList& neighbours() const { return neighbours_; }
  const ContactLaw& contact_law() const { return contact_; }
  const Vec3& gravity() const { return settings_.gravity; }

  ContactHistory contact_history() const;
  // Applied when the run is next prepared (after the neighbour list exists).
  void restore_contact_history(ContactHistory history);

  EnergyBudget energy() const;
  // Energy when the run was first prepared, and the work done on the grains since by models,
  // moving walls and rigid groups (core/integration/ExternalWork.hpp).
  const EnergyBudget& initial_energy() const { return initial_energy_; }
  const ExternalWorkMeter& external_work() const { return work_; }
  // Number of touching pairs (overlap > 0), and the deepest overlap over the smaller radius
  // with the particles involved (j == kWall for a wall).
  static constexpr std::size_t kWall = static_cast<std::size_t>(-1);
  struct Overlap {
    double ratio = 0;
    std::size_t i = 0, j = 0;
  };
  std::size_t contact_count() const;
  Overlap deepest_overlap() const;
  double max_overlap_ratio() const { return deepest_overlap().ratio; }

 private:
  // Work meter, rigid groups' half kick, clock and wall motion at the start of a step.
  void begin_step_bookkeeping();
  // Half kick and drift of thread t's range; returns its largest squared displacement since the
  // list was built.
  double kick_drift_range(int t);
  bool list_outlived() const;  // some range moved more than the list allows (range_max_d2_)
  void kick_drift();
  // Contact forces on the current state; the shear springs advance by shear_dt x tangential
  // velocity.
  void add_contact_forces(double shear_dt);
  // The models' forces, metered as the work they do.
  void add_model_forces();
  // Pairs i < j and walls for the particles of thread t's range: forces within the range go to
  // the particles, reactions on later particles to the thread's spill.
  void add_range_contact_forces(int t, double shear_dt);
  void add_spills(int t);  // earlier threads' reactions on thread t's range, in thread order
  void sum_wall_forces();
  // Steps in one parallel region: each thread kicks, drifts and pushes its own range, so a step
  // costs two barriers instead of three regions' fork and join (which cost far more on a loaded
  // machine). Groups and models run on one thread between the forces and the closing kick, two
  // barriers more. The region is left only to rebuild the neighbour list.
  void run_fused_steps(long long steps);
  // Steps each opening its own regions, for models whose loops are parallel themselves.
  void run_steps_in_own_regions(long long steps);
  void close_kick(std::size_t i, double h);

  // Calls f(i, j, overlap, shear) for every touching pair and, with j == kWall, every particle
  // touching a wall.
  template <class Visit>
  void for_each_overlap(Visit&& f) const {
    const ParticleArrays& p = particles_;
    const NeighbourList& nl = neighbours_;
    for_each_touching_pair(nl, p, domain_.length_x(), [&](std::size_t i, std::size_t j, std::size_t k, const Vec3& branch) {
      f(i, j, p.radius[i] + p.radius[j] - branch.norm(), nl.shear[k]);
    });
    for (const PlaneWall& w : walls_) {
      for (std::size_t i = 0; i < std::min(p.size(), w.shear.size()); ++i) {
        const double overlap = p.radius[i] - w.distance(p.position[i]);
        if (overlap > 0) f(i, kWall, overlap, w.shear[i]);
      }
    }
  }
  void sum_group_forces();
  void finish_kick();
  void rebuild_neighbours();
  // A spatial reorder is due at this rebuild (SimulationSettings::reorder_interval).
  bool reorder_due() const;
  // Tangential springs of touching pairs, as (i, j) with i < j, and the pairs' springs.
  struct PairSprings {
    std::vector<std::uint32_t> pairs;
    std::vector<Vec3> shear;
  };
  // Moves every particle to new_to_old's place (core/integration/SpatialOrder.hpp) with all that
  // names particles by index (walls' springs, groups' members, the step's predicted velocities);
  // returns the pair springs in the new indices, to set once the list is built again.
  PairSprings reorder_particles(std::span<const std::uint32_t> new_to_old);
  void set_pair_springs(const PairSprings& springs);
  void apply_history();
  // Free components gain a_dt x acceleration; prescribed ones take their value at `time`.
  void advance_group_velocities(double a_dt, double time);

  Domain domain_;
  ParticleArrays particles_;
  ContactLaw contact_;
  std::vector<PlaneWall> walls_;
  SimulationSettings settings_;
  NeighbourList neighbours_;
  std::vector<RigidGroup> groups_;
  std::vector<std::unique_ptr<StepModel>> models_;
  std::vector<std::uint64_t> model_ids_;  // models_[i]'s handle
  std::uint64_t next_model_id_ = 1;

  static constexpr std::size_t kParallelParticles = 2048;
  static constexpr std::uint32_t kSiftChunk = 32;  // list entries sifted for contact at once
  int threads_ = 1;       // as asked for
  int loop_threads_ = 1;  // what the particle loops use: 1 below kParallelParticles
  bool prepared_ = false;
  std::string failed_step_;  // what a step threw; a simulation left part way through a step runs no more
  bool forces_current_ = false;  // force/torque hold the forces of the current state
  double dt_ = 0;
  double time_ = 0;
  long long steps_ = 0;
  std::vector<Vec3> velocity_eval_, angular_eval_;  // predicted end-of-step velocities for dashpots
  std::vector<double> pair_kn_, pair_cn_;  // per neighbour-list entry
  std::vector<double> wall_kn_, wall_cn_;  // per particle
  // Particles are split into ranges of equal pair counts, one per thread: thread t owns
  // [thread_begin_[t], thread_begin_[t + 1]).
  std::vector<std::size_t> thread_begin_;
  // What a thread's contacts put outside its range: reactions on later particles, held for
  // [end of range, end of range + size) and added by their owners in thread order (so a run
  // repeats bit for bit), and the forces on each wall.
  struct ThreadSpill {
    std::vector<Vec3> force, torque;
    std::vector<Vec3> wall_force;
  };
  std::vector<ThreadSpill> spill_;
  std::vector<double> range_max_d2_;  // per range: largest squared displacement since the build
  std::vector<Vec3> group_eval_;  // predicted end-of-step group velocities
  std::optional<ContactHistory> pending_history_;
  ExternalWorkMeter work_;
  EnergyBudget initial_energy_;
  bool energy_origin_set_ = false;
};

}  // namespace liqdem
