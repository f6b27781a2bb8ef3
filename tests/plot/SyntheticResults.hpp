#pragma once
// Small result files shaped like the paper's three scenes (packing, torsion shear, boiling),
// with records per stage (/series/<stage>/<series>, /cells/<stage>/<name>, snapshots with their
// stage) written through ResultWriter as the stages write them, for the plotting tests.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/output/ResultWriter.hpp"

namespace liqdem::test {

struct ColumnData {
  std::string name, units;
  std::vector<double> values;
};

// /series/<stage>/<name>, one row per time.
inline void write_stage_series(ResultWriter& writer, const std::string& stage,
                               const std::string& name, const std::vector<double>& time,
                               const std::vector<ColumnData>& columns) {
  const std::string series = stage + "/" + name;
  std::vector<SeriesColumn> declared;
  for (const auto& c : columns) declared.push_back({c.name, c.units});
  writer.declare_series(series, declared);
  for (std::size_t t = 0; t < time.size(); ++t) {
    std::vector<double> row;
    for (const auto& c : columns) row.push_back(c.values.at(t));
    writer.append_series(series, time[t], row);
  }
}

// /cells/<stage>/<name> with value(t, c) for every time and cell.
template <class Value>
void write_stage_cells(ResultWriter& writer, const std::string& stage, const std::string& name,
                       const std::vector<CellIndex>& cells, const std::string& units,
                       const std::vector<double>& time, Value value) {
  const std::string series = stage + "/" + name;
  writer.declare_cell_series(series, cells, units);
  for (const double t : time) {
    std::vector<double> row;
    for (std::size_t c = 0; c < cells.size(); ++c) row.push_back(value(t, c));
    writer.append_cell_series(series, t, row);
  }
}

inline std::vector<double> times(double from, double to, double step) {
  std::vector<double> t;
  for (std::size_t i = 0; from + i * step <= to + 1e-12; ++i) t.push_back(from + i * step);
  return t;
}

template <class F>
std::vector<double> map(const std::vector<double>& t, F f) {
  std::vector<double> out;
  for (const double x : t) out.push_back(f(x));
  return out;
}

inline std::string example_case(const std::string& name) {
  std::ifstream in(std::filesystem::path(LIQDEM_SOURCE_DIR) / "examples" / name);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Packing into water (paper Fig. 3): pore pressure rises while grains fall, then dissipates;
// the void ratio falls to its packed value.
inline void write_packing_records(ResultWriter& writer, const std::string& stage) {
  const auto t = times(0.0, 0.5, 0.01);
  write_stage_cells(writer, stage, "excess_pore_pressure", {{3, 2, 0}, {3, 2, 1}, {3, 2, 2}}, "Pa", t,
                    [](double s, std::size_t c) {
                      return 400.0 * (3.0 - c) / 3.0 * (s / 0.08) * std::exp(1.0 - s / 0.08);
                    });
  write_stage_cells(
      writer, stage, "void_ratio", {{3, 2, 0}, {3, 2, 1}, {3, 2, 2}}, "1", t,
      [](double s, std::size_t c) { return 0.7 + 0.02 * c + 0.9 * std::exp(-s / 0.1); });
  write_stage_series(writer, stage, "kinetic_energy", t,
                     {{"kinetic_energy", "J",
                       map(t, [](double s) { return 1e-3 * (s / 0.05) * std::exp(-s / 0.05); })}});
  write_stage_series(
      writer, stage, "bed_height", t,
      {{"bed_height", "m", map(t, [](double s) { return 0.06 + 0.04 * std::exp(-s / 0.1); })}});
}

// Particles on a small lattice: base (type 1) at the bottom, loading plate (type 2) on top,
// the plate shifted by dx.
inline ParticleArrays torsion_particles(double dx) {
  ParticleArrays p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 10; ++i) {
        const bool plate = k == 5;
        p.add(Vec3(0.002 + 0.004 * i + (plate ? dx : 0.0), 0.002 + 0.004 * j, 0.002 + 0.004 * k),
              0.0019, 2650.0);
        p.type.back() = k == 0  ? ParticleType::Base
                        : plate ? ParticleType::LoadingPlate
                                : ParticleType::Free;
      }
  return p;
}

constexpr double shear_start = 0.5, shear_frequency = 10.0, plate_height = 0.04,
                 strain_amplitude = 0.01;

inline double plate_displacement(double t) {
  return strain_amplitude * plate_height *
         std::sin(2.0 * std::numbers::pi * shear_frequency * (t - shear_start));
}

// Undrained strain-controlled cyclic shear of a loose specimen (paper Fig. 5): ru builds up,
// the effective stress and the shear-stress amplitude decay.
inline void write_shear_records(ResultWriter& writer, const std::string& stage) {
  const auto t = times(shear_start, shear_start + 0.4, 0.001);
  const auto ru = [](double s) { return 0.97 * (1.0 - std::exp(-(s - shear_start) / 0.1)); };
  write_stage_series(writer, stage, "shear_displacement", t,
                     {{"shear_displacement", "m", map(t, plate_displacement)}});
  write_stage_series(writer, stage, "shear_strain", t,
                     {{"shear_strain", "1",
                       map(t, [](double s) { return plate_displacement(s) / plate_height; })}});
  write_stage_series(
      writer, stage, "shear_stress", t,
      {{"shear_stress", "Pa", map(t, [&](double s) {
          return 20000.0 * (1.0 - ru(s)) *
                 std::sin(2.0 * std::numbers::pi * shear_frequency * (s - shear_start) + 0.3);
        })}});
  write_stage_series(writer, stage, "pore_pressure_ratio", t, {{"ru", "1", map(t, ru)}});
  write_stage_series(writer, stage, "effective_normal_stress", t,
                     {{"effective_normal_stress", "Pa",
                       map(t, [&](double s) { return 50000.0 * (1.0 - ru(s)); })}});
  write_stage_series(writer, stage, "plate_position", t,
                     {{"x", "m", map(t, [](double s) { return 0.02 + plate_displacement(s); })},
                      {"z", "m", map(t, [&](double s) { return 0.022 - 0.001 * ru(s); })}});
}

// Water injected below the middle of the bed (paper Fig. 7): pore pressure and void ratio rise
// most in the injected cell; the selected particles above it are lifted.
inline void write_boiling_records(ResultWriter& writer, const std::string& stage) {
  const auto t = times(0.5, 1.5, 0.01);
  const std::vector<CellIndex> cells{{3, 3, 1}, {3, 3, 2}, {1, 3, 1}};
  const auto rise = [](double s) { return 1.0 - std::exp(-(s - 0.5) / 0.2); };
  write_stage_cells(writer, stage, "excess_pore_pressure", cells, "Pa", t,
                    [&](double s, std::size_t c) { return 2000.0 * rise(s) / (1.0 + 2.0 * c); });
  write_stage_cells(writer, stage, "void_ratio", cells, "1", t,
                    [&](double s, std::size_t c) { return 0.7 + 0.5 * rise(s) / (1.0 + 2.0 * c); });
}

// The 16 particles tracked in the boiling stage, lifted by up to 8 mm over the injected cell.
inline ParticleArrays boiling_particles(double t) {
  ParticleArrays p;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 4; ++i) {
      const double x = 0.006 + 0.004 * i;
      const double lift = 0.008 * (t - 0.5) * std::exp(-std::pow((x - 0.012) / 0.005, 2));
      p.add(Vec3(x, 0.014, 0.006 + 0.004 * k + lift), 0.0008, 2650.0);
    }
  return p;
}

