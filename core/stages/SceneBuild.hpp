#pragma once
#include <memory>
#include <optional>

#include "core/integration/Simulation.hpp"
#include "core/output/RestartState.hpp"
#include "core/scene/CaseDescription.hpp"
#include "core/water/PoreWaterCoupling.hpp"

namespace liqdem {

// A case's scene made runnable: the simulation holds only what the case declared (walls it
// names, the water grid only when /scene/water exists).
struct RunnableScene {
  std::unique_ptr<Simulation> sim;
  PoreWaterCoupling* water = nullptr;  // owned by sim; null for a dry case
};

// From the case's particle generation, or from `start` (a result's final state) when given.
RunnableScene build_scene(const CaseDescription& c, const RestartState* start, int threads);

// The stage's water parameters and drained faces (the scene's with the stage's replacements).
void apply_stage_water(PoreWaterCoupling& water, const WaterSpec& spec);

// Whether a source is on at time_since_origin: start <= time - origin < end.
bool source_on(const CellSource& source, double time_since_origin);

// Turns each source on while start <= time - origin < end, off otherwise.
void apply_water_sources(PoreWaterCoupling& water, const std::vector<CellSource>& sources,
                         double time_since_origin);

// The state a later case continues from: particles, contact springs, pore pressures and the
// last pore volumes (PV(t-1) of the next water step).
RestartState final_state(const Simulation& sim, const PoreWaterCoupling* water);

}  // namespace liqdem
