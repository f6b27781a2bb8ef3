// The membrane's drape (MembraneSurface::drape) visits only the tiles within each grain's reach
// and passes over grains that cannot be outermost; the surface it gives must be the exhaustive
// one: each tile on the grain with the smallest (e_i + d^2 / (2 R), index) over all grains within
// reach, base and plate grains excluded. Random grains on periodic and walled sides, draped
// again after random moves (small ones, as between water steps, and grains thrown from the
// inside to the outside), against that brute force and against a surface draped once from
// scratch at the same positions: the same winners and the same outside volumes, exactly.
#include "core/water/MembraneSurface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace liqdem;

namespace {

// Per tile of both sides (the y = lo side's first, x fastest): the winning grain, or -1.
std::vector<long> exhaustive_winners(const CellGrid& cells, const ParticleArrays& p, double r_median, double d_max) {
  const int per_cell = static_cast<int>(std::ceil(cells.h / r_median - 1e-9));
  const double a = cells.h / per_cell;
  const int nx = cells.n[0] * per_cell, nz = cells.n[2] * per_cell;
  const double inv_2r = 0.5 / d_max;
  std::vector<long> winner(2 * static_cast<std::size_t>(nx) * nz, -1);
  for (int side = 0; side < 2; ++side) {
    const double in = side == 0 ? 1.0 : -1.0;
    const double boundary = side == 0 ? cells.lo.y() : cells.lo.y() + cells.n[1] * cells.h;
    for (int k = 0; k < nz; ++k)
      for (int tx = 0; tx < nx; ++tx) {
        double best = std::numeric_limits<double>::infinity();
        long& w = winner[(side * static_cast<std::size_t>(nz) + k) * nx + tx];
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p.type[i] == ParticleType::Base || p.type[i] == ParticleType::LoadingPlate) continue;
          const double e = in * (p.position[i].y() - boundary) - p.radius[i];
          const double gx = (p.position[i].x() - cells.lo.x()) / a - 0.5, gz = (p.position[i].z() - cells.lo.z()) / a - 0.5;
          for (int image = -1; image <= 1; ++image) {
            if (image != 0 && !cells.periodic_x) continue;
            const double dx = (tx + image * nx - gx) * a, dz = (k - gz) * a;
            const double d2 = dx * dx + dz * dz;
            if (d2 > d_max * d_max) continue;
            const double v = e + d2 * inv_2r;
            if (v < best) best = v, w = static_cast<long>(i);
          }
        }
      }
  }
  return winner;
}

std::vector<long> draped_winners(const MembraneSurface& s, std::size_t tiles_per_side) {
  std::vector<long> winner(2 * tiles_per_side, -1);
  for (const MembraneSurface::Rest& r : s.rests()) winner[(r.in > 0 ? 0 : tiles_per_side) + r.tile] = static_cast<long>(r.grain);
  return winner;
}

void expect_exhaustive_drape(bool periodic) {
  const double h = 0.005, r_median = 0.001, d_max = 0.003;
  const Domain domain{Vec3::Zero(), Vec3(4 * h, 3 * h, 6 * h), periodic};
  const CellGrid cells = CellGrid::covering(domain, h);
  std::mt19937 rng(periodic ? 11 : 12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ParticleArrays p;
  for (int i = 0; i < 700; ++i)
    p.add(Vec3(unit(rng) * 4 * h, unit(rng) * 3 * h, unit(rng) * 6 * h), 0.0007 + 0.0008 * unit(rng), 2650);
  for (std::size_t i = 0; i < p.size(); i += 17) p.type[i] = i % 2 ? ParticleType::Base : ParticleType::LoadingPlate;
  MembraneSurface warm(cells, cells.n[2], r_median, d_max);
  const std::size_t tiles_per_side = static_cast<std::size_t>(warm.side_area() / warm.tile_area() / 2 + 0.5);
  for (int drape = 0; drape < 12; ++drape) {
    warm.drape(p);
    MembraneSurface fresh(cells, cells.n[2], r_median, d_max);
    fresh.drape(p);
    ASSERT_EQ(fresh.unsupported_tiles(), 0u) << "the grains must cover every tile for the volumes to compare";
    EXPECT_EQ(draped_winners(warm, tiles_per_side), exhaustive_winners(cells, p, r_median, d_max)) << "drape " << drape;
    EXPECT_EQ(draped_winners(fresh, tiles_per_side), draped_winners(warm, tiles_per_side)) << "drape " << drape;
    EXPECT_EQ(fresh.outside(), warm.outside()) << "drape " << drape;
    // Moves of up to 0.05 mm each way, and every tenth grain (another tenth each drape) thrown
    // to just inside the y = lo side, the y = hi side or the middle, whichever it was.
    for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += 1e-4 * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    const double thrown_to[3] = {0.0, 3 * h, 1.5 * h};
    for (std::size_t i = drape % 10; i < p.size(); i += 10) {
      const int where = (drape + static_cast<int>(i)) % 3;
      p.position[i].y() = thrown_to[where] + (where == 0 ? 1.2 : where == 1 ? -1.2 : 0.0) * p.radius[i];
    }
  }
}

}  // namespace

TEST(MembraneDrape, IsTheExhaustiveSurfaceOnAPeriodicSide) { expect_exhaustive_drape(true); }

TEST(MembraneDrape, IsTheExhaustiveSurfaceBetweenWalls) { expect_exhaustive_drape(false); }
