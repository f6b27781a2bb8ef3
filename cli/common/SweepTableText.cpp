#include "cli/common/SweepTableText.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace liqdem::cli {

namespace {

std::string interval(const nlohmann::json& pair) {
  if (!pair.is_array() || !pair[0].is_number()) return "no interval";
  return "95 % [" + table_cell(pair[0], "%.3f") + ", " + table_cell(pair[1], "%.3f") + "]";
}

// N_L per specimen state over its seeds (tables written before the states existed have none).
void print_cycle_count_spreads(std::ostream& out, const nlohmann::json& table) {
  if (!table.contains("states")) return;
  const auto& states = table["states"];
  // A sweep without a torsion stage has no N_L to summarise.
  if (std::all_of(states.begin(), states.end(), [](const auto& s) { return s.at("children") == s.at("without_result"); })) return;
  out << "N_L over seeds, per state (mean and sd over the liquefied children; run-outs only bound N_L from below):\n";
  for (const auto& s : states) {
    std::string line = "  " + (s.at("values").empty() ? std::string("all children") : s.at("values").dump()) + ": " +
                       std::to_string(s.at("liquefied").get<int>()) + " of " + std::to_string(s.at("children").get<int>()) +
                       " liquefied, N_L mean " + table_cell(s.at("mean_cycles"), "%.3f") + " sd " +
                       table_cell(s.at("sd_cycles"), "%.3f") + " (min " + table_cell(s.at("min_cycles"), "%.3f") + ", max " +
                       table_cell(s.at("max_cycles"), "%.3f") + ")";
    if (s.at("run_outs").get<int>() > 0) {
      line += ", " + std::to_string(s.at("run_outs").get<int>()) + " run-outs (mean with them at their cycles run, a lower bound: " +
              table_cell(s.at("mean_cycles_lower_bound"), "%.3f") + ")";
    }
    if (s.at("without_result").get<int>() > 0) line += ", " + std::to_string(s.at("without_result").get<int>()) + " without a result";
    out << line << '\n';
  }
}

}  // namespace

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string table_cell(const nlohmann::json& value, const char* format) {
  if (value.is_number_float()) {
    char text[32];
    std::snprintf(text, sizeof text, format, value.get<double>());
    return text;
  }
  if (value.is_null()) return "-";
  return value.is_string() ? value.get<std::string>() : value.dump();
}

void print_sweep_table(std::ostream& out, const nlohmann::json& table) {
  std::string header = "child";
  for (const auto& axis : table.at("axes")) header += "  " + axis.get<std::string>();
  out << header << "  state  N_L  max_ru  max_DA_strain  wall_s  error\n";
  for (const auto& row : table.at("rows")) {
    std::string line = std::to_string(row.at("child").get<long long>());
    for (const auto& axis : table.at("axes")) line += "  " + table_cell(row.at("values").value(axis.get<std::string>(), nlohmann::json()));
    line += "  " + row.at("state").get<std::string>() + "  " + table_cell(row.at("cycles_to_liquefaction")) + "  " +
            table_cell(row.at("max_pore_pressure_ratio"), "%.3f") + "  " + table_cell(row.at("max_double_amplitude_strain"), "%.4f") +
            "  " + table_cell(row.at("wall_seconds"), "%.1f") + "  " + table_cell(row.at("error"));
    out << line << '\n';
  }
  print_cycle_count_spreads(out, table);
  const auto& curve = table.at("curve");
  const auto& fit = curve.at("fit");
  if (!fit.is_object()) {
    out << "resistance curve: " << curve.value("note", std::string("no fit")) << '\n';
    return;
  }
  out << "resistance curve: CSR = " << table_cell(fit.at("a"), "%.4f") << " N^-" << table_cell(fit.at("b"), "%.4f")
      << " from " << fit.at("points") << " liquefied children (b: standard error " << table_cell(fit.at("se_b"), "%.4f")
      << ", bootstrap over " << curve.at("bootstrap").at("over").get<std::string>() << " " << interval(fit.at("b_interval_95"))
      << ")\n";
  for (const auto& crr : curve.at("crr")) {
    out << "  CRR at N_L = " << table_cell(crr.at("cycles"), "%g") << ": " << table_cell(crr.at("value"), "%.4f") << ", "
        << interval(crr.at("interval_95")) << '\n';
  }
}

}  // namespace liqdem::cli
