#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "core/geometry/Domain.hpp"

namespace liqdem {

// The cubic cells (edge h) that tile a Domain. Cell (i, j, k) counts from the domain's lo corner
// along x, y, z (0-based); its flat index is i + nx * (j + ny * k), so x runs fastest.
struct CellGrid {
  Vec3 lo = Vec3::Zero();
  double h = 1.0;
  double inv_h = 1.0;  // 1 / h, set together with h by covering(); the per-particle loops multiply
  std::array<int, 3> n{1, 1, 1};
  bool periodic_x = false;

  // Throws std::invalid_argument naming the extent that is not an integer multiple of h
  // (relative tolerance rel_tol of h) or a non-positive h.
  static CellGrid covering(const Domain& domain, double h, double rel_tol = 1e-9);

  std::size_t cell_count() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  double cell_volume() const { return h * h * h; }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n[0]) * (j + static_cast<std::size_t>(n[1]) * k);
  }
  std::array<int, 3> ijk(std::size_t cell) const {
    const int i = static_cast<int>(cell % n[0]);
    const std::size_t rest = cell / n[0];
    return {i, static_cast<int>(rest % n[1]), static_cast<int>(rest / n[1])};
  }
  Vec3 centre(std::size_t cell) const {
    const auto c = ijk(cell);
    return lo + h * Vec3(c[0] + 0.5, c[1] + 0.5, c[2] + 0.5);
  }
  bool is_periodic(int axis) const { return axis == 0 && periodic_x; }
  // The cell holding point x; a point outside the grid maps to the nearest boundary cell.
  std::size_t cell_containing(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int d = 0; d < 3; ++d) c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lo[d]) * inv_h)), 0, n[d] - 1);
    return index(c[0], c[1], c[2]);
  }
};

}  // namespace liqdem
