#pragma once
// A membrane over the specimen's y sides keeps the specimen's water in. The grid spans the
// domain's width, so without it the water between a side that moves in and the grid's y boundary
// stays in the specimen's cells: lateral volume change moves no water, as if the sides drained.
//
// The membrane is a surface draped over the grains: on a grid of square tiles over each y side
// (x along the domain, z from the base to the sealed plane, tile edge a <= the median radius,
// an integer number per cell edge), tile t at (x_t, z_t) lies at
//   y_t = min_i [ y_i - r_i + d_it^2 / (2 R) ]   on the y = lo side (max of y_i + r_i - d^2 / (2 R) on hi),
// d_it the (x, z) distance from grain i's centre, R = d_max the radius the membrane bridges the
// gaps between grains with, over the grains within d_max of the tile. Each tile rests on its
// winning grain. A minimum of functions continuous in the positions is continuous in them, so a
// new winner moves no water by winning: the surface has no jumps, whichever grains are outermost.
// The volume outside the specimen in a cell is exactly the tiles' prisms between the surface and
// the grid's y boundary (sum of a^2 times the depth inside the cell's y range), and the pore
// volume is what is left: h^3 - solid - outside. MembranePressure pushes each winning grain with
// (Pc - u) dV_outside / dx_i, the reciprocal of the volume its motion sweeps.
// The surface rests on every grain, the base's and the loading plate's too, as a laboratory
// membrane is sealed over the pedestal's and the cap's sides. The cells' solid counts every
// grain; a surface draped over the specimen's grains alone bridged behind the plate's grains in
// the row below the cap plane (and the base's in the lowest row), and their solid between it and
// the boundary was counted twice, as solid and as water outside. Along each tile's line the
// surface is outside every grain it rests over (d^2 / (2 R) <= r - sqrt(r^2 - d^2) for R >= r);
// what a grain still has outside it lies off the tiles' lines, where the flat prism of a tile
// cuts a sphere's cap, the tiling's own error.
#include <array>
#include <cstddef>
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"

namespace liqdem {

class MembraneSurface {
 public:
  // One tile's grain and how the outside volume answers its motion: dV_outside = a^2 (in dy
  // - (dx (x_t - x_i) + dz (z_t - z_i)) / R), in = +1 on the y = lo side, -1 on hi.
  struct Rest {
    std::size_t tile;
    std::size_t grain;
    std::size_t cell;  // the cell the surface is in over this tile
    double in;
    double dx, dz;     // x_t - x_i (periodic), z_t - z_i
  };

  // Tiles over the cell layers below z plane `top_plane` (the sealed cap, or n_z for the whole
  // grid); median_radius sets the tile, largest_diameter the bridging radius and reach.
  MembraneSurface(const CellGrid& grid, int top_plane, double median_radius, double largest_diameter);

  // The surface at the particles' positions (every grain, base and plate too) and the volume outside
  // it per cell. A tile no grain is within reach of keeps its last height and rests on none.
  void drape(const ParticleArrays& particles);

  const std::vector<double>& outside() const { return outside_; }  // per cell [m^3]
  double outside_total() const;
  const std::vector<Rest>& rests() const { return rests_; }
  double tile_area() const { return a_ * a_; }
  double bridge_radius() const { return bridge_; }
  // Area of both sides [m^2], and of the tiles that rest on a grain at the last drape.
  double side_area() const { return a_ * a_ * static_cast<double>(2 * nx_ * nz_); }
  double supported_area() const { return a_ * a_ * static_cast<double>(rests_.size()); }
  // Upper bound of the tile area one grain can carry: the tiles whose centres lie within reach.
  double max_area_per_grain() const;
  // The surface's mean depth in from each side's boundary over all its tiles [m]: outside
  // volume over tile area, so its change is the membrane's travel.
  double mean_depth(int side) const;

  // The grains' own outer surface, seen along each tile's line (parallel to y through the tile's
  // centre): the depth in from the side's boundary of the first sphere the line meets,
  // e_i + r_i - sqrt(r_i^2 - d_it^2), over the grains the surface rests on. It uses neither the
  // bridging radius nor the drape's winners, so its change is an independent measure of how far
  // the side moved in. Per tile, both sides (the y = lo side's first, x fastest); infinity where
  // the line meets no grain.
  std::vector<double> grain_surface(const ParticleArrays& particles) const;
  // Tiles resting on no grain at the last drape.
  std::size_t unsupported_tiles() const { return static_cast<std::size_t>(2 * nx_ * nz_) - rests_.size(); }

 private:
  void drape_side(const ParticleArrays& particles, int side);
  // Grain i's outer extent's depth in from `side`'s boundary, e_i = in (y_i - boundary) - r_i.
  double outer_depth(const ParticleArrays& particles, std::size_t i, int side) const;
  // Grain i's (x, z) in tile units, tile (tx, k)'s centre at (tx, k).
  std::array<double, 2> tile_coordinates(const ParticleArrays& particles, std::size_t i) const;
  // Calls visit(tile, d^2) for every tile of a side whose centre lies within reach of the point
  // (gx, gz) in tile units, row by row over the reach's disc (a tile again for each periodic image).
  template <class Visit>
  void for_tiles_near(double gx, double gz, Visit&& visit) const;
  // The largest depth offered so far (best_) over the cell columns a disc of reach around (gx, gz) touches.
  double bound_near(double gx, double gz) const;

  CellGrid grid_;
  int nx_, nz_;           // tiles along x and z on each side
  int per_cell_;          // tiles per cell edge
  double a_;              // tile edge [m]
  double bridge_, reach_; // R and the reach [m]
  std::vector<double> height_[2];  // per side, per tile (x fastest): the surface's depth in from the side's boundary [m]
  std::vector<long> winner_[2];    // per side, per tile: grain, or -1
  std::vector<double> best_;       // a drape's scratch, per tile: the smallest depth offered so far [m]
  std::vector<double> bound_;      // a drape's scratch, per cell column (x, z): the largest best_ in it [m]
  std::vector<std::size_t> last_winners_;  // a drape's scratch: the side's winners at the last drape
  std::vector<char> offered_;      // a drape's scratch, per grain: offered in the first pass
  std::vector<double> outside_;
  std::vector<Rest> rests_;
};

}  // namespace liqdem
