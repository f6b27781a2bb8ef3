#pragma once
// Pore water on cubic cells: eq. (1) of Meguro & Ravichandran, dP = (PV(t-1) - PV(t)) / PV(t-1) * Ew,
// plus Darcy flow q = k A (dP / gamma_w) / h between face-adjacent cells. See docs/water.md.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "core/geometry/Domain.hpp"
#include "core/geometry/ParticleArrays.hpp"
#include "core/water/CellGrid.hpp"
#include "core/water/CellPermeability.hpp"
#include "core/water/MembraneSurface.hpp"
#include "core/water/SpecimenUnderCap.hpp"
#include "core/water/WaterGeometrySweep.hpp"

namespace liqdem {

// Per-stage water parameters. No defaults: every field must be set (validate() names a missing one).
struct WaterParameters {
  double bulk_modulus = std::numeric_limits<double>::quiet_NaN();  // Ew [Pa]
  double permeability = std::numeric_limits<double>::quiet_NaN();  // k [m/s], Darcy's coefficient
  double unit_weight = std::numeric_limits<double>::quiet_NaN();   // gamma_w [N/m^3]

  // Throws std::invalid_argument naming the field, the value and the accepted range.
  void validate() const;
};

enum class WaterUpdate {
  Explicit,  // the paper's: forward Euler, sub-stepped to its stability limit (see explicit_substeps)
  Implicit,  // backward Euler, one sparse LDL^T solve per step; stable for any Ew, k, dt
};

// How water moves between the fixed cells.
enum class WaterTransport {
  // The paper's: only by Darcy flow between cells. On fixed cells this makes Darcy's flux the
  // total water flux, so a deforming skeleton is misrepresented: undrained compression gives
  // Ew (1 - n) eps / n instead of Ew eps / n, consolidation runs 1 / (1 - n) too fast.
  FixedCells,
  // Darcy flow relative to the grains plus the water the skeleton carries across each face:
  // its pore area times the grains' normal velocity (SolidFaceFlux).
  // Reproduces Skempton's B and Terzaghi's consolidation. Default.
  WithSkeleton,
};

enum class DomainFace { XLow, XHigh, YLow, YHigh, ZLow, ZHigh };

// Water volumes [m^3] accumulated since construction or reset_balance(). Stored is the change of
// water held by the free (not prescribed-pressure) cells: sum of PV(t-1) dP / Ew + dPV.
struct WaterVolumeBalance {
  double injected = 0.0;  // by inflow sources and by prescribed-pressure cells into their neighbours
  double drained = 0.0;   // out through drained domain faces
  double stored = 0.0;
  double residual() const { return stored - (injected - drained); }
};

class PoreWaterGrid {
 public:
  // cell_size: edge h of the cubic cells; the domain's extents must be integer multiples of it.
  PoreWaterGrid(const Domain& domain, double cell_size, const WaterParameters& parameters,
                WaterUpdate update = WaterUpdate::Implicit);
  ~PoreWaterGrid();
  PoreWaterGrid(PoreWaterGrid&&) noexcept;
  PoreWaterGrid& operator=(PoreWaterGrid&&) noexcept;

  const CellGrid& cells() const { return grid_; }

