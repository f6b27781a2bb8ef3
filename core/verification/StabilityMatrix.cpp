#include "core/verification/StabilityMatrix.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "core/integration/EnergyBalance.hpp"
#include "core/integration/HealthCheck.hpp"
#include "core/output/ResultReader.hpp"
#include "core/scene/CaseDescription.hpp"
#include "core/stages/StagedCaseRun.hpp"

namespace liqdem::verification {

namespace {

using json = nlohmann::json;

// The test-size bed of tests/scene/data/packing_small.json: 288 elements, 4 x 3 x 8 cells.
json base_scene() {
  return {{"domain", {{"cell_size", 0.005}, {"cell_counts", {4, 3, 8}}, {"periodic_x", true}}},
          {"particles",
           {{"density", 2650},
            {"lattice", {{"counts", {6, 4, 12}}, {"spacing", 0.0033}, {"jitter", 0.02}}},
            {"radius", {{"median", 0.001}, {"log_std", 0.2}, {"clip", {0.0007, 0.0015}}}},
            {"seed", 3}}},
          {"material",
           {{"young_modulus", 5e7}, {"poisson_ratio", 0.25}, {"damping_ratio", 0.3}, {"friction", 0.5},
            {"wall_friction", 0.3}}},
          {"water", {{"bulk_modulus", 2.2e8}, {"permeability", 1e-7}, {"drained_faces", json::array()}}},
          {"walls", {"y_lo", "y_hi", "base"}},
          {"threads", 1}};
}

// Packing as packing_small.json packs: in the paper's packing water (small Ew, large k, drained
// top, so the grains settle fast) with friction 0.6.
json packing_case(const std::string& name, double duration) {
  return {{"name", name},
          {"scene", base_scene()},
          {"stages",
           {{{"type", "packing"},
             {"name", "pack"},
             {"friction", 0.6},
             {"water", {{"bulk_modulus", 2e6}, {"permeability", 0.1}, {"drained_faces", {"top"}}}},
             {"end", {{"time", duration}}},
             {"records", {{"interval", 0.005}, {"series", {"kinetic_energy"}}}}}}}};
}

// A case that continues the packed specimen (its start_from is set by the caller) with one stage.
json packed_specimen_case(const std::string& name, json stage) {
  json scene = base_scene();
  scene["particles"] = {{"density", 2650}};
  return {{"name", name}, {"scene", scene}, {"stages", json::array({std::move(stage)})}};
}

// Strain-controlled undrained torsion of the packed specimen: consolidation, then one cycle.
json torsion_case(const std::string& name, double pressure, double frequency, double consolidation = 0.01) {
  return packed_specimen_case(
      name, {{"type", "torsion_shear"},
             {"name", "shear"},
             {"vertical_stress", pressure},
             {"confining_pressure", pressure},
             {"consolidation_time", consolidation},
             {"control", {{"mode", "strain"}, {"amplitude", 0.01}, {"frequency", frequency}, {"cycles", 1}}},
             {"drainage", "undrained"},
             {"records", {{"interval", 0.005}, {"series", {"shear_stress", "pore_pressure_ratio"}}}}});
}

// The packed specimen held under gravity in the scene's water, with the material of the cell.
json hold_case(const std::string& name, double duration) {
  return packed_specimen_case(name, {{"type", "hold"},
                                     {"name", "hold"},
                                     {"end", {{"time", duration}}},
                                     {"records", {{"interval", 0.001}, {"series", {"kinetic_energy"}}}}});
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

StabilityCell packing_cell(const std::string& name, double duration, const std::function<void(json&)>& change) {
  StabilityCell cell{name, packing_case(name, duration), false};
  change(cell.case_json);
  return cell;
}

// A packing cell named by the state it reaches: "packing to a formed bed" runs kFormedBedTime (the
// 288 grains dropped from the lattice lie in a bed 11 mm high, coordination number 4.6; the
// stability specimen packs on until it settles, at 0.42 s); a shorter one says how much of the packing it
// covers, since the grains are still falling and the bed has not formed.
constexpr double kFormedBedTime = 0.3;
StabilityCell packing_span_cell(const std::string& what, double duration, const std::function<void(json&)>& change) {
  if (duration < kFormedBedTime)
    return packing_cell("packing, first " + number(duration) + " s (bed not formed), " + what, duration, change);
  return packing_cell("packing to a formed bed (" + number(kFormedBedTime) + " s), " + what, kFormedBedTime, change);
}

void set_water(json& c, double Ew, double k, const char* update) {
  c["scene"]["water"]["bulk_modulus"] = Ew;
  c["scene"]["water"]["permeability"] = k;
  c["scene"]["water"]["update"] = update;
}

// Radii with max / min = ratio around the base's largest radius (1.5 mm), so the lattice holds them.
void set_radius_ratio(json& c, double ratio) {
  const double r_max = 0.0015, r_min = r_max / ratio;
  c["scene"]["particles"]["radius"] = {
      {"median", std::sqrt(r_min * r_max)}, {"log_std", ratio > 1 ? 0.5 * std::log(ratio) : 0.0}, {"clip", {r_min, r_max}}};
}

}  // namespace

double stable_overlap_limit() { return kMaxOverlapRatio; }

std::vector<StabilityCell> stability_cells(bool full) {
  std::vector<StabilityCell> cells;
  // The full matrix packs the base's stiffnesses to a formed bed; the small
  // one, and the stiffest grains and widest radius range, which step 10-40x finer, cover only the
  // packing's start, which their names say.
  const double t_pack = full ? kFormedBedTime : 0.02;
  const double t_start = full ? 0.03 : 0.02;
  const double t_stiff = full ? 0.01 : 0.001;
  const double t_hold = full ? 0.02 : 0.005;
  const std::vector<double> moduli = full ? std::vector<double>{1e6, 1e7, 5e7, 1e9, 1e10, 7e10} : std::vector<double>{1e6, 7e10};
  for (double E : moduli) {
    cells.push_back(packing_span_cell("E " + number(E) + " Pa", E > 1e10 ? t_stiff : E > 5e7 ? t_start : t_pack,
                                      [&](json& c) { c["scene"]["material"]["young_modulus"] = E; }));
    // Packing cells barely touch within their short time; the packed bed, held with the cell's
    // stiffness, is all contacts.
    const std::string name = "packed bed held, E " + number(E) + " Pa";
    StabilityCell held{name, hold_case(name, E > 1e10 ? t_stiff : t_hold), true};
    held.case_json["scene"]["material"]["young_modulus"] = E;
    cells.push_back(std::move(held));
  }
  // The water's axes on the packed bed held at rest under gravity.
  const std::vector<double> water_moduli = full ? std::vector<double>{1e5, 2.2e7, 2.2e9} : std::vector<double>{1e5, 2.2e9};
  const std::vector<double> permeabilities = full ? std::vector<double>{1e-8, 1e-4, 1.0} : std::vector<double>{1e-8, 1.0};
  for (const char* update : {"explicit", "implicit"})
    for (double Ew : water_moduli)
      for (double k : permeabilities) {
        if (!full && ((Ew == 1e5) != (k == 1e-8))) continue;  // small: the two corners only
        const std::string name = "packed bed held, Ew " + number(Ew) + " Pa, k " + number(k) + " m/s, " + update;
        StabilityCell cell{name, hold_case(name, t_hold), true};
        set_water(cell.case_json, Ew, k, update);
        cells.push_back(std::move(cell));
      }
  // Packing in water that cannot drain while the grains fall is refused (RunLimits.hpp,
  // kMaxUndrainedPackingRatio): the scene's water, k 1e-7 m/s, in which the bed blew up. The
  // full matrix packs the same water at k 1e-4 m/s, which passes the limit and runs stably, its
  // grains sinking slowly through water that drains only through them.
  cells.push_back(packing_cell("packing in the scene's water (Ew 2.2e8 Pa, k 1e-7 m/s), not the packing water",
                               kFormedBedTime, [](json& c) { c["stages"][0].erase("water"); }));
  if (full)
    cells.push_back(packing_cell("packing 0.3 s in sealed water of Ew 2.2e8 Pa, k 1e-4 m/s (grains settle slowly, no bed forms)",
                                 kFormedBedTime, [](json& c) {
      c["stages"][0].erase("water");
      c["scene"]["water"]["permeability"] = 1e-4;
    }));
  const std::vector<double> ratios = full ? std::vector<double>{1, 2, 5, 10} : std::vector<double>{10};
  for (double ratio : ratios)
    cells.push_back(packing_span_cell("radius ratio " + number(ratio), ratio > 5 ? t_stiff : ratio > 1 ? t_start : t_pack,
                                      [&](json& c) { set_radius_ratio(c, ratio); }));
  cells.push_back(packing_cell("radius ratio 10, E 7e10 Pa, 0.3 s packing", 0.3, [](json& c) {
    set_radius_ratio(c, 10);
    c["scene"]["material"]["young_modulus"] = 7e10;
  }));
  cells.push_back(packing_span_cell("E 7e10 Pa, Ew 2.2e9 Pa, k 1 m/s, implicit", t_stiff, [](json& c) {
    c["scene"]["material"]["young_modulus"] = 7e10;
    set_water(c, 2.2e9, 1.0, "implicit");
  }));
  cells.push_back(packing_cell("time step 1e-4 s requested (E 5e7 Pa)", t_pack,
                               [](json& c) { c["scene"]["time_step"] = {{"value", 1e-4}}; }));
  // Torsion: undrained on the packed bed, the y walls given way to the confining pressure and the
  // specimen sealed under its cap. The small matrix keeps one cell that runs and one refused.
  const std::vector<double> pressures = full ? std::vector<double>{1e4, 2e4, 1e5, 1e6} : std::vector<double>{2e4, 1e6};
  const std::vector<double> stiff = full ? std::vector<double>{1e6, 5e7, 7e10} : std::vector<double>{1e6, 5e7};
  for (double E : stiff)
    for (double Pc : pressures) {
      const std::string name = "torsion, Pc " + number(Pc) + " Pa, E " + number(E) + " Pa";
      const bool stiff_grains = E > 1e10;
      StabilityCell cell{name, stiff_grains ? torsion_case(name, Pc, 500, 0.002) : torsion_case(name, Pc, 50), true};
      cell.case_json["scene"]["material"]["young_modulus"] = E;
      cells.push_back(std::move(cell));
    }
  if (full)
    for (double f : {5.0, 50.0, 500.0}) {
      const double rate = 2 * M_PI * f * 0.01;  // peak shear strain rate, amplitude 0.01
      const std::string name = "torsion, strain rate " + number(rate) + " 1/s (" + number(f) + " Hz), 2e4 Pa";
      cells.push_back({name, torsion_case(name, 2e4, f), true});
    }
  return cells;
}

void pack_stability_specimen(const std::filesystem::path& result) {
  // Until settled (0.42 s): a torsion stage refuses a bed still moving.
  json c = packing_case("stability_specimen", 0.6);
  c["stages"][0]["end"]["settling"] = {{"kinetic_energy_ratio", 1e-5}, {"min_time", 0.05}};
  RunOptions o;
  o.result_file = result;
  run_staged_case(parse_case(c), c, o);
}

StabilityOutcome run_stability_cell(const StabilityCell& cell, const std::filesystem::path& scratch_dir,
                                    const std::filesystem::path& specimen) {
  StabilityOutcome out;
  out.cell = cell.name;
  json c = cell.case_json;
  if (cell.from_packed) c["start_from"] = {{"result", specimen.string()}};
  std::string file;
  for (char ch : cell.name) file += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  RunOptions o;
  o.result_file = scratch_dir / (file + ".h5");
  o.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::vector<CaseError> errors = validate_case(c);
    if (!errors.empty()) {
      out.verdict = StabilityVerdict::Refused;
      out.message = errors.front().path + ": " + errors.front().message;
    } else {
      const RunSummary summary = run_staged_case(parse_case(c), c, o);
      out.steps = summary.steps;
      const auto d = ResultReader(o.result_file).diagnostics();
      out.max_overlap_ratio = std::get<double>(d.at("max_overlap_ratio"));
      out.energy_residual = std::get<double>(d.at("energy_residual"));
      const bool sound = std::isfinite(out.max_overlap_ratio) && out.max_overlap_ratio < stable_overlap_limit() &&
                         std::isfinite(out.energy_residual) && out.energy_residual <= kEnergyGrowthMargin;
      out.verdict = sound ? StabilityVerdict::Stable : StabilityVerdict::Failed;
      std::ostringstream msg;
      msg << summary.steps << " steps of " << std::get<double>(d.at("dt_s")) << " s; largest overlap "
          << out.max_overlap_ratio << " r; energy residual " << out.energy_residual;
      // A packing cell shows how far the bed formed (no figure while no grain bears load).
      if (const auto z = d.find("pack/coordination_number"); z != d.end())
        msg << "; coordination number " << std::get<double>(z->second);
      out.message = msg.str();
    }
  } catch (const std::invalid_argument& e) {
    out.verdict = StabilityVerdict::Refused;
    out.message = e.what();
  } catch (const std::exception& e) {
    out.verdict = StabilityVerdict::Failed;
    out.message = e.what();
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::error_code ignored;
  std::filesystem::remove(o.result_file, ignored);
  return out;
}

const char* verdict_name(StabilityVerdict v) {
  switch (v) {
    case StabilityVerdict::Stable: return "stable";
    case StabilityVerdict::Refused: return "refused";
    case StabilityVerdict::Failed: return "FAILED";
  }
  return "";
}

std::string stability_markdown(const std::vector<StabilityOutcome>& outcomes, bool full) {
  std::ostringstream out;
  out << "## Stability matrix (" << (full ? "full" : "small") << ")\n\n"
      << "Short runs of real cases through `run_case` (base: the 288-element test bed of "
         "tests/scene/data/packing_small.json, E 5e7 Pa, Ew 2.2e8 Pa, k 1e-7 m/s, implicit water, packed in the paper's "
         "packing water Ew 2e6 Pa, k 0.1 m/s; held and torsion cells start from that bed packed; torsion cells "
         "shear that bed packed, undrained, one strain cycle of amplitude 0.01 at 50 Hz after 0.01 s consolidation; for "
         "E above 1e10 Pa, 500 Hz after 0.002 s; a packing cell runs to a formed bed (its coordination number listed) or, named "
         "\"first ... s\", only the start of the packing, to keep the matrix within minutes). "
         "Stable: the "
         "run ended with no blow-up (HealthCheck every 100 steps: finite state, no grain thrown out, overlap below "
      << stable_overlap_limit() << " r, energy growth below " << kEnergyGrowthMargin
      << " of the energy moved), largest overlap and energy residual as listed. Refused: stopped before the first "
         "step with the message shown.\n\n"
      << "| cell | outcome | wall time (s) | detail |\n|---|---|---:|---|\n";
  for (const StabilityOutcome& o : outcomes) {
    std::string detail = o.message;
    for (char& ch : detail)
      if (ch == '|' || ch == '\n') ch = ' ';
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.2f", o.wall_seconds);
    out << "| " << o.cell << " | " << verdict_name(o.verdict) << " | " << wall << " | " << detail << " |\n";
  }
  return out.str();
}

}  // namespace liqdem::verification
