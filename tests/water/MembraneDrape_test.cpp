// The membrane's drape (MembraneSurface::drape) visits only the tiles within each grain's reach
// and passes over grains that cannot be outermost; the surface it gives must be the exhaustive
// one: each tile on the grain with the smallest (e_i + d^2 / (2 R), index) over all grains within
// reach, base and plate grains included (some are typed so, which must change nothing). Random grains on periodic and walled sides, draped
// again after random moves (small ones, as between water steps, and grains thrown from the
// inside to the outside), against that brute force and against a surface draped once from
// scratch at the same positions: the same winners and the same outside volumes, exactly.
#include "core/water/MembraneSurface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "core/water/MembranePressure.hpp"
#include "core/water/PoreWaterGrid.hpp"

using namespace liqdem;

namespace {

// Per tile of both sides (the y = lo side's first, x fastest) below the top plane: the winning
// grain, or -1.
std::vector<long> exhaustive_winners(const CellGrid& cells, int top_plane, const ParticleArrays& p, double r_median,
                                     double d_max) {
  const int per_cell = static_cast<int>(std::ceil(cells.h / r_median - 1e-9));
  const double a = cells.h / per_cell;
  const int nx = cells.n[0] * per_cell, nz = top_plane * per_cell;
  const int images = cells.periodic_x ? static_cast<int>(std::ceil(d_max / (nx * a))) + 1 : 0;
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
          const double e = in * (p.position[i].y() - boundary) - p.radius[i];
          const double gx = (p.position[i].x() - cells.lo.x()) / a - 0.5, gz = (p.position[i].z() - cells.lo.z()) / a - 0.5;
          for (int image = -images; image <= images; ++image) {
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
    EXPECT_EQ(draped_winners(warm, tiles_per_side), exhaustive_winners(cells, cells.n[2], p, r_median, d_max)) << "drape " << drape;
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

// The cases a dense random bed never reaches, where a wrong bound or tile range would show:
// sparse grains (tiles no grain reaches: a bound of +inf), exact lattices (ties, decided by the
// grain index; lattice points on tile edges, d^2 exactly the reach), grains outside the grid in x
// and above the top plane, a reach wider than the periodic side, reaches of 2-8 median radii and
// one of 150 (where the tile range's widening must grow with the reach), 1-4 columns of cells, and
// grains moved, thrown and swapped in index between drapes. Each drape against the brute force.
TEST(MembraneDrape, IsTheExhaustiveSurfaceOnSparseLatticeAndSeamBeds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 0.005;
  for (int c = 0; c < 200; ++c) {
    const int nx = 1 + c % 4, ny = 2 + c % 3, nz = 2 + (c / 4) % 4, top_plane = 1 + c % nz;
    const bool periodic = c % 2;
    const double r_median = std::vector<double>{0.001, 0.0013, 0.0025, 0.0006}[(c / 2) % 4];
    const double d_max = (c == 199 ? 150.0 : std::vector<double>{2.0, 3.2, 5.0, 8.0}[(c / 8) % 4]) * r_median;
    const CellGrid cells = CellGrid::covering(Domain{Vec3::Zero(), Vec3(nx * h, ny * h, nz * h), periodic}, h);
    const int bed = (c / 32) % 3;  // sparse random, lattice, dense random
    ParticleArrays p;
    for (int i = 0, n = bed == 0 ? 5 + c % 20 : bed == 2 ? 200 : 0; i < n; ++i)
      p.add(Vec3((1.4 * unit(rng) - 0.2) * nx * h, unit(rng) * ny * h, (1.2 * unit(rng) - 0.1) * nz * h),
            r_median * (0.6 + 0.8 * unit(rng)), 2650);
    if (bed == 1) {
      const double pitch = std::vector<double>{r_median, 2 * r_median, h / 2, h / 3}[c % 4];
      for (double x = 0; x < nx * h - 1e-12; x += pitch)
        for (double z = 0; z < nz * h; z += pitch)
          for (double y : {0.0, r_median, ny * h - r_median, ny * h}) p.add(Vec3(x, y, z), r_median, 2650);
    }
    for (std::size_t i = 0; i < p.size(); i += 7) p.type[i] = i % 2 ? ParticleType::Base : ParticleType::LoadingPlate;
    MembraneSurface surface(cells, top_plane, r_median, d_max);
    const std::size_t tiles_per_side = static_cast<std::size_t>(surface.side_area() / surface.tile_area() / 2 + 0.5);
    for (int drape = 0; drape < 8; ++drape) {
      surface.drape(p);
      ASSERT_EQ(draped_winners(surface, tiles_per_side), exhaustive_winners(cells, top_plane, p, r_median, d_max))
          << "case " << c << ", drape " << drape;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (bed == 1 && drape % 2 == 0) continue;  // the lattice keeps its ties on every other drape
        p.position[i] += (drape % 3 == 2 ? 5e-3 : 2e-4) * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      }
      if (drape % 2)  // the last drape's winners now name other grains
        for (std::size_t i = 0, j = p.size() - 1; i < j; i += 3, j = p.size() - 1 - i) {
          std::swap(p.position[i], p.position[j]);
          std::swap(p.radius[i], p.radius[j]);
          std::swap(p.type[i], p.type[j]);
        }
    }
  }
}


namespace {

// Of the points of a 16^3 sample of the cell, the share inside a grain and outside the surface
// at the same time: counted twice by pore = h^3 - solid - outside. The surface's depth per tile
// comes from its rests (D_t = e_i + d^2 / (2 R) of the winning grain); a tile on no grain keeps
// its depth 0 here, as a fresh surface does.
// `resting` holds the grains the surface was draped over, `p` those whose solid counts.
double sampled_overlap(const CellGrid& cells, const MembraneSurface& s, const ParticleArrays& resting,
                       const ParticleArrays& p, std::size_t cell) {
  const double a = std::sqrt(s.tile_area()), R = s.bridge_radius();
  const int nx = static_cast<int>(std::lround(cells.n[0] * cells.h / a));
  const std::size_t tiles = static_cast<std::size_t>(std::lround(s.side_area() / s.tile_area() / 2));
  std::vector<double> depth(2 * tiles, 0.0);
  for (const MembraneSurface::Rest& r : s.rests()) {
    const std::size_t g = r.grain;
    const double boundary = r.in > 0 ? cells.lo.y() : cells.lo.y() + cells.n[1] * cells.h;
    depth[(r.in > 0 ? 0 : tiles) + r.tile] =
        r.in * (resting.position[g].y() - boundary) - resting.radius[g] + (r.dx * r.dx + r.dz * r.dz) / (2 * R);
  }
  const auto c = cells.ijk(cell);
  constexpr int n = 16;
  long both = 0;
  for (int u = 0; u < n; ++u)
    for (int v = 0; v < n; ++v)
      for (int w = 0; w < n; ++w) {
        const Vec3 x = cells.lo + cells.h * Vec3(c[0] + (u + 0.5) / n, c[1] + (v + 0.5) / n, c[2] + (w + 0.5) / n);
        const int tx = static_cast<int>((x.x() - cells.lo.x()) / a), k = static_cast<int>((x.z() - cells.lo.z()) / a);
        const std::size_t t = static_cast<std::size_t>(k) * nx + tx;
        const double from_lo = x.y() - cells.lo.y(), from_hi = cells.lo.y() + cells.n[1] * cells.h - x.y();
        const bool outside = (t < tiles && from_lo < depth[t]) || (t < tiles && from_hi < depth[tiles + t]);
        if (!outside) continue;
        for (std::size_t i = 0; i < p.size(); ++i)
          if ((x - p.position[i]).squaredNorm() < p.radius[i] * p.radius[i]) {
            ++both;
            break;
          }
      }
  return static_cast<double>(both) / (n * n * n);
}

}  // namespace

// The water outside the membrane and the cells' solid must not overlap. A bed built as a failed
// start leaves it (docs/liquefaction.md, "A membrane may move through a whole cell"): the plate's
// grains (type 2) fill the row of cells below the cap plane at both sides and the base's grains
// (type 1) the lowest row, while the specimen's own grains there lie only in the middle, 6 mm in
// from each side. A surface draped over the specimen's grains alone bridges behind the plate's
// and the base's: in those cells solid plus outside exceeds the cell (the old membrane; checked
// here with the same class on the bed without its plate and base, the trap must spring). Draped
// over every grain, the surface rests on the plate and the base as a membrane sealed over the
// cap's and the pedestal's sides: in every cell solid + outside <= the cell volume, and the
// solid left outside the surface is the tiling's own error (a tile's flat prism cutting the
// caps of spheres off the tile's line), measured on 16^3 points a cell.
TEST(MembraneDrape, ThePlatesAndTheBasesGrainsAreNotCountedTwice) {
  const double h = 0.005, r = 0.001, d_max = 2 * r;
  const int cap = 3;
  const Domain domain{Vec3::Zero(), Vec3(4 * h, 3 * h, 4 * h), true};
  WaterParameters w;
  w.bulk_modulus = 2.2e8;
  w.permeability = 0.0;
  w.unit_weight = 9810;
  // A 2r simple-cubic lattice, 10 grains along x, 7 across y (centres 1..13 mm), 9 up z (1..17 mm).
  ParticleArrays p, specimen_only;
  for (int k = 0; k < 9; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 10; ++i) {
        const double y = (2 * j + 1) * r, z = (2 * k + 1) * r;
        const bool middle = j == 3;  // y = 7 mm
        ParticleType type = ParticleType::Free;
        if (k == 0) type = ParticleType::Base;
        else if (k >= 5 && (!middle || k >= 7)) type = ParticleType::LoadingPlate;
        else if (k <= 3 && !middle) continue;  // no specimen grain by the sides above the base
        p.add(Vec3((2 * i + 1) * r, y, z), r, 2650);
        p.type.back() = type;
        if (type == ParticleType::Free) specimen_only.add(p.position.back(), r, 2650);
      }
  PoreWaterGrid grid(domain, h, w);
  grid.reset_pore_volume(p);
  const CellGrid& cells = grid.cells();
  const double V = cells.cell_volume();

  MembraneSurface old_surface(cells, cap, r, d_max);
  old_surface.drape(specimen_only);
  double worst_old = 0;
  for (std::size_t c = 0; c < cells.cell_count(); ++c)
    worst_old = std::max(worst_old, (grid.solid_volume(c) + old_surface.outside()[c]) / V);
  ASSERT_GT(worst_old, 1.0) << "the bed must be the trap: over the specimen's grains alone, solid + outside exceeds a cell";

  grid.enclose_in_membrane(p, cap, r, d_max);
  const MembraneSurface& s = *grid.membrane();
  double worst = 0, overlap_old = 0, overlap = 0;
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    const auto ijk = cells.ijk(c);
    EXPECT_LE(grid.solid_volume(c) + s.outside()[c], V) << "cell " << ijk[0] << ", " << ijk[1] << ", " << ijk[2];
    worst = std::max(worst, (grid.solid_volume(c) + s.outside()[c]) / V);
    if (ijk[2] >= cap || (ijk[1] != 0 && ijk[1] != cells.n[1] - 1)) continue;
    overlap = std::max(overlap, sampled_overlap(cells, s, p, p, c));
    overlap_old = std::max(overlap_old, sampled_overlap(cells, old_surface, specimen_only, p, c));
  }
  std::printf("solid + outside over the cell, at most: %.4f over the specimen's grains alone, %.4f over every grain; "
              "solid outside the surface, at most %.4f and %.4f of a cell\n", worst_old, worst, overlap_old, overlap);
  EXPECT_GT(overlap_old, 0.1);
  // What is left is the tiling's error, which every grain at the sides has: a tile's depth is the
  // surface's at its centre, and off that line a sphere's outer cap can lie up to
  // d^2 / (2 R) - (r - sqrt(r^2 - rho^2)) outside it (rho its distance from the point). Here every
  // grain at a side touches the boundary with its centre on a tile's corner (d = a / sqrt 2,
  // 0.125 mm of sag over the 1 mm tiles), the worst alignment: 0.009 of a cell measured.
  EXPECT_LT(overlap, 0.02);

  // The membrane's forces on the plate's grains go to its group; plate_force() is their sum, the
  // part of the plate's member force the stage leaves out of sigma_v and tau.
  MembranePressure membrane(grid);
  membrane.set_cell_pressure(2e4);
  for (auto& f : p.force) f.setZero();
  StepContext ctx{p, domain, Vec3::Zero(), 0.0, 1e-5, 1};
  membrane.add_forces(ctx);
  Vec3 on_plate = Vec3::Zero();
  double inward_lo = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.type[i] != ParticleType::LoadingPlate) continue;
    on_plate += p.force[i];
    if (p.position[i].y() < 1.5 * h) inward_lo += p.force[i].y();
  }
  EXPECT_GT(inward_lo, 0.0) << "the plate's grains at the y = lo side carry the membrane there";
  EXPECT_NEAR((membrane.plate_force() - on_plate).norm(), 0.0, 1e-12 * inward_lo);
}
