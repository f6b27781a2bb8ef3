#pragma once
#include <cstdint>
#include <vector>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"

namespace liqdem {

// Verlet half list (each pair once, i < j) built from a cell grid in O(N). A pair is listed when
// the gap between surfaces is below `skin`; the list stays valid until some particle has moved
// more than skin / 2 since the build. Each entry carries the contact's tangential spring
// (Cundall's incremental shear displacement), which survives rebuilds.
class NeighbourList {
 public:
  explicit NeighbourList(double skin);

  double skin() const { return skin_; }

  // Wraps periodic x positions into the domain, bins, lists pairs and carries the shear history
  // of every pair that stays listed, on up to `threads` OpenMP threads (the list does not depend
  // on their number). Throws if a periodic domain is too short for the cut-off.
  void build(ParticleArrays& particles, const Domain& domain, int threads = 1);

  // Largest squared displacement since the last build against the rebuild threshold.
  bool displacement_exceeds_skin(double max_displacement_squared) const {
    return max_displacement_squared > 0.25 * skin_ * skin_;
  }
  const std::vector<Vec3>& built_positions() const { return built_position_; }

  std::size_t pair_count() const { return neighbour.size(); }
  std::size_t builds() const { return builds_; }

  // CSR: the partners of particle i are neighbour[first[i] .. first[i+1]), sorted ascending;
  // image is the periodic x image of the partner (-1, 0, +1), so its position is
  // position[j] + image * Lx.
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> neighbour;
  std::vector<std::int8_t> image;
  std::vector<Vec3> shear;

 private:
  double skin_;
  std::size_t builds_ = 0;
  std::vector<Vec3> built_position_;
  std::vector<std::uint32_t> cell_start_, cell_particle_;
};

// Calls f(i, j, k, branch) for every listed pair whose spheres overlap: k is the pair's entry in
// the list, branch the vector from i's centre to j's periodic image (|branch| > 0).
template <class Visit>
void for_each_touching_pair(const NeighbourList& nl, const ParticleArrays& p, double period_x, Visit&& f) {
  for (std::size_t i = 0; i + 1 < nl.first.size(); ++i)
    for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
      const std::uint32_t j = nl.neighbour[k];
      Vec3 branch = p.position[j] - p.position[i];
      branch.x() += nl.image[k] * period_x;
      const double reach = p.radius[i] + p.radius[j], l2 = branch.squaredNorm();
      if (l2 < reach * reach && l2 > 0.0) f(i, std::size_t{j}, std::size_t{k}, branch);
    }
}

}  // namespace liqdem
