#include "core/water/PoreWaterGrid.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>


namespace liqdem {

namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  if (ok) return;
  std::ostringstream msg;
  msg << "water " << field << " must be " << expected << ", got " << value;
  throw std::invalid_argument(msg.str());
}

std::string cell_name(const CellGrid& grid, std::size_t cell) {
  const auto c = grid.ijk(cell);
  std::ostringstream s;
  s << "cell " << cell << " (i, j, k) = (" << c[0] << ", " << c[1] << ", " << c[2] << ")";
  return s.str();
}

}  // namespace

void WaterParameters::validate() const {
  require(std::isfinite(bulk_modulus) && bulk_modulus > 0.0, "bulk_modulus (Ew)", bulk_modulus, "a finite value > 0 Pa");
  require(std::isfinite(permeability) && permeability >= 0.0, "permeability (k)", permeability, "a finite value >= 0 m/s");
  require(std::isfinite(unit_weight) && unit_weight > 0.0, "unit_weight (gamma_w)", unit_weight, "a finite value > 0 N/m^3");
}

// Eigen's LDL^T, with the multiply-adds of its numeric factorisation counted from the symbolic
// analysis: sum over the columns of L of c (c + 1) / 2 + 1, c the column's off-diagonal nonzeros.
struct CountedLdlt : Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> {
  double factorisation_work() const {
    double work = 0.0;
    for (Eigen::Index j = 0; j < m_nonZerosPerCol.size(); ++j) {
      const double c = m_nonZerosPerCol[j];
      work += 0.5 * c * (c + 1.0) + 1.0;
    }
    return work;
  }
};

// Backward Euler on the free cells: (D + dt K) P(t) = D P(t-1) + (PV(t-1) - PV(t)) + dt (Q + K_b P_b),
// D = PV(t-1)/Ew. The pattern is fixed per topology, so it is ordered (AMD), laid out and analysed
// once: each step writes the values into their slots of the ordered upper triangle and
// refactorises numerically, only when dt, k or any PV(t-1) changed. The values and their sums are
// those the triplet assembly and Eigen's own ordering gave; the factorisation agrees to round-off
// (its columns are now sorted, which the permuted copy's were not).
struct PoreWaterGrid::ImplicitSolver {
  std::vector<std::ptrdiff_t> unknown;  // cell -> row, -1 for a prescribed cell
  std::vector<std::size_t> cell_of_row;
  std::vector<int> ordered;                   // row -> its row in the ordered matrix
  Eigen::SparseMatrix<double> matrix;         // upper triangle of the ordered matrix
  std::vector<std::ptrdiff_t> diagonal_slot;  // row -> its diagonal in matrix's values
  std::vector<std::ptrdiff_t> face_slot;      // faces_ entry -> its off-diagonal, -1 if a side is prescribed
  CountedLdlt ldlt;
  double factorisation_work = 0.0;  // multiply-adds of one numeric factorisation
  bool factorised = false;
  double factor_dt = 0.0;
  std::vector<double> factor_conductance, factor_drained;
  std::vector<double> factor_storage;
  Eigen::VectorXd rhs, solution;  // in the ordered rows
  // The conjugate gradient's matrix and work vectors, in the rows' own order.
  std::vector<double> diagonal, off_diagonal;  // per row; per faces_ entry (-dt T)
  std::vector<double> b, x, r, z, p, q;
};

PoreWaterGrid::PoreWaterGrid(const Domain& domain, double cell_size, const WaterParameters& parameters,
                             WaterUpdate update)
    : grid_(CellGrid::covering(domain, cell_size)), params_(parameters), update_(update) {
  params_.validate();
  const std::size_t n = grid_.cell_count();
  pressure_.assign(n, 0.0);
  geometry_.cell_solid.assign(n, 0.0);
  pore_.assign(n, grid_.cell_volume());
  inflow_.assign(n, 0.0);
  prescribed_.assign(n, 0);
  rebuild_topology();
}

PoreWaterGrid::~PoreWaterGrid() = default;
PoreWaterGrid::PoreWaterGrid(PoreWaterGrid&&) noexcept = default;
PoreWaterGrid& PoreWaterGrid::operator=(PoreWaterGrid&&) noexcept = default;

void PoreWaterGrid::set_parameters(const WaterParameters& parameters) {
  parameters.validate();
  permeability_law_.validate(parameters.permeability);
  params_ = parameters;
  update_conductances();
  if (solver_) solver_->factorised = false;
}

void PoreWaterGrid::set_permeability_law(const CellPermeability& law) {
  law.validate(params_.permeability);
  permeability_law_ = law;
  update_conductances();
}

