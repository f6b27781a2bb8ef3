#include "core/sweep/SweepTable.hpp"

#include <cstdio>
#include <stdexcept>

#include "core/output/ResultReader.hpp"
#include "core/sweep/CycleCountSpread.hpp"

namespace liqdem {

namespace {

using nlohmann::json;

json diagnostic(const json& diagnostics, const std::string& name) {
  if (!diagnostics.is_object()) return {};
  const auto found = diagnostics.find(name);
  return found == diagnostics.end() ? json() : *found;
}

json row_json(const std::vector<SweepAxis>& axes, const SweepRow& row) {
  json values = json::object();
  for (std::size_t a = 0; a < axes.size() && a < row.values.size(); ++a) values[axes[a].name] = row.values[a];
  json out{{"child", row.child},
           {"job", row.job ? json(*row.job) : json()},
           {"values", values},
           {"state", row.state},
           {"stage", nullptr},
           {"cyclic_stress_ratio", nullptr},
           {"cycles_applied", nullptr},
           {"liquefied", nullptr},
           {"cycles_to_liquefaction", nullptr},
           {"max_pore_pressure_ratio", nullptr},
           {"max_double_amplitude_strain", nullptr},
           {"wall_seconds", diagnostic(row.diagnostics, "wall_time_s")},
           {"error", row.error.empty() ? json() : json(row.error)}};
  const auto stage_index = torsion_stage_index(row.run_case);
  if (!stage_index) return out;
  const auto& stage = row.run_case["stages"][*stage_index];
  const std::string name = stage.value("name", "");
  out["stage"] = name;
  if (const auto control = stage.find("control"); control != stage.end() && control->is_object()) {
    if (control->contains("cyclic_stress_ratio")) out["cyclic_stress_ratio"] = (*control)["cyclic_stress_ratio"];
    if (control->contains("cycles")) out["cycles_applied"] = (*control)["cycles"];
  }
  const auto cycles = diagnostic(row.diagnostics, name + "/cycles_to_liquefaction");
  if (cycles.is_number()) {
    const bool liquefied = cycles.get<double>() >= 0.0;
    out["liquefied"] = liquefied;
    out["cycles_to_liquefaction"] = liquefied ? cycles : json("not liquefied");
  }
  out["max_pore_pressure_ratio"] = diagnostic(row.diagnostics, name + "/max_pore_pressure_ratio");
  out["max_double_amplitude_strain"] = diagnostic(row.diagnostics, name + "/max_double_amplitude_strain");
  return out;
}

std::string csv_cell(const json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) {
    const auto& text = value.get_ref<const std::string&>();
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  }
  if (value.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value.get<double>());
    return text;
  }
  return value.dump();
}

const char* const kColumns[] = {"state", "cyclic_stress_ratio", "cycles_applied", "liquefied",
                                "cycles_to_liquefaction", "max_pore_pressure_ratio",
                                "max_double_amplitude_strain", "wall_seconds", "error"};

}  // namespace

json sweep_table_json(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows) {
  json names = json::array();
  for (const auto& axis : axes) names.push_back(axis.name);
  json csr_axis;
  for (const auto& axis : axes) {
    if (axis.pointer.ends_with("/control/cyclic_stress_ratio")) csr_axis = axis.name;
  }
  std::vector<std::string> seed_axes;
  for (const auto& axis : axes) {
    if (is_seed_axis_pointer(axis.pointer)) seed_axes.push_back(axis.name);
  }
  json table{{"axes", names}, {"csr_axis", csr_axis}, {"seed_axes", seed_axes}, {"rows", json::array()}};
  for (const auto& row : rows) table["rows"].push_back(row_json(axes, row));
  table["curve"] = resistance_curve_json(resistance_curve(curve_points(table)));
  table["states"] = cycle_count_spread_json(cycle_count_spreads(table, seed_axes));
  return table;
}

std::string sweep_table_csv(const json& table) {
  // Cells are appended one by one: "," + cell builds a temporary for each, and GCC 12 takes that
  // chain for an overlapping memcpy (-Wrestrict).
  std::string text = "child,job";
  const auto add = [&text](const std::string& cell) {
    text += ',';
    text += cell;
  };
  for (const auto& axis : table.at("axes")) add(csv_cell(axis));
  for (const char* column : kColumns) add(column);
  text += '\n';
  for (const auto& row : table.at("rows")) {
    text += csv_cell(row.at("child"));
    add(csv_cell(row.at("job")));
    for (const auto& axis : table.at("axes")) add(csv_cell(row.at("values").value(axis.get<std::string>(), json())));
    for (const char* column : kColumns) add(csv_cell(row.at(column)));
    text += '\n';
  }
  return text;
}

std::vector<CurvePoint> curve_points(const json& table) {
  if (!table.is_object() || !table.contains("rows") || !table["rows"].is_array() || !table.contains("axes")) {
    throw std::invalid_argument("not a sweep table: expected {\"axes\", \"rows\"} (liqdem sweep table --json)");
  }
  std::vector<CurvePoint> points;
  for (const auto& row : table["rows"]) {
    const auto& csr = row.at("cyclic_stress_ratio");
    const auto& liquefied = row.at("liquefied");
    if (!csr.is_number() || !liquefied.is_boolean()) continue;
    CurvePoint point;
    point.csr = csr.get<double>();
    if (liquefied.get<bool>()) point.cycles = row.at("cycles_to_liquefaction").get<double>();
    point.cycles_applied = row.at("cycles_applied").is_number() ? row.at("cycles_applied").get<double>() : 0.0;
    // The seed group: every axis value except the stress ratio's.
    json others = row.at("values");
    if (table.value("csr_axis", json()).is_string()) others.erase(table["csr_axis"].get<std::string>());
    point.seed_group = others.dump();
    points.push_back(std::move(point));
  }
  return points;
}

json read_result_diagnostics(const std::filesystem::path& result_file) {
  const ResultReader reader(result_file);
  json out = json::object();
  for (const auto& entry : reader.diagnostics()) {
    // By the pair, not a structured binding: clang 14 (the fuzz build) cannot capture bindings.
    std::visit([&](const auto& v) { out[entry.first] = v; }, entry.second);
  }
  return out;
}

}  // namespace liqdem
