#include "core/water/CellGrid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liqdem {

CellGrid CellGrid::covering(const Domain& domain, double h, double rel_tol) {
  if (!(h > 0.0) || !std::isfinite(h)) {
    std::ostringstream msg;
    msg << "water cell_size must be a positive finite length, got " << h;
    throw std::invalid_argument(msg.str());
  }
  CellGrid grid;
  grid.lo = domain.lo;
  grid.h = h;
  grid.inv_h = 1.0 / h;
  grid.periodic_x = domain.periodic_x;
  const char* names[3] = {"x", "y", "z"};
  const Vec3 size = domain.size();
  for (int d = 0; d < 3; ++d) {
    const double cells = size[d] / h;
    const double rounded = std::round(cells);
    if (rounded < 1.0 || std::abs(cells - rounded) > rel_tol * std::max(1.0, rounded)) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "domain extent in " << names[d] << " (" << size[d] << " m) is not an integer multiple of the water "
          << "cell_size " << h << " m: ratio " << cells << " (tolerance " << rel_tol << " relative)";
      throw std::invalid_argument(msg.str());
    }
    grid.n[d] = static_cast<int>(rounded);
  }
  return grid;
}

}  // namespace liqdem