void PoreWaterGrid::update_conductances() {
  const std::size_t n = grid_.cell_count();
  cell_k_.resize(n);
  for (std::size_t a = 0; a < n; ++a) cell_k_[a] = permeability_law_.at(porosity(a), params_.permeability);
  // A face joins two half-cells in series: h / k_f = h / (2 k_a) + h / (2 k_b), the harmonic mean.
  // It keeps a tight cell's resistance whatever its neighbour, and no flow crosses a k = 0 cell.
  const auto conductance = [&](double k) { return k * grid_.h / params_.unit_weight; };
  face_conductance_.resize(faces_.size());
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const double ka = cell_k_[faces_[e].a], kb = cell_k_[faces_[e].b];
    face_conductance_[e] = conductance(ka == kb ? ka : (ka + kb > 0.0 ? 2.0 * ka * kb / (ka + kb) : 0.0));
  }
  drained_conductance_.resize(drained_faces_.size());
  for (std::size_t e = 0; e < drained_faces_.size(); ++e)
    drained_conductance_[e] = 2.0 * conductance(cell_k_[drained_faces_[e].cell]);
}

void PoreWaterGrid::set_skeleton_porosity_cap(double porosity) {
  require(porosity > 0.0 && porosity < 1.0, "skeleton_porosity_cap", porosity, "in (0, 1)");
  porosity_cap_ = porosity;
}

void PoreWaterGrid::set_max_explicit_substeps(int n) {
  require(n >= 1, "max_explicit_substeps", n, "at least 1");
  max_explicit_substeps_ = n;
}

void PoreWaterGrid::set_drained(DomainFace face, bool drained) {
  if (drained && grid_.periodic_x && (face == DomainFace::XLow || face == DomainFace::XHigh))
    throw std::invalid_argument("water: an x face cannot be drained when x is periodic (the x faces are joined)");
  drained_[static_cast<int>(face)] = drained;
  rebuild_topology();
}

void PoreWaterGrid::seal_faces(int axis, int index) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("water seal: axis must be 0, 1 or 2, got " + std::to_string(axis));
  const int n = grid_.n[axis];
  if (index < 1 || index > n - 1)
    throw std::invalid_argument("water seal: face plane " + std::to_string(index) + " along axis " + std::to_string(axis) +
                                " is not inside the grid (1.." + std::to_string(n - 1) + ")");
  sealed_[axis].resize(static_cast<std::size_t>(n) + 1, 0);
  sealed_[axis][static_cast<std::size_t>(index)] = 1;
  rebuild_topology();
}

void PoreWaterGrid::hold_specimen_under_cap(int plane, std::vector<char> in_cap) {
  if (!have_pore_volume_) throw std::logic_error("PoreWaterGrid::hold_specimen_under_cap called before reset_pore_volume");
  const std::size_t swept = geometry_.shares.offset.empty() ? 0 : geometry_.shares.offset.size() - 1;
  if (in_cap.size() != swept)
    throw std::invalid_argument("water cap: " + std::to_string(in_cap.size()) + " cap flags for the " +
                                std::to_string(swept) + " particles of the last water step");
  seal_faces(2, plane);
  if (under_cap_) under_cap_->fold(grid_, -1.0, geometry_);
  under_cap_ = SpecimenUnderCap{plane, std::move(in_cap)};
  under_cap_->fold(grid_, +1.0, geometry_);
  compute_pore_volume();
}

void PoreWaterGrid::enclose_in_membrane(const ParticleArrays& particles, int top_plane, double median_radius,
                                        double largest_diameter) {
  if (!have_pore_volume_) throw std::logic_error("PoreWaterGrid::enclose_in_membrane called before reset_pore_volume");
  membrane_.emplace(grid_, top_plane, median_radius, largest_diameter);
  membrane_->drape(particles);
  compute_pore_volume();
}

void PoreWaterGrid::clear_seals() {
  for (auto& s : sealed_) s.clear();
  if (under_cap_) under_cap_->fold(grid_, -1.0, geometry_);
  if (under_cap_ || membrane_) {
    under_cap_.reset();
    membrane_.reset();
    compute_pore_volume();
  }
  rebuild_topology();
}

void PoreWaterGrid::set_inflow(std::size_t cell, double rate) {
  if (cell >= grid_.cell_count()) throw std::out_of_range("water inflow: " + cell_name(grid_, cell) + " is not in the grid");
  require(std::isfinite(rate), "inflow rate", rate, "finite (m^3/s)");
  if (prescribed_[cell] && rate != 0.0)
    throw std::invalid_argument("water inflow: " + cell_name(grid_, cell) + " has a prescribed pressure already");
  inflow_[cell] = rate;
}

