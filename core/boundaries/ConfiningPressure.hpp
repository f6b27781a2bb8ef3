#pragma once
#include "core/integration/StepModel.hpp"

namespace liqdem {

// The paper's prescribed-force boundary, eq. (3): Fc = Pc * pi * r_i^2 on each outermost element,
// pushing type 3 (y = lo side) towards +y and type 4 (y = hi side) towards -y. It replaces the
// rigid y walls of packing with the inner and outer cell pressures of the hollow cylinder.
class ConfiningPressure : public StepModel {
 public:
  explicit ConfiningPressure(double pressure);
  std::string name() const override { return "confining_pressure"; }
  void add_forces(StepContext& ctx) override;
  double pressure() const { return pressure_; }
  void set_pressure(double pressure);

 private:
  double pressure_;
};

}  // namespace liqdem
