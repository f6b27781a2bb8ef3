#pragma once
#include <functional>
#include <vector>

#include "core/integration/StepModel.hpp"

namespace liqdem {

// The paper's prescribed-force boundary, eq. (3): Fc = (Pc - u) * pi * r_i^2 on each outermost
// element, pushing type 3 (y = lo side) towards +y and type 4 (y = hi side) towards -y. It replaces
// the rigid y walls of packing with the inner and outer cell pressures of the hollow cylinder;
// u is the pore pressure behind the membrane (zero for a dry specimen), one value for the whole
// membrane: the fixed cells reach past the moving membrane, and a side cell that grains leave goes
// into a suction that would pull the membrane in further, a feedback a real specimen does not have.
//
// The paper types the outermost elements once. Here they are chosen again every step: the free
// elements are binned in (x, z) columns of area pi r_median^2 (so one element per column carries
// about Pc times its share of the side area) and the lowest-y and highest-y element of each column
// become types 3 and 4. A grain that surfaces as the specimen deforms is confined at once, and one
// that sinks into the specimen stops being pushed, so no grain is squeezed out or driven through.
class ConfiningPressure : public StepModel {
 public:
  using MembranePorePressure = std::function<double()>;

  // column: edge of the (x, z) columns [m]; pore_pressure: the excess pore pressure behind the
  // membrane, read once per step (after the water's update), or empty for a dry specimen.
  ConfiningPressure(double pressure, double column, MembranePorePressure pore_pressure = {});
  std::string name() const override { return "confining_pressure"; }
  void add_forces(StepContext& ctx) override;
  double pressure() const { return pressure_; }
  void set_pressure(double pressure);

  // Marks the outermost free elements of each column as types 3 / 4 (and the rest free).
  void select_outermost(ParticleArrays& p, const Domain& d);

 private:
  double pressure_;
  double column_;
  MembranePorePressure pore_pressure_;
  std::vector<int> lowest_, highest_;  // per column: element index, or -1
};

}  // namespace liqdem