// pack + shear, as examples/torsion_loose.json records them, with plate snapshots.
inline void write_torsion_result(const std::filesystem::path& path, bool with_snapshots = true) {
  ResultWriter writer(path);
  writer.write_case(example_case("torsion_loose.json"));
  if (with_snapshots)
    for (const double t : {0.5, 0.525, 0.55})
      writer.write_snapshot(t, torsion_particles(plate_displacement(t)), {}, "shear");
  write_packing_records(writer, "pack");
  write_shear_records(writer, "shear");
  writer.close();
}

// pack + inject, as examples/boiling.json records them, with snapshots of selected particles.
inline void write_boiling_result(const std::filesystem::path& path) {
  ResultWriter writer(path);
  writer.write_case(example_case("boiling.json"));
  const std::vector<std::size_t> all{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  for (const double t : {0.5, 1.0, 1.5})
    writer.write_snapshot(t, boiling_particles(t), all, "inject");
  write_packing_records(writer, "pack");
  write_boiling_records(writer, "inject");
  writer.close();
}

// Only a packing stage (examples/packing_loose.json).
inline void write_packing_result(const std::filesystem::path& path) {
  ResultWriter writer(path);
  writer.write_case(example_case("packing_loose.json"));
  write_packing_records(writer, "pack");
  writer.close();
}

}  // namespace liqdem::test
