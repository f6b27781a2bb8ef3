#include "core/stages/ElementTyping.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace liqdem {

TypedElements assign_torsion_types(ParticleArrays& p, const TorsionTyping& t) {
  TypedElements out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double r = p.radius[i];
    const double reach = r * (1.0 + t.tolerance);
    const auto idx = static_cast<std::uint32_t>(i);
    p.type[i] = ParticleType::Free;
    if (x.z() - t.base_z <= reach) {
      p.type[i] = ParticleType::Base;
      out.base.push_back(idx);
    } else if (x.z() > t.plate_level) {
      p.type[i] = ParticleType::LoadingPlate;
      out.plate.push_back(idx);
    }
  }
  if (out.base.empty()) throw std::invalid_argument("torsion typing: no element touches the base wall");
  if (out.plate.empty())
    throw std::invalid_argument("torsion typing: no element lies above the plate level; lower plate_level");
  return out;
}

double bed_surface_height(const ParticleArrays& p, double base_z, double bin) {
  std::map<std::pair<long, long>, double> top;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::pair<long, long> column{std::lround(std::floor(p.position[i].x() / bin)),
                                       std::lround(std::floor(p.position[i].y() / bin))};
    const double z = p.position[i].z() + p.radius[i];
    auto [it, fresh] = top.emplace(column, z);
    if (!fresh) it->second = std::max(it->second, z);
  }
  std::vector<double> heights;
  for (const auto& [column, z] : top) heights.push_back(z);
  if (heights.empty()) return 0.0;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  return heights[heights.size() / 2] - base_z;
}

double bed_height(const ParticleArrays& p, double base_z) {
  double top = base_z;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
  return top - base_z;
}

void require_plate_over_every_patch(const ParticleArrays& p, const Domain& d, const std::vector<std::uint32_t>& plate,
                                    double patch, const std::string& context) {
  const int nx = std::max(1, static_cast<int>(d.size().x() / patch));
  const int ny = std::max(1, static_cast<int>(d.size().y() / patch));
  std::vector<char> covered(static_cast<std::size_t>(nx) * ny, 0);
  for (std::uint32_t i : plate) {
    const int a = std::clamp(static_cast<int>((p.position[i].x() - d.lo.x()) / d.size().x() * nx), 0, nx - 1);
    const int b = std::clamp(static_cast<int>((p.position[i].y() - d.lo.y()) / d.size().y() * ny), 0, ny - 1);
    covered[static_cast<std::size_t>(b) * nx + a] = 1;
  }
  const auto bare = std::count(covered.begin(), covered.end(), 0);
  if (bare == 0) return;
  const auto first = static_cast<int>(std::find(covered.begin(), covered.end(), 0) - covered.begin());
  const double x = d.lo.x() + (first % nx + 0.5) * d.size().x() / nx, y = d.lo.y() + (first / nx + 0.5) * d.size().y() / ny;
  throw std::invalid_argument(context + ": the loading plate leaves " + std::to_string(bare) + " of " +
                              std::to_string(covered.size()) + " patches of the specimen's top uncovered (the first at x = " +
                              std::to_string(x) + " m, y = " + std::to_string(y) +
                              " m); the plate's load (and a membrane's cell pressure) would squeeze the grains under it "
                              "up there. "
                              "Level the packing (the lattice across the whole width, or less friction while packing) "
                              "or lower plate_level");
}

}  // namespace liqdem