void PoreWaterGrid::set_prescribed_pressure(std::size_t cell, double pressure) {
  if (cell >= grid_.cell_count())
    throw std::out_of_range("water prescribed pressure: " + cell_name(grid_, cell) + " is not in the grid");
  require(std::isfinite(pressure), "prescribed pressure", pressure, "finite (Pa)");
  if (inflow_[cell] != 0.0)
    throw std::invalid_argument("water prescribed pressure: " + cell_name(grid_, cell) + " has an inflow source already");
  pressure_[cell] = pressure;
  if (!prescribed_[cell]) {
    prescribed_[cell] = 1;
    rebuild_topology();
  }
}

void PoreWaterGrid::clear_prescribed_pressure(std::size_t cell) {
  if (cell >= grid_.cell_count()) throw std::out_of_range("water: " + cell_name(grid_, cell) + " is not in the grid");
  if (prescribed_[cell]) {
    prescribed_[cell] = 0;
    rebuild_topology();
  }
}

void PoreWaterGrid::set_pressure(std::size_t cell, double pressure) {
  if (cell >= grid_.cell_count()) throw std::out_of_range("water pressure: " + cell_name(grid_, cell) + " is not in the grid");
  require(std::isfinite(pressure), "pressure", pressure, "finite (Pa)");
  if (prescribed_[cell])
    throw std::invalid_argument("water pressure: " + cell_name(grid_, cell) + " is prescribed; use set_prescribed_pressure");
  pressure_[cell] = pressure;
}

double PoreWaterGrid::void_ratio(std::size_t cell) const {
  const double solid = geometry_.cell_solid[cell];
  return solid > 0.0 ? pore_[cell] / solid : std::numeric_limits<double>::infinity();
}

bool PoreWaterGrid::has_neighbour(std::size_t cell, int axis, int side, std::size_t& neighbour) const {
  auto c = grid_.ijk(cell);
  const int n = grid_.n[axis];
  int i = c[axis] + side;
  if (i < 0 || i >= n) {
    if (!grid_.is_periodic(axis) || n == 1) return false;
    i = (i + n) % n;
  }
  c[axis] = i;
  neighbour = grid_.index(c[0], c[1], c[2]);
  return true;
}

bool PoreWaterGrid::is_sealed(std::size_t cell, int axis, int side) const {
  if (sealed_[axis].empty()) return false;
  const int i = grid_.ijk(cell)[axis];
  return sealed_[axis][static_cast<std::size_t>(side > 0 ? i + 1 : i)];
}

void PoreWaterGrid::rebuild_topology() {
  faces_.clear();
  carrying_faces_.clear();
  drained_faces_.clear();
  for (std::size_t a = 0; a < grid_.cell_count(); ++a) {
    const auto c = grid_.ijk(a);
    for (int d = 0; d < 3; ++d) {
      std::size_t b;
      if (has_neighbour(a, d, +1, b)) {
        carrying_faces_.push_back({a, b, d});
        if (!is_sealed(a, d, +1)) faces_.push_back({a, b, d});
      }
      if (c[d] == 0 && drained_[2 * d]) drained_faces_.push_back({a, d, -1});
      if (c[d] == grid_.n[d] - 1 && drained_[2 * d + 1]) drained_faces_.push_back({a, d, +1});
    }
  }
  solver_.reset();
  update_conductances();
}

void PoreWaterGrid::compute_pore_volume() {
  const std::vector<double>& solid = geometry_.cell_solid;
  const double cell = grid_.cell_volume();
  pore_.resize(grid_.cell_count());
  for (std::size_t a = 0; a < grid_.cell_count(); ++a) {
    const double outside = outside_membrane(a);
    pore_[a] = cell - solid[a] - outside;
    if (!(pore_[a] > 0.0)) {
      std::ostringstream msg;
      msg << "water: " << cell_name(grid_, a) << " has no pore volume left (solid " << solid[a] << " m^3";
      if (outside != 0.0) msg << " and " << outside << " m^3 outside the membrane";
      msg << " in a cell of " << cell << " m^3); "
          << (outside > 0.0 ? "the membrane moved in past the cell's pores" : "particles overlap too much for eq. (1)");
      throw std::runtime_error(msg.str());
    }
  }
  if (permeability_law_.law != PermeabilityLaw::Constant) update_conductances();
}

void PoreWaterGrid::sweep(const ParticleArrays& particles, const std::vector<Vec3>& mean_velocity, double dt,
                          bool with_flux) {
  sweep_water_geometry(grid_, particles, mean_velocity, dt, with_flux, geometry_, threads_);
  if (!under_cap_) return;
  if (under_cap_->in_cap.size() != particles.size())
    throw std::invalid_argument("water cap: " + std::to_string(under_cap_->in_cap.size()) + " cap flags for " +
                                std::to_string(particles.size()) + " particles");
  under_cap_->fold(grid_, +1.0, geometry_);
  if (with_flux) under_cap_->keep_cap_flux(grid_, particles, mean_velocity, dt, geometry_.flux);
}

