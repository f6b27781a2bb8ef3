#include "core/stages/SceneBuild.hpp"


#include <stdexcept>

namespace liqdem {

namespace {

ParticleArrays generate_particles(const CaseDescription& c) {
  const ParticleGeneration& g = *c.scene.particles.generation;
  return g.lattice.generate(g.radius, c.scene.particles.density, g.seed);
}

std::unique_ptr<PoreWaterCoupling> make_water(const CaseDescription& c, const Domain& box) {
  const WaterSpec& w = *c.scene.water;
  WaterParameters params{w.bulk_modulus, w.permeability, w.unit_weight};
  PoreWaterGrid grid(box, c.scene.domain.cells->cell_size, params, w.update);
  grid.set_permeability_law(w.permeability_law);
  PoreWaterCouplingOptions options;
  options.form = w.seepage_force == SeepageForce::Consistent ? SeepageForceForm::BedVolume
                                                             : SeepageForceForm::ParticleVolume;
  auto coupling = std::make_unique<PoreWaterCoupling>(std::move(grid), options);
  apply_stage_water(*coupling, w);
  return coupling;
}

}  // namespace

RunnableScene build_scene(const CaseDescription& c, const RestartState* start, int threads) {
  const SceneSpec& s = c.scene;
  const Domain box = s.domain.box;
  ParticleArrays particles = start ? start->particles : generate_particles(c);
  std::vector<PlaneWall> walls;
  for (const WallSpec& w : s.walls) walls.emplace_back(w.name, w.point, w.normal);
  SimulationSettings settings;
  settings.gravity = s.gravity;
  settings.neighbour_skin = s.neighbour_skin.value_or(0.0);
  settings.time_step = s.time_step.value.value_or(0.0);
  settings.time_step_safety = s.time_step.safety_factor;
  settings.threads = threads > 0 ? threads : s.threads;
  RunnableScene scene;
  scene.sim = std::make_unique<Simulation>(box, std::move(particles), s.contact, std::move(walls), settings);
  if (s.water) {
    auto water = make_water(c, box);
    scene.water = water.get();
    if (start && start->arrays.count("water/pressure")) {
      const auto& p = std::get<std::vector<double>>(start->array("water/pressure").values);
      if (p.size() != water->grid().cells().cell_count())
        throw std::invalid_argument("start_from: the result's water grid has " + std::to_string(p.size()) +
                                    " cells, this case's has " +
                                    std::to_string(water->grid().cells().cell_count()));
      for (std::size_t cell = 0; cell < p.size(); ++cell) water->grid().set_pressure(cell, p[cell]);
      // Without them the first step would take the restored positions as reference and lose
      // the pore volume change of that step (results older than water/pore_volume).
      if (start->arrays.count("water/pore_volume"))
        water->grid().restore_pore_volume(std::get<std::vector<double>>(start->array("water/pore_volume").values));
    }
    scene.sim->add_model(std::move(water));
  }
  if (start) {
    ContactHistory h;
    if (start->arrays.count("contacts/pairs")) {
      h.pairs = std::get<std::vector<std::int32_t>>(start->array("contacts/pairs").values);
      h.shear = start->array("contacts/shear").to_vectors("contacts/shear");
    }
    for (std::size_t w = 0; w < s.walls.size(); ++w) {
      const std::string name = "walls/" + s.walls[w].name + "/shear";
      h.wall_shear.push_back(start->arrays.count(name) ? start->array(name).to_vectors(name)
                                                       : std::vector<Vec3>{});
    }
    scene.sim->restore_contact_history(std::move(h));
    scene.sim->resume_from(start->time, start->step);
  }
  return scene;
}

void apply_stage_water(PoreWaterCoupling& water, const WaterSpec& spec) {
  water.grid().set_parameters({spec.bulk_modulus, spec.permeability, spec.unit_weight});
  for (int f = 0; f < 6; ++f) {
    const auto face = static_cast<DomainFace>(f);
    if (water.grid().cells().is_periodic(f / 2)) continue;
    water.grid().set_drained(face, false);
  }
  for (DomainFace face : spec.drained_faces) water.grid().set_drained(face, true);
  water.set_coupling_interval(spec.coupling_interval);
}

bool source_on(const CellSource& s, double t) { return t >= s.start_time && t < s.end_time; }

void apply_water_sources(PoreWaterCoupling& water, const std::vector<CellSource>& sources,
                         double t) {
  PoreWaterGrid& grid = water.grid();
  for (const CellSource& s : sources) {
    const std::size_t cell = grid.cells().index(s.cell[0], s.cell[1], s.cell[2]);
    const bool on = source_on(s, t);
    if (const auto* rate = std::get_if<InflowRate>(&s.drive)) {
      grid.set_inflow(cell, on ? rate->value : 0.0);
    } else if (on) {
      grid.set_prescribed_pressure(cell, std::get<PrescribedPressure>(s.drive).value);
    } else if (grid.is_prescribed(cell)) {
      grid.clear_prescribed_pressure(cell);
    }
  }
}

RestartState final_state(const Simulation& sim, const PoreWaterCoupling* water) {
  RestartState state;
  state.time = sim.time();
  state.step = sim.steps_done();
  state.particles = sim.particles();
  const ContactHistory h = sim.contact_history();
  state.arrays["contacts/pairs"] = StateArray{h.pairs, 2, "1"};
  state.arrays["contacts/shear"] = StateArray::from_vectors(h.shear, "m");
  const std::vector<PlaneWall>& walls = sim.walls();
  for (std::size_t w = 0; w < walls.size(); ++w)
    state.arrays["walls/" + walls[w].name + "/shear"] = StateArray::from_vectors(h.wall_shear[w], "m");
  if (water) {
    state.arrays["water/pressure"] = StateArray{water->grid().pressures(), 1, "Pa"};
    if (water->grid().has_pore_volume())
      state.arrays["water/pore_volume"] = StateArray{water->grid().pore_volumes(), 1, "m^3"};
  }
  return state;
}

}  // namespace liqdem
