#pragma once
#include <cstddef>
#include <vector>

#include "core/stages/Stage.hpp"
#include "core/stages/StageResults.hpp"

namespace liqdem {

// Paper Figs. 6-7: water injected into one cell (an inflow rate or a held pressure) raises the
// excess pore pressure around it until the grains above lift: sand boiling.
class BoilingStage {
 public:
  // Throws std::invalid_argument for a dry case.
  BoilingStage(StageRun& run, const StageSpec& spec, const BoilingLoading& loading);
  SeriesProbe probe() { return {}; }
  // Every step: the source's peak and mean driving pressure are taken over all of them.
  bool due(double) const { return true; }
  bool after_step(double stage_time);
  BoilingResult finish(double ran);

  // The bed above the source cell at the stage start, and the pressure it takes to lift it.
  struct Overburden {
    double surface_z;                 // bed surface (median column top), m
    double porosity;                  // bed porosity below the surface
    double critical_gradient;         // Terzaghi's (Gs - 1)(1 - n)
    double critical_pressure;         // i_c gamma_w (surface - source centre): lifts the column above
    std::vector<std::size_t> column;  // particles centred in the source's column, at or above it
  };

 private:
  StageRun& run_;
  const CellSource& source_;
  std::size_t cell_;  // the source's flat index
  double void_ratio_before_, injected_before_;
  Overburden over_;
  double column_z_before_;
  double peak_, driving_sum_ = 0;
  long long steps_ = 0;
};

}  // namespace liqdem