void PoreWaterGrid::reset_pore_volume(const ParticleArrays& particles) {
  sweep(particles, particles.velocity, 0.0, false);
  compute_pore_volume();
  have_pore_volume_ = true;
}

void PoreWaterGrid::restore_pore_volume(const std::vector<double>& pore) {
  // The restored volumes are a plain grid's: a held cap or a membrane would be read as solid.
  if (under_cap_ || membrane_) throw std::logic_error("PoreWaterGrid::restore_pore_volume called with a cap or membrane on");
  if (pore.size() != grid_.cell_count())
    throw std::invalid_argument("water: restoring " + std::to_string(pore.size()) + " pore volumes on a grid of " +
                                std::to_string(grid_.cell_count()) + " cells");
  const double cell = grid_.cell_volume();
  for (std::size_t a = 0; a < pore.size(); ++a)
    if (!(pore[a] > 0.0 && pore[a] <= cell)) {
      std::ostringstream msg;
      msg << "water: restored pore volume of " << cell_name(grid_, a) << " is " << pore[a]
          << " m^3, expected in (0, " << cell << "] m^3 (the cell volume)";
      throw std::invalid_argument(msg.str());
    }
  pore_ = pore;
  for (std::size_t a = 0; a < pore.size(); ++a) geometry_.cell_solid[a] = cell - pore_[a];
  have_pore_volume_ = true;
  update_conductances();
}

void PoreWaterGrid::advance(const ParticleArrays& particles, const std::vector<Vec3>& mean_velocity, double dt) {
  if (!have_pore_volume_) throw std::logic_error("PoreWaterGrid::advance called before reset_pore_volume");
  require(std::isfinite(dt) && dt > 0.0, "time step", dt, "a finite value > 0 s");
  if (mean_velocity.size() != particles.size())
    throw std::invalid_argument("water: " + std::to_string(mean_velocity.size()) + " mean velocities for " +
                                std::to_string(particles.size()) + " particles");
  old_pore_.swap(pore_);
  sweep(particles, mean_velocity, dt, transport_ == WaterTransport::WithSkeleton);
  if (membrane_) membrane_->drape(particles);
  compute_pore_volume();
  compute_carried_water(dt);
  if (update_ == WaterUpdate::Explicit)
    explicit_step(old_pore_, dt);
  else
    implicit_step(old_pore_, dt);
}

// Water carried with the grains: across each face, its pore area times the grains' mean
// normal velocity there, i.e. (A - A_solid) / A_solid times the solid volume flux (exact sections
// times velocities). The ratio is capped at n / (1 - n) of the skeleton porosity cap, so a lone
// grain crossing a face does not drag a face's worth of water. Across the plane of a held cap
// the rest of each face moves with the cap instead, a piston (SpecimenUnderCap). Face-based:
// water moves between cells and none is created; at a drained face it comes from or goes to the
// reservoir beyond.
void PoreWaterGrid::compute_carried_water(double dt) {
  const std::size_t n = grid_.cell_count();
  carried_.assign(n, 0.0);
  if (transport_ == WaterTransport::FixedCells) return;
  const SolidFaceFlux& flux = geometry_.flux;
  const double face = grid_.h * grid_.h;
  const double max_ratio = porosity_cap_ / (1.0 - porosity_cap_);
  auto carried = [&](double solid_area, double solid_flux) {
    if (solid_area <= 0.0) return 0.0;
    return std::min((face - solid_area) / solid_area, max_ratio) * solid_flux * dt;
  };
  for (const Face& f : carrying_faces_) {
    const double w = under_cap_ && under_cap_->on_plane(grid_, f.b, f.axis)  // from a to b
                         ? under_cap_->carried_water(face, flux.low_area[f.b][f.axis], dt)
                         : carried(flux.low_area[f.b][f.axis], flux.low_flux[f.b][f.axis]);
    carried_[f.a] -= w;
    carried_[f.b] += w;
    if (prescribed_[f.a] != prescribed_[f.b]) balance_.injected += prescribed_[f.a] ? w : -w;
  }
  for (const DrainedFace& f : drained_faces_) {
    const double outward = f.side > 0 ? carried(flux.high_boundary_area[f.cell][f.axis],
                                                flux.high_boundary_flux[f.cell][f.axis])
                                      : -carried(flux.low_area[f.cell][f.axis], flux.low_flux[f.cell][f.axis]);
    carried_[f.cell] -= outward;
    if (!prescribed_[f.cell]) balance_.drained += outward;
  }
}

double PoreWaterGrid::explicit_stable_time_step() const { return stable_step_for(pore_); }

