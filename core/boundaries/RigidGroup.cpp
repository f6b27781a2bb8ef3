#include "core/boundaries/RigidGroup.hpp"

namespace liqdem {

RigidGroup RigidGroup::fixed(std::string name, std::vector<std::uint32_t> members) {
  RigidGroup g;
  g.name = std::move(name);
  g.members = std::move(members);
  for (auto& v : g.prescribed_velocity) v = [](double) { return 0.0; };
  return g;
}

}  // namespace liqdem
