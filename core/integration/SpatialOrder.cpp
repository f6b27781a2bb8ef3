#include "core/integration/SpatialOrder.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace liqdem {

std::vector<std::uint32_t> spatial_order(const ParticleArrays& p, const Domain& d, double cell) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  if (!(cell > 0)) throw std::invalid_argument("spatial order: cell size must be > 0 m");
  Vec3 lo = p.position.front(), hi = lo;
  for (const Vec3& x : p.position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  // Slowest axis first: the longest non-periodic extent, so a periodic x never makes a slab's
  // contacts reach the far end of the order.
  std::array<int, 3> axes{0, 1, 2};
  const Vec3 extent = hi - lo;
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) {
    const bool pa = d.periodic_x && a == 0, pb = d.periodic_x && b == 0;
    if (pa != pb) return pb;
    return extent[a] > extent[b];
  });
  std::array<std::uint64_t, 3> cells{};
  for (int a = 0; a < 3; ++a) cells[a] = static_cast<std::uint64_t>(std::floor(extent[a] / cell)) + 1;
  auto coord = [&](const Vec3& x, int a) {
    const auto c = static_cast<std::uint64_t>(std::max(0.0, std::floor((x[a] - lo[a]) / cell)));
    return std::min(c, cells[a] - 1);
  };
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    key[i] = (coord(x, axes[0]) * cells[axes[1]] + coord(x, axes[1])) * cells[axes[2]] + coord(x, axes[2]);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

std::vector<std::uint32_t> inverse_order(std::span<const std::uint32_t> new_to_old) {
  std::vector<std::uint32_t> old_to_new(new_to_old.size());
  for (std::size_t k = 0; k < new_to_old.size(); ++k) old_to_new[new_to_old[k]] = static_cast<std::uint32_t>(k);
  return old_to_new;
}

void apply_order(ParticleArrays& p, std::span<const std::uint32_t> new_to_old) {
  if (new_to_old.size() != p.size())
    throw std::invalid_argument("particle order: " + std::to_string(new_to_old.size()) + " entries for " +
                                std::to_string(p.size()) + " particles");
  apply_order(p.position, new_to_old);
  apply_order(p.velocity, new_to_old);
  apply_order(p.angular_velocity, new_to_old);
  apply_order(p.force, new_to_old);
  apply_order(p.torque, new_to_old);
  apply_order(p.radius, new_to_old);
  apply_order(p.mass, new_to_old);
  apply_order(p.inv_mass, new_to_old);
  apply_order(p.inv_inertia, new_to_old);
  apply_order(p.type, new_to_old);
  apply_order(p.group, new_to_old);
  apply_order(p.id, new_to_old);
}

std::vector<std::uint32_t> id_order(const ParticleArrays& p) {
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return p.id[a] < p.id[b]; });
  return order;
}

}  // namespace liqdem
