#include "core/stages/TorsionShearStage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/boundaries/ConfiningPressure.hpp"
#include "core/stages/ElementTyping.hpp"

namespace liqdem {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// Double-amplitude shear strain: the largest peak-to-peak strain within one loading cycle.
struct DoubleAmplitude {
  long cycle = -1;
  double lo = 0, hi = 0, largest = 0;
  void add(long k, double strain) {
    if (k != cycle) {
      cycle = k;
      lo = hi = strain;
    }
    lo = std::min(lo, strain);
    hi = std::max(hi, strain);
    largest = std::max(largest, hi - lo);
  }
};

// Pore-volume weighted mean excess pressure of the cells whose centres lie in the specimen
// (between the base and the plate level).
double specimen_pore_pressure(const PoreWaterGrid& grid, double base_z, double top_z) {
  double sum = 0, volume = 0;
  const CellGrid& cells = grid.cells();
  for (std::size_t c = 0; c < cells.cell_count(); ++c) {
    const double z = cells.centre(c).z();
    if (z < base_z || z > top_z) continue;
    sum += grid.pressure(c) * grid.pore_volume(c);
    volume += grid.pore_volume(c);
  }
  return volume > 0 ? sum / volume : 0.0;
}

}  // namespace

double torsion_shear_duration(const TorsionShearLoading& l) {
  return l.consolidation_time + l.control.cycles / l.control.frequency;
}