double PoreWaterGrid::stable_step_for(const std::vector<double>& pore) const {
  // Gershgorin bound on the eigenvalues of D^-1 K: (diagonal + |off-diagonal|) / D per row.
  std::vector<double> row(grid_.cell_count(), 0.0);
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const Face& f = faces_[e];
    const double T = face_conductance_[e];
    row[f.a] += T * (prescribed_[f.b] ? 1.0 : 2.0);
    row[f.b] += T * (prescribed_[f.a] ? 1.0 : 2.0);
  }
  for (std::size_t e = 0; e < drained_faces_.size(); ++e) row[drained_faces_[e].cell] += drained_conductance_[e];
  double limit = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < grid_.cell_count(); ++a)
    if (!prescribed_[a] && row[a] > 0.0) limit = std::min(limit, 2.0 * pore[a] / params_.bulk_modulus / row[a]);
  return limit;
}

int PoreWaterGrid::explicit_substeps(double dt) const { return substeps_for(dt, explicit_stable_time_step()); }

int PoreWaterGrid::substeps_for(double dt, double limit) const {
  const double needed = std::ceil(dt / limit);
  if (needed > max_explicit_substeps_) {
    std::ostringstream msg;
    msg << "explicit water update: dt = " << dt << " s needs " << needed << " sub-steps, more than the maximum "
        << max_explicit_substeps_ << "; its stable step is " << limit << " s (h^2 / (6 c), c = k Ew / (gamma_w n), Ew = "
        << params_.bulk_modulus << " Pa, k up to " << *std::max_element(cell_k_.begin(), cell_k_.end())
        << " m/s). Use the implicit update, a smaller "
        << "Ew or k, or raise max_explicit_substeps";
    throw std::runtime_error(msg.str());
  }
  return std::max(1, static_cast<int>(needed));
}

void PoreWaterGrid::explicit_step(const std::vector<double>& old_pore, double dt) {
  // The limit uses PV(t-1), the storage the step divides by.
  const int substeps = substeps_for(dt, stable_step_for(old_pore));
  const double tau = dt / substeps;
  const double Ew = params_.bulk_modulus;
  const std::size_t n = grid_.cell_count();
  flow_.resize(n);
  for (int s = 0; s < substeps; ++s) {
    std::fill(flow_.begin(), flow_.end(), 0.0);
    for (std::size_t e = 0; e < faces_.size(); ++e) {
      const Face& f = faces_[e];
      const double q = face_conductance_[e] * (pressure_[f.a] - pressure_[f.b]) * tau;
      flow_[f.a] -= q;
      flow_[f.b] += q;
      if (prescribed_[f.a] != prescribed_[f.b]) balance_.injected += prescribed_[f.a] ? q : -q;
    }
    for (std::size_t e = 0; e < drained_faces_.size(); ++e) {
      const DrainedFace& f = drained_faces_[e];
      const double q = drained_conductance_[e] * pressure_[f.cell] * tau;
      flow_[f.cell] -= q;
      if (!prescribed_[f.cell]) balance_.drained += q;
    }
    for (std::size_t a = 0; a < n; ++a) {
      if (prescribed_[a]) continue;
      const double source = inflow_[a] * tau;
      const double dpv = (pore_[a] - old_pore[a]) / substeps;
      // eq. (1) plus the net inflow
      const double dp = Ew / old_pore[a] * (flow_[a] + source + carried_[a] / substeps - dpv);
      pressure_[a] += dp;
      balance_.injected += source;
      balance_.stored += old_pore[a] * dp / Ew + dpv;
    }
  }
}

