#include "core/water/PoreWaterCoupling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/water/CouplingInterval.hpp"

namespace liqdem {

PoreWaterCoupling::PoreWaterCoupling(PoreWaterGrid grid, const PoreWaterCouplingOptions& options)
    : grid_(std::move(grid)), options_(options) {}

void PoreWaterCoupling::add_forces(StepContext& ctx) {
  ParticleArrays& particles = ctx.particles;
  grid_.set_threads(ctx.threads);
  if (!grid_.has_pore_volume()) {
    grid_.reset_pore_volume(particles);
    add_water_force(ctx, 1.0);
    return;
  }
  if (interval_ == 0) interval_ = choose_interval(particles, ctx.dt);
  if (interval_ == 1 && pending_steps_ == 0) {
    // Over one step the mean velocity is the half-step velocity itself: the same bits as the
    // sums below give, without their three passes over the particles every step.
    grid_.advance(particles, ctx.dt);
    add_water_force(ctx, 1.0);
    return;
  }
  if (pending_steps_ == 0) {
    velocity_sum_.assign(particles.size(), Vec3::Zero());
  } else if (velocity_sum_.size() != particles.size()) {
    throw std::logic_error("pore water: the particle count changed within a coupling interval");
  }
  for (std::size_t p = 0; p < particles.size(); ++p) velocity_sum_[p] += particles.velocity[p];
  ++pending_steps_;
  pending_time_ += ctx.dt;
  if (pending_steps_ < interval_) return;
  const double steps = pending_time_ / ctx.dt;
  advance_over_interval(particles);
  add_water_force(ctx, steps);
}

void PoreWaterCoupling::set_coupling_interval(int steps) {
  if (steps < 0) throw std::invalid_argument("water coupling interval must be >= 0 steps (0: automatic), got " +
                                             std::to_string(steps));
  requested_interval_ = steps;
  interval_ = 0;
}

void PoreWaterCoupling::close_interval(const ParticleArrays& particles) {
  if (pending_steps_ > 0) advance_over_interval(particles);
  interval_ = 0;
}

// Each grain's mean velocity over the interval is its displacement over the interval's length:
// every drift moves it by dt times the velocity summed here.
void PoreWaterCoupling::advance_over_interval(const ParticleArrays& particles) {
  for (Vec3& v : velocity_sum_) v /= static_cast<double>(pending_steps_);
  grid_.advance(particles, velocity_sum_, pending_time_);
  pending_steps_ = 0;
  pending_time_ = 0.0;
}

int PoreWaterCoupling::choose_interval(const ParticleArrays& particles, double dt) const {
  const double omega = undrained_frequency(particles);
  if (requested_interval_ > 0) {
    check_coupling_interval(requested_interval_, omega, dt, "water.coupling_interval");
    return requested_interval_;
  }
  // An explicit water step over the interval keeps half its sub-steps in reserve, for pore
  // volumes that shrink (and so lower the stable step) during the stage.
  const double span = grid_.update() == WaterUpdate::Explicit
                          ? 0.5 * grid_.max_explicit_substeps() * grid_.explicit_stable_time_step()
                          : std::numeric_limits<double>::infinity();
  return automatic_coupling_interval(omega, dt, span);
}

double PoreWaterCoupling::undrained_frequency(const ParticleArrays& particles) const {
  double min_mass = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < particles.size(); ++p)
    if (particles.inv_mass[p] != 0.0) min_mass = std::min(min_mass, particles.mass[p]);
  if (!std::isfinite(min_mass)) return 0.0;
  return std::sqrt(added_stiffness(particles) / min_mass);
}

void PoreWaterCoupling::add_water_force(StepContext& ctx, double steps) {
  ParticleArrays& particles = ctx.particles;
  grid_.face_pressure_gradients(low_, high_);
  stagger_face_gradients();
  factor_.resize(grid_.cells().cell_count());
  for (std::size_t c = 0; c < factor_.size(); ++c)
    factor_[c] = seepage_force_factor(options_.form, grid_.porosity(c), grid_.skeleton_porosity_cap());

  const double g = ctx.gravity.norm();
  const Vec3 buoyancy_per_volume = g > 0.0 ? Vec3(-grid_.parameters().unit_weight / g * ctx.gravity) : Vec3::Zero();
  const ParticleCellShares& shares = grid_.particle_shares();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(particles.size());
#pragma omp parallel for num_threads(ctx.threads) schedule(static)
  for (std::ptrdiff_t p = 0; p < n; ++p) {
    double inside = 0.0, weighted = 0.0;  // volume in the grid, and times the seepage factor
    for (std::size_t e = shares.offset[p]; e < shares.offset[p + 1]; ++e) {
      inside += shares.volume[e];
      weighted += shares.volume[e] * factor_[shares.cell[e]];
    }
    if (inside == 0.0) continue;
    particles.force[p] += steps * (inside * buoyancy_per_volume - weighted * gradient_at(particles.position[p]));
  }
}

namespace {

// The two axes across d, in the order the interpolation sums them.
constexpr int kAcross[3][2] = {{1, 2}, {2, 0}, {0, 1}};

// Where x lies along one axis: the cell holding it with the fraction across it (for the face
// gradients, clamped inside the grid), and the ghost-padded index of the cell centre below it
// with the weights of that centre and the next (for the transverse interpolation).
struct AxisPosition {
  int cell;
  double across;
  int centre;
  double weight[2];
};

inline AxisPosition axis_position(const CellGrid& grid, int axis, double x) {
  const int n = grid.n[axis];
  const double u = (x - grid.lo[axis]) * grid.inv_h;
  AxisPosition a;
  a.cell = detail::floor_to_int(u);
  a.across = u - a.cell;
  const int below = detail::floor_to_int(u - 0.5);
  const double t = u - 0.5 - below;
  a.weight[0] = 1.0 - t;
  a.weight[1] = t;
  if (grid.is_periodic(axis)) {
    a.cell = detail::wrap_index(a.cell, n);
    a.centre = detail::wrap_index(below, n) + 1;
    return a;
  }
  if (a.cell < 0) {
    a.cell = 0;
    a.across = 0.0;
  } else if (a.cell > n - 1) {
    a.cell = n - 1;
    a.across = 1.0;
  }
  a.centre = std::clamp(below, -1, n - 1) + 1;
  return a;
}

}  // namespace

