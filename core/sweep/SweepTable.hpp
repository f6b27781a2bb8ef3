#pragma once
// The table of a sweep: per child its axis values, its state and the liquefaction diagnostics of
// its torsion stage (N_L or "not liquefied", max ru, max double-amplitude strain, wall time),
// with the resistance curve gathered from the rows; as JSON and as CSV.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/sweep/ResistanceCurve.hpp"
#include "core/sweep/SweepDocument.hpp"

namespace liqdem {

struct SweepRow {
  std::size_t child = 0;
  std::vector<nlohmann::json> values;  // one per axis
  std::optional<std::int64_t> job;     // the daemon's job id
  std::string state;                   // queued, running, succeeded, failed, cancelled
  std::string error;
  nlohmann::json run_case;     // what the child ran; its last torsion stage is reported
  nlohmann::json diagnostics;  // the result's /diagnostics as an object; null without a result
};

// {"axes": [names], "csr_axis": the axis over /stages/<k>/control/cyclic_stress_ratio or null,
//  "seed_axes": [the axes over seeds or start_from specimens], "rows": [...],
//  "curve": resistance_curve_json, "states": cycle_count_spread_json}. The seed groups of the
// curve are the rows with equal values on every other axis; the states, the rows with equal
// values on every axis but the seed axes.
nlohmann::json sweep_table_json(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows);
// One line per row: child, job, the axes, then the diagnostics; numbers in full precision.
std::string sweep_table_csv(const nlohmann::json& table);
// The liquefied and run-out rows of a table; throws std::invalid_argument for a document that
// is not a sweep table.
std::vector<CurvePoint> curve_points(const nlohmann::json& table);

// The attributes of a result file's /diagnostics as a JSON object.
nlohmann::json read_result_diagnostics(const std::filesystem::path& result_file);

}  // namespace liqdem
