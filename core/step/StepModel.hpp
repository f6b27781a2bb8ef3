#pragma once
#include <string>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// What a model sees during one step. Positions are at the new time; forces hold what the
// contacts and walls already added.
struct StepContext {
  ParticleArrays& particles;
  const Domain& domain;
  const Vec3& gravity;
  double time;  // time at the end of this step
  double dt;
  int threads;  // OpenMP threads a model's particle loops may use (1 for small scenes)
};

// Where a model's forces enter the step. The phases run in this order; a model may read what an
// earlier phase updated in the same step. Within a phase the models run in the order they were
// added, and none reads another's work, so that order only fixes the sums' round-off.
enum class StepPhase {
  Body,             // forces on every grain from its own state alone (a damping, a drag)
  PoreWater,        // advances the pore water to the particles' positions: this step's pressures
  BoundaryLoad,     // prescribed loads on boundary grains, choosing those grains (their types)
  WaterOnBoundary,  // the water's loads on boundary grains: this step's pressures and types
};

// A part of the step loop that a scene declares (pore water, prescribed boundary forces, ...).
// The loop holds only the models the scene asked for, so a dry case pays nothing for water.
class StepModel {
 public:
  virtual ~StepModel() = default;
  virtual std::string name() const = 0;
  virtual StepPhase phase() const = 0;

  // Adds this model's forces (and torques) to ctx.particles.force / torque.
  virtual void add_forces(StepContext& ctx) = 0;

  // True when add_forces may run on one thread inside the step loop's parallel region while the
  // other threads wait at a barrier: it has no OpenMP loops of its own and costs little beside
  // the contacts. A model that says false (the pore water, whose particle loops are parallel)
  // makes a multi-threaded run open its regions step by step.
  virtual bool runs_inside_parallel_region() const { return false; }

  // False when the coming add_forces call will add no force or torque (it may still update the
  // model's own state), so the step loop can skip the work meter's copies.
  virtual bool adds_forces_this_step() const { return true; }

  // Largest stiffness [N/m] this model couples to any single particle, for the stable time step
  // (which adds the models' values: several may act on one particle).
  virtual double added_stiffness(const ParticleArrays&) const { return 0.0; }
};

}  // namespace liqdem
