#include "core/boundaries/PlaneWall.hpp"

#include <stdexcept>

namespace liqdem {

PlaneWall::PlaneWall(std::string wall_name, const Vec3& p, const Vec3& n)
    : name(std::move(wall_name)), point(p) {
  const double length = n.norm();
  if (!(length > 0)) throw std::invalid_argument("wall '" + name + "': normal must be non-zero");
  normal = n / length;
}

}  // namespace liqdem