std::unique_ptr<PoreWaterGrid::ImplicitSolver> PoreWaterGrid::make_implicit_solver() const {
  auto s = std::make_unique<ImplicitSolver>();
  const std::size_t n = grid_.cell_count();
  s->unknown.assign(n, -1);
  for (std::size_t a = 0; a < n; ++a)
    if (!prescribed_[a]) {
      s->unknown[a] = static_cast<std::ptrdiff_t>(s->cell_of_row.size());
      s->cell_of_row.push_back(a);
    }
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(s->cell_of_row.size());
  if (rows == 0) return s;
  // The pattern, ordered as SimplicialLDLT orders it (AMD on the full symmetric pattern).
  std::vector<Eigen::Triplet<double>> entries;
  for (std::ptrdiff_t r = 0; r < rows; ++r) entries.emplace_back(r, r, 1.0);
  for (const Face& f : faces_) {
    const std::ptrdiff_t ra = s->unknown[f.a], rb = s->unknown[f.b];
    if (ra >= 0 && rb >= 0) {
      entries.emplace_back(ra, rb, 1.0);
      entries.emplace_back(rb, ra, 1.0);
    }
  }
  Eigen::SparseMatrix<double> pattern(rows, rows);
  pattern.setFromTriplets(entries.begin(), entries.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(pattern, inverse);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order = inverse.inverse();
  s->ordered.assign(order.indices().data(), order.indices().data() + rows);
  // Its upper triangle, the values written by each assembly.
  entries.clear();
  for (std::ptrdiff_t r = 0; r < rows; ++r) entries.emplace_back(s->ordered[r], s->ordered[r], 0.0);
  for (const Face& f : faces_) {
    const std::ptrdiff_t ra = s->unknown[f.a], rb = s->unknown[f.b];
    if (ra >= 0 && rb >= 0)
      entries.emplace_back(std::min(s->ordered[ra], s->ordered[rb]), std::max(s->ordered[ra], s->ordered[rb]), 0.0);
  }
  s->matrix.resize(rows, rows);
  s->matrix.setFromTriplets(entries.begin(), entries.end());
  s->matrix.makeCompressed();
  const auto slot = [&](int row, int col) {
    const int* inner = s->matrix.innerIndexPtr();
    const int begin = s->matrix.outerIndexPtr()[col], end = s->matrix.outerIndexPtr()[col + 1];
    return static_cast<std::ptrdiff_t>(std::find(inner + begin, inner + end, row) - inner);
  };
  s->diagonal_slot.resize(static_cast<std::size_t>(rows));
  for (std::ptrdiff_t r = 0; r < rows; ++r) s->diagonal_slot[r] = slot(s->ordered[r], s->ordered[r]);
  s->face_slot.assign(faces_.size(), -1);
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const std::ptrdiff_t ra = s->unknown[faces_[e].a], rb = s->unknown[faces_[e].b];
    if (ra >= 0 && rb >= 0)
      s->face_slot[e] = slot(std::min(s->ordered[ra], s->ordered[rb]), std::max(s->ordered[ra], s->ordered[rb]));
  }
  s->ldlt.analyzePattern(s->matrix);
  s->factorisation_work = s->ldlt.factorisation_work();
  return s;
}