void PoreWaterCoupling::stagger_face_gradients() {
  const CellGrid& grid = grid_.cells();
  if (face_source_[0].empty()) {
    // Which cell each slot copies depends on the grid alone: found once, then gathered each step.
    for (int d = 0; d < 3; ++d) {
      const int e1 = kAcross[d][0], e2 = kAcross[d][1];
      const int along = 2 * grid.n[d], across1 = grid.n[e1] + 2, across2 = grid.n[e2] + 2;
      across_stride_[d][0] = static_cast<std::size_t>(along);
      across_stride_[d][1] = static_cast<std::size_t>(along) * across1;
      // A padded centre index along an axis across: the ghost layers repeat the edge centre, or
      // wrap on a periodic axis.
      const auto centre = [&](int axis, int padded) {
        const int n = grid.n[axis];
        return grid.is_periodic(axis) ? detail::wrap_index(padded - 1, n) : std::clamp(padded - 1, 0, n - 1);
      };
      std::vector<std::size_t>& source = face_source_[d];
      source.resize(across_stride_[d][1] * across2 / 2);
      for (int k = 0; k < across2; ++k)
        for (int j = 0; j < across1; ++j)
          for (int m = 0; m < grid.n[d]; ++m) {
            int ijk[3];
            ijk[e1] = centre(e1, j);
            ijk[e2] = centre(e2, k);
            ijk[d] = m;
            source[(2 * m + across_stride_[d][0] * j + across_stride_[d][1] * k) / 2] = grid.index(ijk[0], ijk[1], ijk[2]);
          }
    }
  }
  for (int d = 0; d < 3; ++d) {
    const std::vector<std::size_t>& source = face_source_[d];
    std::vector<double>& f = face_gradient_[d];
    f.resize(2 * source.size());
    for (std::size_t s = 0; s < source.size(); ++s) {
      f[2 * s] = low_[source[s]][d];
      f[2 * s + 1] = high_[source[s]][d];
    }
  }
}

Vec3 PoreWaterCoupling::gradient_at(const Vec3& x) const {
  const CellGrid& grid = grid_.cells();
  const AxisPosition pos[3] = {axis_position(grid, 0, x.x()), axis_position(grid, 1, x.y()), axis_position(grid, 2, x.z())};
  Vec3 g;
  for (int d = 0; d < 3; ++d) {
    const AxisPosition& a1 = pos[kAcross[d][0]];
    const AxisPosition& a2 = pos[kAcross[d][1]];
    const std::size_t s1 = across_stride_[d][0], s2 = across_stride_[d][1];
    const double* f = face_gradient_[d].data() + 2 * pos[d].cell + s1 * a1.centre + s2 * a2.centre;
    const double w = pos[d].across;
    double sum = 0.0;
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) {
        const double* face = f + s1 * p + s2 * q;  // its low face, then its high face
        sum += a1.weight[p] * a2.weight[q] * ((1.0 - w) * face[0] + w * face[1]);
      }
    g[d] = sum;
  }
  return g;
}

double PoreWaterCoupling::added_stiffness(const ParticleArrays& particles) const {
  if (particles.size() == 0) return 0.0;
  std::vector<double> solid;
  ParticleCellShares shares;
  accumulate_solid_volume(grid_.cells(), particles, solid, shares);
  const double cell = grid_.cells().cell_volume();
  double min_pore = cell, max_factor = 1.0;
  for (double s : solid) {
    min_pore = std::min(min_pore, cell - s);
    if (s > 0.0) max_factor = std::max(max_factor, seepage_force_factor(options_.form, 1.0 - s / cell, grid_.skeleton_porosity_cap()));
  }
  if (!(min_pore > 0.0)) return std::numeric_limits<double>::infinity();
  // Infinity-norm bound on the undrained response to displacements of at most delta: a cell's
  // solid changes by at most 6 h^2 delta through its faces, plus the carried water r 6 h^2 delta
  // (r = n / (1 - n) at the porosity cap, 0 for fixed cells), so |dP| <= Ew 6 h^2 delta (1 + r) / PV;
  // an interpolated face gradient changes by at most 2 |dP| / h; a particle's force by V_p f times
  // that. So k_p = 12 (1 + r) V_p f Ew h / PV_min. The DEM's stable step divides the added
  // stiffness by the lightest moving mass, so return m_min * max(k_p / m_p).
  const double cap = grid_.skeleton_porosity_cap();
  const double r = grid_.transport() == WaterTransport::WithSkeleton ? cap / (1.0 - cap) : 0.0;
  double max_ratio = 0.0, min_mass = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < particles.size(); ++p) {
    if (particles.inv_mass[p] == 0.0) continue;
    min_mass = std::min(min_mass, particles.mass[p]);
    max_ratio = std::max(max_ratio, particles.volume(p) / particles.mass[p]);
  }
  if (max_ratio == 0.0) return 0.0;
  return min_mass * max_ratio * 12.0 * (1.0 + r) * max_factor * grid_.parameters().bulk_modulus * grid_.cells().h /
         min_pore;
}

}  // namespace liqdem
