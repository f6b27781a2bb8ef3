#pragma once
// Reads a result file written by ResultWriter (layout in docs/results.md): for restarting a case
// from /final, for plots and quick looks, and for tests.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/output/Hdf5File.hpp"
#include "core/output/RestartState.hpp"
#include "core/output/ResultWriter.hpp"

namespace liqdem {

struct SeriesData {
  struct Column {
    std::string name;
    std::string units;
    std::vector<double> values;
  };
  std::vector<double> time;     // s
  std::vector<Column> columns;  // in declaration order
};

struct CellSeriesData {
  std::vector<double> time;      // s
  std::vector<CellIndex> cells;
  std::string units;
  std::vector<double> values;    // row-major time x cells
};

struct SnapshotData {
  double time = 0.0;
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  std::vector<double> radius;
  std::vector<ParticleType> type;
  std::vector<std::int32_t> index;  // empty unless the snapshot is a selection
};

class ResultReader {
 public:
  explicit ResultReader(const std::filesystem::path& file);  // read-only

  const Hdf5File& file() const { return file_; }

  std::string case_text() const;
  std::vector<std::string> series_names() const;
  SeriesData series(const std::string& name) const;
  std::vector<std::string> cell_series_names() const;
  CellSeriesData cell_series(const std::string& name) const;
  std::size_t snapshot_count() const;
  SnapshotData snapshot(std::size_t k) const;
  bool has_final_state() const;
  // Throws Hdf5Error naming the dataset when arrays disagree in length or a type code is unknown.
  RestartState final_state() const;
  std::map<std::string, AttributeValue> diagnostics() const;

 private:
  std::vector<std::string> names_in(const std::string& group) const;
  // Names ("<stage>/<series>") of the groups under `group` that hold a "time" dataset.
  std::vector<std::string> series_leaves(const std::string& group, const std::string& prefix) const;

  Hdf5File file_;
};

}  // namespace liqdem
