#include "core/stages/TorsionSpecimen.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace liqdem {

namespace {

// With water, the plate level snaps to a face plane of the cell grid: sealed, that plane is the
// specimen's impermeable top cap, and the elements above it are the plate. The nearest plane to
// the requested level, or the next one down if that lies above the bed's surface.
int cap_plane(const CellGrid& cells, double level, double bed_top, const std::string& stage) {
  int plane = static_cast<int>(std::lround((level - cells.lo.z()) * cells.inv_h));
  if (cells.lo.z() + plane * cells.h >= bed_top) --plane;
  if (plane < 1 || plane > cells.n[2] - 1)
    throw std::invalid_argument("stage '" + stage + "': undrained shear seals the specimen at a face plane of the " +
                                std::to_string(cells.h) + " m cells below the bed's surface at " +
                                std::to_string(bed_top) + " m, and there is none above the base; use smaller cells");
  return plane;
}

}  // namespace

TorsionSpecimen type_torsion_specimen(Simulation& sim, const CellGrid* cells, const TorsionShearLoading& load,
                                      const std::string& stage) {
  const Domain& d = sim.domain();
  TorsionSpecimen s;
  s.base_z = d.lo.z();
  const std::vector<double>& radius = sim.particles().radius;
  const double d_max = 2 * *std::max_element(radius.begin(), radius.end());
  s.largest_diameter = d_max;
  const double packed_height = bed_surface_height(sim.particles(), s.base_z, 2 * d_max);
  TorsionTyping typing;
  typing.base_z = s.base_z;
  typing.plate_level = s.base_z + load.plate_level * packed_height;
  if (cells) {
    s.cap = cap_plane(*cells, typing.plate_level, s.base_z + packed_height, stage);
    typing.plate_level = cells->lo.z() + s.cap * cells->h;
  }
  typing.tolerance = load.touch_tolerance;
  s.typed = assign_torsion_types(sim.particles(), typing);
  // A plate that does not cover the specimen would push single grains into it.
  const double plate_cover = s.typed.plate.size() * d_max * d_max / (d.size().x() * d.size().y());
  if (plate_cover < 0.5)
    throw std::invalid_argument("stage '" + stage + "': only " + std::to_string(s.typed.plate.size()) +
                                " elements lie above the plate level, too few to cover the specimen; "
                                "lower plate_level (now " + std::to_string(load.plate_level) + ")");
  // Over a bare patch nothing holds the top down: between walls as with a membrane, the grains
  // under the plate flow out into it and the plate sinks without the specimen compacting.
  require_plate_over_every_patch(sim.particles(), d, s.typed.plate, 2 * d_max, "stage '" + stage + "'");
  s.plate_level = typing.plate_level;
  s.specimen_height = typing.plate_level - s.base_z;
  return s;
}

}  // namespace liqdem
