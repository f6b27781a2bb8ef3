#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// Spatial order of the particles, so grains that touch sit close in memory whatever order they
// came in (LAMMPS sorts its atoms into bins for the same reason). The particles are binned into
// cubes of side `cell`, and the cubes are walked slab by slab across the longest non-periodic
// axis, then row by row across the next longest, so a thread's range of particles is a slab whose
// contacts reach only the next slab. Within a cube the current order stays (a stable sort).
// Returns new_to_old: new_to_old[k] is the present index of the particle that moves to k.
std::vector<std::uint32_t> spatial_order(const ParticleArrays& particles, const Domain& domain, double cell);

// old_to_new[new_to_old[k]] = k.
std::vector<std::uint32_t> inverse_order(std::span<const std::uint32_t> new_to_old);

// v[k] = old v[new_to_old[k]].
template <class T>
void apply_order(std::vector<T>& v, std::span<const std::uint32_t> new_to_old) {
  std::vector<T> moved(v.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) moved[k] = v[new_to_old[k]];
  v.swap(moved);
}

// Every per-particle array of `particles` (the id field follows, so ids stay with their grains).
void apply_order(ParticleArrays& particles, std::span<const std::uint32_t> new_to_old);

// The order that puts `particles` in ascending id, as a new_to_old permutation.
std::vector<std::uint32_t> id_order(const ParticleArrays& particles);

}  // namespace liqdem