  // Stage controls.
  void set_parameters(const WaterParameters& parameters);
  const WaterParameters& parameters() const { return params_; }
  // How each cell's k follows from its porosity (CellPermeability); WaterParameters::permeability
  // is k_ref. Constant by default. Checked against k_ref here and at every set_parameters.
  void set_permeability_law(const CellPermeability& law);
  const CellPermeability& permeability_law() const { return permeability_law_; }
  // k [m/s] of a cell at its current porosity.
  double cell_permeability(std::size_t cell) const { return cell_k_[cell]; }
  void set_update(WaterUpdate update) { update_ = update; }
  WaterUpdate update() const { return update_; }
  void set_transport(WaterTransport transport) { transport_ = transport; }
  WaterTransport transport() const { return transport_; }
  // Porosity above which a cell or face is not treated as a granular skeleton: the water carried
  // per unit solid flux is at most cap / (1 - cap), and the BedVolume seepage factor uses at most
  // this porosity (default 0.6).
  void set_skeleton_porosity_cap(double porosity);
  double skeleton_porosity_cap() const { return porosity_cap_; }
  // OpenMP threads for the per-particle volumes and face sections (default 1); the results do
  // not depend on it.
  void set_threads(int threads) { threads_ = std::max(threads, 1); }
  // Largest number of explicit sub-steps per advance() before it refuses (default 100).
  void set_max_explicit_substeps(int n);
  int max_explicit_substeps() const { return max_explicit_substeps_; }
  // Faces are impermeable unless drained (P = 0 on the face, half a cell from the last centre).
  // Periodic x faces cannot be drained (they are not boundaries).
  void set_drained(DomainFace face, bool drained = true);
  bool is_drained(DomainFace face) const { return drained_[static_cast<int>(face)]; }
  // An impermeable plane inside the grid (the top cap of an undrained specimen): the faces between
  // cell layers index - 1 and index along axis pass no Darcy flow and give no pressure gradient.
  // The water the grains carry still crosses it: a rigid cap moving in takes the water in its pores
  // along, so the sealed side loses the cap's whole volume, solid and pores, as under a real cap.
  // index in [1, n - 1]; clear_seals() opens them all again.
  void seal_faces(int axis, int index);
  // A rigid cap over the z plane `plane`, which it seals: the grains not flagged in `in_cap` (one
  // flag per particle of the last reset_pore_volume/advance) stay in the specimen below, and the
  // cap moves the water under the whole plane as a piston (SpecimenUnderCap; CapPressure is the
  // matching force). Takes the current pore volumes as PV(t-1) with them so held.
  void hold_specimen_under_cap(int plane, std::vector<char> in_cap);
  // The y sides are a membrane draped over the grains (MembraneSurface; MembranePressure is the
  // matching force) over the cell layers below z plane top_plane: from here on the water between
  // the surface and the grid's y boundaries is outside the specimen. Its volume at the particles'
  // positions is taken with the pore volumes as PV(t-1), without a pressure change.
  void enclose_in_membrane(const ParticleArrays& particles, int top_plane, double median_radius, double largest_diameter);
  bool has_membrane() const { return membrane_.has_value(); }
  const MembraneSurface* membrane() const { return membrane_ ? &*membrane_ : nullptr; }
  // Volume outside the membrane in a cell (0 without one) [m^3].
  double outside_membrane(std::size_t cell) const { return membrane_ ? membrane_->outside()[cell] : 0.0; }
  // The cell whose water a specimen grain at x is in: the cell holding x, or below a held cap.
  std::size_t specimen_cell(const Vec3& x) const {
    const std::size_t cell = grid_.cell_containing(x);
    return under_cap_ ? under_cap_->specimen_cell(grid_, cell) : cell;
  }
  // Opens every sealed plane, lets a held specimen's grains go and takes the membrane off (same
  // PV(t-1) rule: the pore volumes they leave become PV(t-1), the pressures stay).
  void clear_seals();
  // Sources. An inflow rate [m^3/s] of water entering the cell (negative withdraws); a prescribed
  // excess pressure holds the cell at P and supplies whatever flows to its neighbours.
  void set_inflow(std::size_t cell, double rate);
  void set_prescribed_pressure(std::size_t cell, double pressure);
  void clear_prescribed_pressure(std::size_t cell);
  bool is_prescribed(std::size_t cell) const { return prescribed_[cell]; }

  // State. set_pressure sets an initial or restarted excess pressure of a free cell.
  void set_pressure(std::size_t cell, double pressure);
  // Solid and pore volumes from the particles, taken as the reference PV(t-1) without any pressure
  // change (start of a run, or particles added/removed). Throws if a cell has no pore volume.
  void reset_pore_volume(const ParticleArrays& particles);
  // Continuing a run: the pore volumes of its last step (pore_volumes()) become PV(t-1), so the
  // next advance() is the one the uninterrupted run would take. Throws std::invalid_argument if
  // the count differs from the grid's cells or a volume is not in (0, cell volume].
  void restore_pore_volume(const std::vector<double>& pore);
  bool has_pore_volume() const { return have_pore_volume_; }
  // One water step of length dt to the particles' current positions: eq. (1) for the pore volume
  // change, Darcy flow, sources. The water the skeleton carries comes from the grains' mean
  // velocities over dt (displacement / dt; over one DEM step, the particles' half-step velocities,
  // which the first form takes). Throws std::runtime_error if the explicit update would need more
  // than the allowed sub-steps (message gives the stable step), or if a cell loses all pore volume.
  void advance(const ParticleArrays& particles, double dt) { advance(particles, particles.velocity, dt); }
  void advance(const ParticleArrays& particles, const std::vector<Vec3>& mean_velocity, double dt);

  // Stability limit of one explicit step at the current pore volumes and cell permeabilities:
  // min over cells of 2 (PV/Ew) / (sum of face conductances + those to free neighbours);
  // h^2 / (6 c) with c = k Ew / (gamma_w n) for an interior cell of uniform k. Infinite when k = 0.
  double explicit_stable_time_step() const;
  // Sub-steps the explicit update takes for a step dt; throws (naming the limit) above the maximum.
  int explicit_substeps(double dt) const;

