#include "core/specimen/MechanicalCoordination.hpp"

#include <limits>

namespace liqdem {

GrainContacts touching_grains(const ParticleArrays& p, const NeighbourList& list, double period_x) {
  GrainContacts c;
  for_each_touching_pair(list, p, period_x, [&](std::size_t i, std::size_t j, std::size_t, const Vec3& branch) {
    c.i.push_back(static_cast<std::uint32_t>(i));
    c.j.push_back(static_cast<std::uint32_t>(j));
    c.normal.push_back(branch.normalized());
  });
  return c;
}

std::vector<char> load_bearing_grains(std::size_t grains, const GrainContacts& c) {
  std::vector<int> count(grains, 0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    ++count[c.i[k]];
    ++count[c.j[k]];
  }
  std::vector<char> kept(grains, 1);
  // Each pass removes the grains below 2 contacts; their partners may drop below 2 in turn.
  for (bool removed = true; removed;) {
    removed = false;
    std::vector<char> drop(grains, 0);
    for (std::size_t g = 0; g < grains; ++g)
      if (kept[g] && count[g] < 2) drop[g] = 1;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.i[k], b = c.j[k];
      if (!kept[a] || !kept[b] || !(drop[a] || drop[b])) continue;
      --count[a];
      --count[b];
    }
    for (std::size_t g = 0; g < grains; ++g)
      if (drop[g]) {
        kept[g] = 0;
        removed = true;
      }
  }
  return kept;
}

double mechanical_coordination_number(const GrainContacts& c, const std::vector<char>& load_bearing,
                                      const std::vector<char>& counted) {
  double ends = 0, grains = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::uint32_t a = c.i[k], b = c.j[k];
    if (!load_bearing[a] || !load_bearing[b]) continue;
    ends += counted[a] + counted[b];
  }
  for (std::size_t g = 0; g < load_bearing.size(); ++g) grains += load_bearing[g] && counted[g];
  return grains > 0 ? ends / grains : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace liqdem
