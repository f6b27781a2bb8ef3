#include "server/ResultSeriesJson.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/output/ResultReader.hpp"

namespace liqdem::service {

namespace {

bool holds(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string joined(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

nlohmann::json read_result_series(const std::filesystem::path& result_file, const std::string& name) {
  const ResultReader reader(result_file);
  const auto series_names = reader.series_names();
  if (holds(series_names, name)) {
    const auto data = reader.series(name);
    auto columns = nlohmann::json::array();
    for (const auto& column : data.columns) {
      columns.push_back({{"name", column.name}, {"units", column.units}, {"values", column.values}});
    }
    return {{"name", name}, {"kind", "series"}, {"time", data.time}, {"columns", columns}};
  }
  const auto cell_names = reader.cell_series_names();
  if (holds(cell_names, name)) {
    const auto data = reader.cell_series(name);
    auto rows = nlohmann::json::array();
    const auto width = data.cells.size();
    for (std::size_t t = 0; t < data.time.size() && width > 0; ++t) {
      rows.push_back(std::vector<double>(data.values.begin() + static_cast<std::ptrdiff_t>(t * width),
                                         data.values.begin() + static_cast<std::ptrdiff_t>((t + 1) * width)));
    }
    return {{"name", name}, {"kind", "cells"},   {"time", data.time},
            {"cells", data.cells}, {"units", data.units}, {"values", rows}};
  }
  throw std::invalid_argument("no series \"" + name + "\" in this result; series: " +
                              joined(series_names) + "; cell series: " + joined(cell_names));
}

}  // namespace liqdem::service