void run_torsion_shear_stage(StageRun& run, const StageSpec& stage, const TorsionShearLoading& load) {
  Simulation& sim = run.sim;
  const Domain& d = sim.domain();
  const double base_z = d.lo.z();
  const double d_max = 2 * *std::max_element(sim.particles().radius.begin(), sim.particles().radius.end());
  const double packed_height = bed_surface_height(sim.particles(), base_z, 2 * d_max);
  TorsionTyping typing;
  typing.base_z = base_z;
  typing.plate_level = base_z + load.plate_level * packed_height;
  typing.y_lo = d.lo.y();
  typing.y_hi = d.hi.y();
  typing.tolerance = load.touch_tolerance;
  const TypedElements typed = assign_torsion_types(sim.particles(), typing);
  // A plate that does not cover the specimen would push single grains into it.
  const double plate_cover = typed.plate.size() * d_max * d_max / (d.size().x() * d.size().y());
  if (plate_cover < 0.5)
    throw std::invalid_argument("stage '" + stage.name + "': only " + std::to_string(typed.plate.size()) +
                                " elements lie above the plate level, too few to cover the specimen; "
                                "lower plate_level (now " + std::to_string(load.plate_level) + ")");

  // The y walls give way to the cell pressures; the base wall stays under the fixed base.
  std::vector<PlaneWall> kept;
  for (PlaneWall& w : sim.walls())
    if (std::abs(w.normal.y()) < 0.5) kept.push_back(std::move(w));
  sim.walls() = std::move(kept);
  auto confining = std::make_unique<ConfiningPressure>(0.0);
  ConfiningPressure& cell_pressure = *confining;
  sim.add_model(std::move(confining));

  sim.remove_groups();
  sim.add_group(RigidGroup::fixed("base", typed.base));
  const double area = d.size().x() * d.size().y();
  const double specimen_height = typing.plate_level - base_z;
  RigidGroup plate;
  plate.name = "loading_plate";
  plate.members = typed.plate;
  // The stresses rise linearly over the first half of the consolidation: applied at once they
  // would slam the light plate into the bed.
  const double t_load = sim.time();
  const double ramp = 0.5 * load.consolidation_time;
  auto load_fraction = [=](double t) { return ramp > 0 ? std::min(1.0, (t - t_load) / ramp) : 1.0; };
  const double t_cycles = sim.time() + load.consolidation_time;
  const double f = load.control.frequency;
  const bool strain_control = std::holds_alternative<StrainControl>(load.control.mode);
  plate.prescribed_velocity[1] = [](double) { return 0.0; };
  if (strain_control) {
    const double u_amp = std::get<StrainControl>(load.control.mode).amplitude * specimen_height;
    plate.prescribed_velocity[0] = [=](double t) {
      return t < t_cycles ? 0.0 : u_amp * kTwoPi * f * std::cos(kTwoPi * f * (t - t_cycles));
    };
  }
  const std::size_t plate_group = sim.add_group(std::move(plate));
  const double tau_amp = strain_control
                             ? 0.0
                             : std::get<StressControl>(load.control.mode).cyclic_stress_ratio * load.vertical_stress;

  double plate_mass = 0;
  Vec3 plate_start = Vec3::Zero();
  for (std::uint32_t i : typed.plate) {
    plate_mass += sim.particles().mass[i];
    plate_start += sim.particles().mass[i] * sim.particles().position[i];
  }
  plate_start /= plate_mass;

  // Consolidation drains through the top, as a laboratory specimen does before its valves close.
  const bool undrained = load.drainage == Drainage::Undrained;
  if (run.water && undrained) run.water->grid().set_drained(DomainFace::ZHigh, true);

  double displacement = 0, plate_dz = 0;  // plate motion since the stage start
  double sigma0 = load.vertical_stress;   // effective vertical stress when the cycles start
  double ru = 0, tau = 0, sigma_eff = load.vertical_stress, max_ru = 0;
  bool cycling = false, liquefied = false;
  double cycles_to_liquefaction = -1;
  DoubleAmplitude da;
  const double g_z = sim.gravity().z();

  auto soil_vertical_stress = [&] {
    const RigidGroup& g = sim.groups()[plate_group];
    return (g.member_force.z() - plate_mass * g_z) / area;
  };
  auto start_cycles = [&] {
    cycling = true;
    if (load.drainage == Drainage::ConstantVolume) {
      RigidGroup& g = sim.groups()[plate_group];
      g.prescribed_velocity[2] = [](double) { return 0.0; };
      sigma0 = soil_vertical_stress();
    }
    if (run.water) {
      PoreWaterGrid& grid = run.water->grid();
      if (undrained) grid.set_drained(DomainFace::ZHigh, false);
      for (std::size_t c = 0; c < grid.cells().cell_count(); ++c)
        if (!grid.is_prescribed(c)) grid.set_pressure(c, 0.0);
      grid.reset_pore_volume(sim.particles());
    }
    run.diagnostics[stage.name + "/consolidation_settlement_m"] = -plate_dz;
    displacement = 0;
  };
  auto measure = [&] {
    const RigidGroup& g = sim.groups()[plate_group];
    tau = -g.member_force.x() / area;
    if (run.water && undrained) {
      const double u = specimen_pore_pressure(run.water->grid(), base_z, typing.plate_level);
      sigma_eff = load.vertical_stress - u;
      ru = cycling ? u / sigma0 : 0.0;
    } else {
      sigma_eff = soil_vertical_stress();
      ru = cycling ? 1.0 - sigma_eff / sigma0 : 0.0;
    }
  };

  SeriesProbe probe = [&](Series s) -> std::optional<std::vector<double>> {
    switch (s) {
      case Series::PlatePosition: return std::vector<double>{plate_start.x() + displacement, plate_start.z() + plate_dz};
      case Series::ShearDisplacement: return std::vector<double>{displacement};
      case Series::ShearStrain: return std::vector<double>{displacement / specimen_height};
      case Series::ShearStress: return std::vector<double>{tau};
      case Series::PorePressureRatio: return std::vector<double>{ru};
      case Series::EffectiveNormalStress: return std::vector<double>{sigma_eff};
      default: return std::nullopt;
    }
  };
  StageRecorder recorder(run, stage, probe);
  const double dt = sim.time_step();
  const double ran = run_stage_steps(run, recorder, torsion_shear_duration(load), [&](double) {
    RigidGroup& g = sim.groups()[plate_group];
    displacement += g.velocity.x() * dt;
    plate_dz += g.velocity.z() * dt;
    const double fraction = load_fraction(sim.time());
    g.external_force.z() = -fraction * load.vertical_stress * area;
    cell_pressure.set_pressure(fraction * load.confining_pressure);
    if (!cycling && sim.time() >= t_cycles) start_cycles();
    if (!strain_control && cycling)
      sim.groups()[plate_group].external_force.x() = tau_amp * area * std::sin(kTwoPi * f * (sim.time() - t_cycles));
    measure();
    if (!cycling) return false;
    const double cycles = (sim.time() - t_cycles) * f;
    da.add(static_cast<long>(std::floor(cycles)), displacement / specimen_height);
    max_ru = std::max(max_ru, ru);
    if (!liquefied && (ru >= load.liquefaction.pore_pressure_ratio ||
                       da.largest >= load.liquefaction.double_amplitude_strain)) {
      liquefied = true;
      cycles_to_liquefaction = cycles;
    }
    return liquefied && load.liquefaction.stop;
  });
  const std::string key = stage.name + "/";
  run.diagnostics[key + "time_s"] = ran;
  run.diagnostics[key + "liquefied"] = std::int64_t{liquefied};
  run.diagnostics[key + "cycles_to_liquefaction"] = cycles_to_liquefaction;
  run.diagnostics[key + "max_pore_pressure_ratio"] = max_ru;
  run.diagnostics[key + "max_double_amplitude_strain"] = da.largest;
  run.diagnostics[key + "specimen_height_m"] = specimen_height;
  run.diagnostics[key + "plate_elements"] = static_cast<std::int64_t>(typed.plate.size());
  run.diagnostics[key + "base_elements"] = static_cast<std::int64_t>(typed.base.size());
  run.diagnostics[key + "side_elements"] = static_cast<std::int64_t>(typed.side_lo.size() + typed.side_hi.size());
}

}  // namespace liqdem
