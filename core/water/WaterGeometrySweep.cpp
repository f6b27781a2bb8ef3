#include "core/water/WaterGeometrySweep.hpp"

#include <algorithm>
#include <numbers>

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

void sweep_water_geometry(const CellGrid& grid, const ParticleArrays& particles, const std::vector<Vec3>& velocity,
                          double dt, bool with_flux, WaterGeometry& geometry, int threads) {
  const std::size_t n = particles.size();
  ParticleCellShares& shares = geometry.shares;
  SolidFaceFlux& flux = geometry.flux;
  shares.offset.assign(n + 1, 0);
  geometry.cell_solid.assign(grid.cell_count(), 0.0);
  if (with_flux)
    for (auto* v : {&flux.low_area, &flux.low_flux, &flux.high_boundary_area, &flux.high_boundary_flux})
      v->assign(grid.cell_count(), Vec3::Zero());
  threads = std::max(threads, 1);
  // One thread sums straight into the cells and faces, in particle order as the join below does.
  const bool direct = threads == 1;
  std::vector<Part*> parts(static_cast<std::size_t>(threads), nullptr);
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    static thread_local Part part;
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    part.cell.clear();
    part.volume.clear();
    part.sections.clear();
    const auto add_share = [&](std::size_t cell, double v) {
      part.cell.push_back(cell);
      part.volume.push_back(v);
      if (direct) geometry.cell_solid[cell] += v;
    };
    for (std::size_t p = n * t / T; p < n * (t + 1) / T; ++p) {
      const std::size_t before = part.cell.size();
      const double r = particles.radius[p];
      const Vec3& v = velocity[p];
      // Inside one cell at the step's end with room for the half-step back (plus 1e-9 h, far
      // above round-off): one share, its whole volume, and no sections at the mid-step position
      // either. This is what the general calls below give such a sphere.
      std::size_t home;
      const Vec3 margin = with_flux ? Vec3((0.5 * dt) * v.cwiseAbs() + Vec3::Constant(1e-9 * grid.h)) : Vec3::Zero();
      if (detail::lies_inside_one_cell(grid, particles.position[p], r, margin, home)) {
        add_share(home, 4.0 / 3.0 * std::numbers::pi * r * r * r);
      } else {
        for_each_cell_share(grid, particles.position[p], r, add_share);
        if (with_flux)
          for_each_face_section(grid, particles.position[p] - 0.5 * dt * v, r,
                                [&](int axis, std::size_t cell, bool high_boundary, double area) {
                                  if (!direct) {
                                    part.sections.push_back({cell, axis, high_boundary, area, area * v[axis]});
                                    return;
                                  }
                                  (high_boundary ? flux.high_boundary_area : flux.low_area)[cell][axis] += area;
                                  (high_boundary ? flux.high_boundary_flux : flux.low_flux)[cell][axis] += area * v[axis];
                                });
      }
      shares.offset[p + 1] = part.cell.size() - before;
    }
    parts[t] = &part;
  }
  for (std::size_t p = 0; p < n; ++p) shares.offset[p + 1] += shares.offset[p];
  if (direct) {  // its lists become the shares (a swap, no copy; both keep their storage)
    shares.cell.swap(parts[0]->cell);
    shares.volume.swap(parts[0]->volume);
    return;
  }
  shares.cell.clear();
  shares.volume.clear();
  for (const Part* part : parts)
    if (part) {
      shares.cell.insert(shares.cell.end(), part->cell.begin(), part->cell.end());
      shares.volume.insert(shares.volume.end(), part->volume.begin(), part->volume.end());
    }
  for (std::size_t e = 0; e < shares.cell.size(); ++e) geometry.cell_solid[shares.cell[e]] += shares.volume[e];
  for (const Part* part : parts)
    if (part)
      for (const Section& s : part->sections) {
        (s.high_boundary ? flux.high_boundary_area : flux.low_area)[s.cell][s.axis] += s.area;
        (s.high_boundary ? flux.high_boundary_flux : flux.low_flux)[s.cell][s.axis] += s.flux;
      }
}

}  // namespace liqdem
