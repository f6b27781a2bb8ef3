#pragma once
#include <cstdint>
#include <vector>

#include "core/integration/StepModel.hpp"
#include "core/water/PoreWaterGrid.hpp"

namespace liqdem {

// The pore water under a sealed cap plane pushes up every grain that crosses it:
// F_i = P_c (1 + r_f) s_if summed over the plane's faces f, with s_if the grain's section on f,
// P_c the excess pressure of the cell below f and r_f the water carried per unit solid flux
// across f (PoreWaterGrid::compute_carried_water). A grain moving down by dz takes
// (1 + r_f) s_if dz from that cell's water, so this is the force whose work the water's energy
// pays: without it the grains crossing the plane change the pressure that pushes the cap but
// feel none of it, an unsymmetric coupling that grows into a flutter. Summed over a rigid cap
// covering the plane it is P A. It runs after the water's update in the same step: the cap and
// the water below form a stiff spring, and a force one step late would pump energy into it.
class CapPressure : public StepModel {
 public:
  CapPressure(const PoreWaterGrid& grid, int plane, std::vector<std::uint32_t> cap_members);
  std::string name() const override { return "cap_pressure"; }
  // The water pushes only once the plane is sealed; the model is declared before, so that the
  // stage's time step already allows for it.
  void engage() { engaged_ = true; }
  void add_forces(StepContext& ctx) override;
  // Undrained stiffness per member, the larger of the rigid cap's, Ew A^2 (1 + r) / (PV_layer N),
  // and a lone grain's, Ew ((1 + r) pi r_p^2)^2 / PV_cell, r the carried-water ratio's bound.
  double added_stiffness(const ParticleArrays& particles) const override;

 private:
  struct Crossing {
    std::uint32_t particle;
    std::size_t face;   // the cell above the face, whose low face it is
    std::size_t below;  // the cell below it
    double area;
  };
  double carried_ratio_bound() const;
  const PoreWaterGrid& grid_;
  int plane_;
  std::vector<std::uint32_t> cap_members_;
  bool engaged_ = false;
  std::vector<Crossing> crossings_;   // scratch
  std::vector<double> face_solid_;    // scratch: solid section per face of the plane
};

}  // namespace liqdem
