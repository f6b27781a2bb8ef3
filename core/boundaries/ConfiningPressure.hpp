#pragma once
#include <vector>

#include "core/step/StepModel.hpp"

namespace liqdem {

// The paper's prescribed-force boundary, eq. (3): Fc = Pc * pi * r_i^2 on each outermost element,
// pushing type 3 (y = lo side) towards +y and type 4 (y = hi side) towards -y. It replaces the
// rigid y walls of packing with the inner and outer cell pressures of the hollow cylinder. In
// water the membrane also holds the pore water in, which pushes back with u pi r_i^2
// (MembranePressure), so a side element carries the paper's (Pc - u) pi r_i^2.
//
// The paper types the outermost elements once. Here they are chosen again every step: the free
// elements are binned in (x, z) columns of area pi r_median^2 (so one element per column carries
// about Pc times its share of the side area) and the lowest-y and highest-y element of each column
// become types 3 and 4. A grain that surfaces as the specimen deforms is confined at once, and one
// that sinks into the specimen stops being pushed, so no grain is squeezed out or driven through.
// Only grains within one largest radius of the side's envelope (the median outer extent over
// the columns) count: in a column the specimen does not fill, the outermost grain is inside it.
// Eq. (3)'s loaded area: sum of pi r^2 over the side elements (types 3 and 4) [m^2].
double side_loaded_area(const ParticleArrays& particles);

class ConfiningPressure : public StepModel {
 public:
  // column: edge of the (x, z) columns [m].
  ConfiningPressure(double pressure, double column);
  std::string name() const override { return "confining_pressure"; }
  StepPhase phase() const override { return StepPhase::BoundaryLoad; }
  bool runs_inside_parallel_region() const override { return true; }
  void add_forces(StepContext& ctx) override;
  double pressure() const { return pressure_; }
  void set_pressure(double pressure);

  // Marks the outermost free elements of each column as types 3 / 4 (and the rest free).
  void select_outermost(ParticleArrays& p, const Domain& d);
  // The sides' envelopes at the last selection: the median outer extent y of the columns'
  // lowest and highest elements [m].
  double envelope_lo() const { return envelope_lo_; }
  double envelope_hi() const { return envelope_hi_; }
  // The same columns' mean outer extent [m]: every column counts, where the median follows the
  // middle one.
  double mean_envelope_lo() const { return mean_lo_; }
  double mean_envelope_hi() const { return mean_hi_; }

 private:
  double pressure_;
  double column_;
  std::vector<int> lowest_, highest_;  // per column: element index, or -1
  std::vector<double> envelope_;       // scratch: the columns' outer extents on one side
  double envelope_lo_ = 0, envelope_hi_ = 0, mean_lo_ = 0, mean_hi_ = 0;
};

}  // namespace liqdem
