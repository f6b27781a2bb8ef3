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

}  // namespace liqdem
