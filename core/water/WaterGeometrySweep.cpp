#include "core/water/WaterGeometrySweep.hpp"

#include <algorithm>

#include <omp.h>

namespace liqdem {
namespace {

struct Section {
  std::size_t cell;
  int axis;
  bool high_boundary;
  double area, flux;
};

// One thread's shares and sections, kept from step to step (thread-local) for their storage.
struct Part {
  std::vector<std::size_t> cell;
  std::vector<double> volume;
  std::vector<Section> sections;
};

}  // namespace

void sweep_water_geometry(const CellGrid& grid, const ParticleArrays& particles, double dt, bool with_flux,
                          WaterGeometry& geometry, int threads) {
  const std::size_t n = particles.size();
  ParticleCellShares& shares = geometry.shares;
  shares.offset.assign(n + 1, 0);
  threads = std::max(threads, 1);
  std::vector<Part*> parts(static_cast<std::size_t>(threads), nullptr);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    static thread_local Part part;
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    part.cell.clear();
    part.volume.clear();
    part.sections.clear();
    for (std::size_t p = n * t / T; p < n * (t + 1) / T; ++p) {
      const std::size_t before = part.cell.size();
      const double r = particles.radius[p];
      for_each_cell_share(grid, particles.position[p], r, [&](std::size_t cell, double v) {
        part.cell.push_back(cell);
        part.volume.push_back(v);
      });
      shares.offset[p + 1] = part.cell.size() - before;
      if (!with_flux) continue;
      const Vec3& v = particles.velocity[p];
      for_each_face_section(grid, particles.position[p] - 0.5 * dt * v, r,
                            [&](int axis, std::size_t cell, bool high_boundary, double area) {
                              part.sections.push_back({cell, axis, high_boundary, area, area * v[axis]});
                            });
    }
    parts[t] = &part;
  }
  for (std::size_t p = 0; p < n; ++p) shares.offset[p + 1] += shares.offset[p];
  // One thread: its lists become the shares (a swap, no copy; both keep their storage).
  if (threads == 1 && parts[0]) {
    shares.cell.swap(parts[0]->cell);
    shares.volume.swap(parts[0]->volume);
  } else {
    shares.cell.clear();
    shares.volume.clear();
    for (const Part* part : parts)
      if (part) {
        shares.cell.insert(shares.cell.end(), part->cell.begin(), part->cell.end());
        shares.volume.insert(shares.volume.end(), part->volume.begin(), part->volume.end());
      }
  }
  geometry.cell_solid.assign(grid.cell_count(), 0.0);
  for (std::size_t e = 0; e < shares.cell.size(); ++e) geometry.cell_solid[shares.cell[e]] += shares.volume[e];
  if (!with_flux) return;
  SolidFaceFlux& flux = geometry.flux;
  for (auto* v : {&flux.low_area, &flux.low_flux, &flux.high_boundary_area, &flux.high_boundary_flux})
    v->assign(grid.cell_count(), Vec3::Zero());
  for (const Part* part : parts)
    if (part)
      for (const Section& s : part->sections) {
        (s.high_boundary ? flux.high_boundary_area : flux.low_area)[s.cell][s.axis] += s.area;
        (s.high_boundary ? flux.high_boundary_flux : flux.low_flux)[s.cell][s.axis] += s.flux;
      }
}

}  // namespace liqdem
