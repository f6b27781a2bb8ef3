#include "core/contact/NeighbourList.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liqdem {

NeighbourList::NeighbourList(double skin) : skin_(skin) {
  if (!(skin > 0)) throw std::invalid_argument("neighbour skin must be > 0 m");
}

namespace {

struct CellGrid {
  Vec3 origin;
  Vec3 inv_size;
  int n[3];

  int index(int cx, int cy, int cz) const { return (cz * n[1] + cy) * n[0] + cx; }
  int coord(const Vec3& x, int axis) const {
    const int c = static_cast<int>(std::floor((x[axis] - origin[axis]) * inv_size[axis]));
    return std::clamp(c, 0, n[axis] - 1);
  }
};

// Cells no smaller than the cut-off, so every listed pair sits in adjacent cells; the count is
// capped near the particle count so a sparse cloud (grains falling from a lattice) stays O(N).
CellGrid make_grid(const ParticleArrays& p, const Domain& d, double cutoff) {
  Vec3 lo = p.position.front(), hi = lo;
  for (const Vec3& x : p.position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (d.periodic_x) {
    lo.x() = d.lo.x();
    hi.x() = d.hi.x();
    if (d.length_x() < 3 * cutoff)
      throw std::invalid_argument(
          "domain: periodic x length " + std::to_string(d.length_x()) +
          " m is below 3 x the neighbour cut-off (2 x largest radius + skin = " +
          std::to_string(cutoff) + " m)");
  }
  CellGrid g{};
  g.origin = lo;
  const Vec3 extent = (hi - lo).cwiseMax(cutoff);
  Vec3 cell = Vec3::Constant(cutoff);
  // A periodic x direction keeps its cells (at least three); the others coarsen.
  const double max_cells = 2.0 * static_cast<double>(p.size()) + 27.0;
  auto cells_along = [&](int a) { return std::floor(extent[a] / cell[a]); };
  while ((extent.array() / cell.array()).floor().prod() > max_cells &&
         (!d.periodic_x || cells_along(1) > 1 || cells_along(2) > 1)) {
    if (!d.periodic_x) cell.x() *= 1.26;
    cell.y() *= 1.26;
    cell.z() *= 1.26;
  }
  for (int a = 0; a < 3; ++a) {
    g.n[a] = std::max(1, static_cast<int>(std::floor(extent[a] / cell[a])));
    g.inv_size[a] = g.n[a] / extent[a];
  }
  return g;
}

}  // namespace

void NeighbourList::build(ParticleArrays& p, const Domain& d, int threads) {
  const std::size_t n = p.size();
  for (Vec3& x : p.position) x.x() = d.wrap_x(x.x());

  // Keep the old list to carry shear history over.
  std::vector<std::uint32_t> old_first, old_neighbour;
  std::vector<Vec3> old_shear;
  old_first.swap(first);
  old_neighbour.swap(neighbour);
  old_shear.swap(shear);
  image.clear();
  first.assign(n + 1, 0);
  built_position_ = p.position;
  ++builds_;
  if (n == 0) return;

  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  const double cutoff = 2.0 * r_max + skin_;
  const CellGrid g = make_grid(p, d, cutoff);
  const int cells = g.n[0] * g.n[1] * g.n[2];

  // Counting sort of particles by cell.
  std::vector<int> cell_of(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    cell_of[i] = g.index(g.coord(x, 0), g.coord(x, 1), g.coord(x, 2));
    ++cell_start_[cell_of[i] + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_particle_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_particle_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Partners j > i of particle i, sorted ascending so that carrying history over is a merge.
  const double L = d.length_x();
  auto list_row = [&](std::size_t i, std::vector<std::uint32_t>& partners,
                      std::vector<std::int8_t>& images) {
    const Vec3& xi = p.position[i];
    const double ri = p.radius[i];
    const int cx = g.coord(xi, 0), cy = g.coord(xi, 1), cz = g.coord(xi, 2);
    const std::size_t begin = partners.size();
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= g.n[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= g.n[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          int x = cx + dx;
          std::int8_t img = 0;
          if (x < 0 || x >= g.n[0]) {
            if (!d.periodic_x) continue;
            img = x < 0 ? -1 : 1;
            x -= img * g.n[0];
          }
          const int c = g.index(x, y, z);
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const std::uint32_t j = cell_particle_[k];
            if (j <= i) continue;
            Vec3 dj = p.position[j] - xi;
            dj.x() += img * L;
            const double reach = ri + p.radius[j] + skin_;
            if (dj.squaredNorm() < reach * reach) {
              partners.push_back(j);
              images.push_back(img);
            }
          }
        }
      }
    }
    const std::size_t end = partners.size();
    for (std::size_t a = begin + 1; a < end; ++a) {
      for (std::size_t b = a; b > begin && partners[b - 1] > partners[b]; --b) {
        std::swap(partners[b - 1], partners[b]);
        std::swap(images[b - 1], images[b]);
      }
    }
  };

  // Rows are independent: each thread lists a contiguous block of particles, and the blocks are
  // joined in order, so the list is the same for any thread count.
  const int requested = static_cast<int>(std::clamp<std::size_t>(threads, 1, n));
  std::vector<std::vector<std::uint32_t>> block_partners(requested);
  std::vector<std::vector<std::int8_t>> block_images(requested);
  std::vector<std::size_t> block_offset(requested + 1, 0);
  const bool carry_history = old_first.size() == n + 1;
#pragma omp parallel num_threads(requested) if (requested > 1)
  {
    const int t = omp_get_thread_num(), blocks = omp_get_num_threads();
    const std::size_t i0 = n * t / blocks, i1 = n * (t + 1) / blocks;
    std::vector<std::uint32_t>& partners = block_partners[t];
    std::vector<std::int8_t>& images = block_images[t];
    const std::size_t expected = old_first.size() == n + 1 ? old_first[i1] - old_first[i0] : 0;
    partners.reserve(expected + (i1 - i0));
    images.reserve(expected + (i1 - i0));
    for (std::size_t i = i0; i < i1; ++i) {
      list_row(i, partners, images);
      first[i + 1] = static_cast<std::uint32_t>(partners.size());  // within the block, for now
    }
#pragma omp barrier
#pragma omp single
    {
      for (int b = 0; b < blocks; ++b) block_offset[b + 1] = block_offset[b] + block_partners[b].size();
      neighbour.resize(block_offset[blocks]);
      image.resize(block_offset[blocks]);
      shear.assign(block_offset[blocks], Vec3::Zero());
    }
    const std::size_t offset = block_offset[t];
    for (std::size_t i = i0; i < i1; ++i) first[i + 1] += static_cast<std::uint32_t>(offset);
    std::copy(partners.begin(), partners.end(), neighbour.begin() + offset);
    std::copy(images.begin(), images.end(), image.begin() + offset);
    if (carry_history) {
      for (std::size_t i = i0; i < i1; ++i) {
        std::uint32_t o = old_first[i];
        const std::uint32_t o_end = old_first[i + 1];
        const std::uint32_t row = i == i0 ? static_cast<std::uint32_t>(offset) : first[i];
        for (std::uint32_t k = row; k < first[i + 1] && o < o_end; ++k) {
          while (o < o_end && old_neighbour[o] < neighbour[k]) ++o;
          if (o < o_end && old_neighbour[o] == neighbour[k]) shear[k] = old_shear[o];
        }
      }
    }
  }
}

}  // namespace liqdem