// Jacobi-preconditioned conjugate gradient on (D + dt K) P = b from the last pressures, for a
// matrix whose condition bounds its iterations: with M = diag(A), A >= D and, K being a graph
// Laplacian, A <= 2 M, so kappa(M^-1 A) <= 2 max(A_ii / D_ii), and CG reaches a relative
// residual within a number of iterations that kappa and the starting residual bound (below).
// Returns false (the direct solve then runs) when the bound from a zero start costs no fewer
// multiply-adds than one numeric factorisation, or the bound from the last pressures exceeds
// kMaxIterations, or the residual is not reached within it (round-off). Every input is state a restart restores, so a continued run takes the same path
// and the same iterations.
bool PoreWaterGrid::iterate_implicit_step(ImplicitSolver& s, const std::vector<double>& storage, double dt) {
  constexpr double kTolerance = 1e-12;  // ||b - A P||_2 <= kTolerance ||b||_2
  constexpr int kMaxIterations = 1000;
  const std::size_t rows = s.cell_of_row.size();
  s.diagonal.assign(storage.begin(), storage.end());
  s.off_diagonal.resize(faces_.size());
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const double T = dt * face_conductance_[e];
    const std::ptrdiff_t ra = s.unknown[faces_[e].a], rb = s.unknown[faces_[e].b];
    if (ra >= 0) s.diagonal[ra] += T;
    if (rb >= 0) s.diagonal[rb] += T;
    s.off_diagonal[e] = -T;
  }
  for (std::size_t e = 0; e < drained_faces_.size(); ++e) {
    const std::ptrdiff_t r = s.unknown[drained_faces_[e].cell];
    if (r >= 0) s.diagonal[r] += dt * drained_conductance_[e];
  }
  double kappa = 0.0, m_lo = s.diagonal[0], m_hi = s.diagonal[0];
  for (std::size_t r = 0; r < rows; ++r) {
    kappa = std::max(kappa, 2.0 * s.diagonal[r] / storage[r]);
    m_lo = std::min(m_lo, s.diagonal[r]);
    m_hi = std::max(m_hi, s.diagonal[r]);
  }
  // CG's error in the energy norm shrinks by 2 rho^k, rho = (sqrt(kappa) - 1) / (sqrt(kappa) + 1),
  // so the residual's M^-1-norm by at most sqrt(kappa) times that; between that norm and the
  // 2-norm the tolerance is stated in lies sqrt(max M / min M) (a varying diagonal: the
  // referee's 4-cell counterexample needs it). From a residual r0 the goal is reached within
  // ln(2 sqrt(kappa max M / min M) |r0| / (tol |b|)) / ln(1 / rho) iterations.
  const double root = std::sqrt(kappa), spread = std::sqrt(m_hi / m_lo);
  const auto iterations_from = [&](double shrink) {
    return std::ceil(std::log(2.0 * root * spread * shrink) / std::log((root + 1.0) / (root - 1.0)));
  };
  // An iteration's multiply-adds: the product (a diagonal per row, two per conducting face), three
  // dot products, three updates and the preconditioner. The choice takes the bound from |r0| =
  // |b| (a start from zero), which kappa alone gives, so that a step the direct solve takes
  // pays for no product.
  const double iteration_work = 8.0 * static_cast<double>(rows) + 2.0 * static_cast<double>(faces_.size());
  if (!(iterations_from(1.0 / kTolerance) * iteration_work < s.factorisation_work)) return false;

  const auto multiply = [&](const std::vector<double>& v, std::vector<double>& out) {
    for (std::size_t r = 0; r < rows; ++r) out[r] = s.diagonal[r] * v[r];
    for (std::size_t e = 0; e < faces_.size(); ++e) {
      const std::ptrdiff_t ra = s.unknown[faces_[e].a], rb = s.unknown[faces_[e].b];
      if (ra < 0 || rb < 0) continue;
      out[ra] += s.off_diagonal[e] * v[rb];
      out[rb] += s.off_diagonal[e] * v[ra];
    }
  };
  const auto dot = [rows](const std::vector<double>& u, const std::vector<double>& v) {
    double sum = 0.0;
    for (std::size_t r = 0; r < rows; ++r) sum += u[r] * v[r];
    return sum;
  };
  for (auto* v : {&s.x, &s.r, &s.z, &s.p, &s.q}) v->resize(rows);
  // r = b - A x, and its squared 2-norm.
  const auto true_residual = [&] {
    multiply(s.x, s.q);
    for (std::size_t r = 0; r < rows; ++r) s.r[r] = s.b[r] - s.q[r];
    return dot(s.r, s.r);
  };
  for (std::size_t r = 0; r < rows; ++r) s.x[r] = pressure_[s.cell_of_row[r]];
  const double bb = dot(s.b, s.b), goal = kTolerance * kTolerance * bb;
  double rr = true_residual();
  if (rr <= goal) return true;
  // A start worse than zero (the pressures moved far in one step) starts from zero, so the
  // iterations never exceed the bound the choice was made on.
  if (rr > bb) {
    std::fill(s.x.begin(), s.x.end(), 0.0);
    s.r = s.b;
    rr = bb;
  }
  // The residual must shrink by sqrt(rr / goal).
  const double bound = iterations_from(std::sqrt(rr / goal));
  if (!(bound <= kMaxIterations)) return false;
  const int iterations = static_cast<int>(bound);
  for (std::size_t r = 0; r < rows; ++r) s.p[r] = s.z[r] = s.r[r] / s.diagonal[r];
  double rz = dot(s.r, s.z);
  for (int it = 0; it < iterations; ++it) {
    ++cg_iterations_;
    multiply(s.p, s.q);
    const double alpha = rz / dot(s.p, s.q);
    for (std::size_t r = 0; r < rows; ++r) {
      s.x[r] += alpha * s.p[r];
      s.r[r] -= alpha * s.q[r];
    }
    rr = dot(s.r, s.r);
    // The recursive residual drifts from b - A x in round-off: the true one must meet the goal
    // too, or the direct solve runs.
    if (rr <= goal) return true_residual() <= goal;
    for (std::size_t r = 0; r < rows; ++r) s.z[r] = s.r[r] / s.diagonal[r];
    const double rz_next = dot(s.r, s.z);
    const double beta = rz_next / rz;
    rz = rz_next;
    for (std::size_t r = 0; r < rows; ++r) s.p[r] = s.z[r] + beta * s.p[r];
  }
  return false;
}