  // Per cell (flat index, see CellGrid).
  double pressure(std::size_t cell) const { return pressure_[cell]; }
  const std::vector<double>& pressures() const { return pressure_; }
  double solid_volume(std::size_t cell) const { return geometry_.cell_solid[cell]; }
  double pore_volume(std::size_t cell) const { return pore_[cell]; }
  const std::vector<double>& pore_volumes() const { return pore_; }
  // Of the cell's part inside the membrane, if there is one.
  double porosity(std::size_t cell) const { return pore_[cell] / (grid_.cell_volume() - outside_membrane(cell)); }
  // PV / V_solid; +infinity for a cell without solid.
  double void_ratio(std::size_t cell) const;
  // Pressure gradient [Pa/m] on each cell's side of its low and high face per axis: interior
  // (P_high - P_low) / h times 2 k_other / (k_own + k_other), the gradient in the cell's own half
  // that carries the face's Darcy flux (1 for equal k); drained face P over h/2; impermeable 0.
  void face_pressure_gradients(std::vector<Vec3>& low, std::vector<Vec3>& high) const;
  // Each particle's volume in each cell, from the last reset_pore_volume/advance.
  const ParticleCellShares& particle_shares() const { return geometry_.shares; }

  const WaterVolumeBalance& balance() const { return balance_; }
  // Implicit steps the conjugate gradient solved, and its iterations over them (the other
  // implicit steps took the direct LDL^T).
  long long iterated_implicit_steps() const { return iterated_steps_; }
  long long conjugate_gradient_iterations() const { return cg_iterations_; }
  void reset_balance() { balance_ = {}; }

 private:
  struct Face {
    std::size_t a, b;  // b is a's neighbour on the + side of axis
    int axis;
  };
  struct DrainedFace {
    std::size_t cell;
    int axis, side;  // side -1: the face at the low end of axis, +1: the high end
  };
  struct ImplicitSolver;

  void rebuild_topology();
  // geometry_, a held specimen folded in
  void sweep(const ParticleArrays& particles, const std::vector<Vec3>& mean_velocity, double dt, bool with_flux);
  void compute_pore_volume();  // from geometry_
  void compute_carried_water(double dt);
  void explicit_step(const std::vector<double>& old_pore, double dt);
  void implicit_step(const std::vector<double>& old_pore, double dt);
  // The implicit step's conjugate gradient, where the matrix's condition bounds it (see the .cpp);
  // false: the direct solve is to run.
  bool iterate_implicit_step(ImplicitSolver& s, const std::vector<double>& storage, double dt);
  std::unique_ptr<ImplicitSolver> make_implicit_solver() const;  // for the current faces and prescribed cells
  // Per-cell k from the current porosities and the faces' conductances from them.
  void update_conductances();
  double stable_step_for(const std::vector<double>& pore) const;
  int substeps_for(double dt, double limit) const;
  bool has_neighbour(std::size_t cell, int axis, int side, std::size_t& neighbour) const;
  bool is_sealed(std::size_t cell, int axis, int side) const;  // the face on that side is sealed

  CellGrid grid_;
  WaterParameters params_;
  WaterUpdate update_;
  WaterTransport transport_ = WaterTransport::WithSkeleton;
  double porosity_cap_ = 0.6;
  int max_explicit_substeps_ = 100;
  int threads_ = 1;
  bool drained_[6] = {false, false, false, false, false, false};
  std::vector<char> sealed_[3];  // per axis, per face plane 0..n: 1 if sealed
  std::optional<SpecimenUnderCap> under_cap_;
  std::optional<MembraneSurface> membrane_;
  bool have_pore_volume_ = false;

  std::vector<double> pressure_, pore_, inflow_;
  std::vector<double> old_pore_;  // PV(t-1) during advance()
  std::vector<double> carried_;  // water carried into each cell by the skeleton this step
  WaterGeometry geometry_;  // solid volumes, shares and face sections of the last sweep
  std::vector<char> prescribed_;
  std::vector<Face> faces_;                // face-adjacent pairs that conduct, each physical face once
  std::vector<Face> carrying_faces_;       // all face-adjacent pairs, sealed ones too: carried water
  std::vector<DrainedFace> drained_faces_;
  std::vector<double> flow_;               // scratch for the explicit update
  CellPermeability permeability_law_;
  std::vector<double> cell_k_;             // k per cell [m/s]
  // Conductance [m^3 / (s Pa)] of each faces_ entry, k_f h / gamma_w with k_f the harmonic mean of
  // the two cells' k (two half-cells in series), and of each drained face, 2 k h / gamma_w.
  std::vector<double> face_conductance_, drained_conductance_;
  std::unique_ptr<ImplicitSolver> solver_;
  std::vector<double> storage_;            // scratch for the implicit update: PV(t-1) / Ew per row
  long long iterated_steps_ = 0, cg_iterations_ = 0;
  WaterVolumeBalance balance_;
};

}  // namespace liqdem