void PoreWaterGrid::implicit_step(const std::vector<double>& old_pore, double dt) {
  const double Ew = params_.bulk_modulus;
  if (!solver_) solver_ = make_implicit_solver();
  ImplicitSolver& s = *solver_;
  const std::ptrdiff_t rows = static_cast<std::ptrdiff_t>(s.cell_of_row.size());
  if (rows == 0) return;

  std::vector<double>& storage = storage_;
  storage.resize(static_cast<std::size_t>(rows));
  for (std::ptrdiff_t r = 0; r < rows; ++r) storage[r] = old_pore[s.cell_of_row[r]] / Ew;
  // The right-hand side in the rows' order: D P(t-1) + (PV(t-1) - PV(t)) + dt Q + carried + dt K_b P_b.
  s.b.resize(static_cast<std::size_t>(rows));
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const std::size_t a = s.cell_of_row[r];
    s.b[r] = storage[r] * pressure_[a] + (old_pore[a] - pore_[a]) + dt * inflow_[a] + carried_[a];
  }
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const Face& f = faces_[e];
    const std::ptrdiff_t ra = s.unknown[f.a], rb = s.unknown[f.b];
    if (ra >= 0 && rb < 0) s.b[ra] += dt * face_conductance_[e] * pressure_[f.b];
    if (rb >= 0 && ra < 0) s.b[rb] += dt * face_conductance_[e] * pressure_[f.a];
  }

  const std::vector<double>* used_storage = &storage;
  if (iterate_implicit_step(s, storage, dt)) {
    ++iterated_steps_;
  } else {
    const bool same = s.factorised && s.factor_dt == dt && s.factor_conductance == face_conductance_ &&
                      s.factor_drained == drained_conductance_ && s.factor_storage == storage;
    if (!same) {
      // The sums in the order the triplets were summed: storage, the faces, the drained faces.
      double* value = s.matrix.valuePtr();
      std::fill(value, value + s.matrix.nonZeros(), 0.0);
      for (std::ptrdiff_t r = 0; r < rows; ++r) value[s.diagonal_slot[r]] = storage[r];
      for (std::size_t e = 0; e < faces_.size(); ++e) {
        const Face& f = faces_[e];
        const double T = face_conductance_[e];
        const std::ptrdiff_t ra = s.unknown[f.a], rb = s.unknown[f.b];
        if (ra >= 0) value[s.diagonal_slot[ra]] += dt * T;
        if (rb >= 0) value[s.diagonal_slot[rb]] += dt * T;
        if (s.face_slot[e] >= 0) value[s.face_slot[e]] += -dt * T;
      }
      for (std::size_t e = 0; e < drained_faces_.size(); ++e) {
        const std::ptrdiff_t r = s.unknown[drained_faces_[e].cell];
        if (r >= 0) value[s.diagonal_slot[r]] += dt * drained_conductance_[e];
      }
      s.ldlt.factorize(s.matrix);
      if (s.ldlt.info() != Eigen::Success)
        throw std::runtime_error("implicit water update: the sparse LDL^T factorisation failed (matrix not positive definite)");
      s.factorised = true;
      s.factor_dt = dt;
      s.factor_conductance = face_conductance_;
      s.factor_drained = drained_conductance_;
      s.factor_storage = storage;
    }
    s.rhs.resize(rows);
    for (std::ptrdiff_t r = 0; r < rows; ++r) s.rhs[s.ordered[r]] = s.b[r];
    s.solution = s.ldlt.solve(s.rhs);
    s.x.resize(static_cast<std::size_t>(rows));
    for (std::ptrdiff_t r = 0; r < rows; ++r) s.x[r] = s.solution[s.ordered[r]];
    used_storage = &s.factor_storage;
  }

  // Volume balance from the new pressures, independently of the solve.
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    const std::size_t a = s.cell_of_row[r];
    const double p = s.x[r];
    balance_.stored += (*used_storage)[r] * (p - pressure_[a]) + (pore_[a] - old_pore[a]);
    balance_.injected += dt * inflow_[a];
    pressure_[a] = p;
  }
  for (std::size_t e = 0; e < faces_.size(); ++e) {
    const Face& f = faces_[e];
    if (prescribed_[f.a] != prescribed_[f.b]) {
      const double q = dt * face_conductance_[e] * (pressure_[f.a] - pressure_[f.b]);
      balance_.injected += prescribed_[f.a] ? q : -q;
    }
  }
  for (std::size_t e = 0; e < drained_faces_.size(); ++e)
    if (!prescribed_[drained_faces_[e].cell])
      balance_.drained += dt * drained_conductance_[e] * pressure_[drained_faces_[e].cell];
}

void PoreWaterGrid::face_pressure_gradients(std::vector<Vec3>& low, std::vector<Vec3>& high) const {
  const std::size_t n = grid_.cell_count();
  low.assign(n, Vec3::Zero());
  high.assign(n, Vec3::Zero());
  const double h = grid_.h;
  // The share of a face's pressure step that falls in cell a's half: 1 for equal k.
  const auto own_half = [&](std::size_t a, std::size_t b) {
    const double ka = cell_k_[a], kb = cell_k_[b];
    return ka == kb || ka + kb == 0.0 ? 1.0 : 2.0 * kb / (ka + kb);
  };
  // From the face lists: the conducting faces (sealed ones give no gradient) and the drained ones.
  for (const Face& f : faces_) {
    const double step = (pressure_[f.b] - pressure_[f.a]) / h;
    high[f.a][f.axis] = step * own_half(f.a, f.b);
    low[f.b][f.axis] = step * own_half(f.b, f.a);
  }
  for (const DrainedFace& f : drained_faces_)
    (f.side < 0 ? low : high)[f.cell][f.axis] = -f.side * pressure_[f.cell] / (0.5 * h);
}

}  // namespace liqdem
