#include "core/output/ResultReader.hpp"

#include <functional>
#include <numeric>
#include <sstream>

#include "core/output/ResultLayout.hpp"

namespace liqdem {
namespace {

// Highest ParticleType code; a stored code above it comes from a newer or broken writer.
constexpr std::uint8_t last_type_code = static_cast<std::uint8_t>(ParticleType::SidePosY);

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::istringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  return parts;
}

[[noreturn]] void corrupt(const Hdf5File& file, const std::string& object,
             const std::string& reason) {
  throw Hdf5Error("HDF5 file '" + file.path().string() + "', object '" + object + "': " + reason);
}

}  // namespace

ResultReader::ResultReader(const std::filesystem::path& file)
    : file_(file, Hdf5File::Access::ReadOnly) {}

std::vector<std::string> ResultReader::names_in(const std::string& group) const {
  return file_.exists(group) ? file_.children(group) : std::vector<std::string>{};
}

std::string ResultReader::case_text() const { return file_.read_string(result_layout::case_text); }

std::vector<std::string> ResultReader::series_leaves(const std::string& group,
                                                     const std::string& prefix) const {
  std::vector<std::string> names;
  for (const std::string& child : names_in(group)) {
    const std::string path = group + "/" + child;
    if (!file_.is_group(path)) continue;
    if (file_.exists(path + "/time")) names.push_back(prefix + child);
    else
      for (std::string& leaf : series_leaves(path, prefix + child + "/")) names.push_back(std::move(leaf));
  }
  return names;
}

std::vector<std::string> ResultReader::series_names() const {
  return series_leaves(result_layout::series, "");
}

SeriesData ResultReader::series(const std::string& name) const {
  const std::string group = std::string(result_layout::series) + "/" + name;
  SeriesData data;
  data.time = file_.read<double>(group + "/time");
  for (const auto& column : split_commas(file_.attribute_string(group, "columns"))) {
    const std::string path = group + "/" + column;
    auto values = file_.read<double>(path);
    if (values.size() != data.time.size())
      corrupt(file_, path,
              std::to_string(values.size()) + " values for " + std::to_string(data.time.size()) +
                  " times");
    data.columns.push_back({column, file_.attribute_string(path, "units"), std::move(values)});
  }
  return data;
}

std::vector<std::string> ResultReader::cell_series_names() const {
  return series_leaves(result_layout::cells, "");
}

CellSeriesData ResultReader::cell_series(const std::string& name) const {
  const std::string group = std::string(result_layout::cells) + "/" + name;
  CellSeriesData data;
  data.time = file_.read<double>(group + "/time");
  const auto cells = file_.read<std::int32_t>(group + "/cells");
  for (std::size_t i = 0; i + 2 < cells.size(); i += 3)
    data.cells.push_back({cells[i], cells[i + 1], cells[i + 2]});
  data.units = file_.attribute_string(group + "/values", "units");
  data.values = file_.read<double>(group + "/values");
  if (data.values.size() != data.time.size() * data.cells.size())
    corrupt(file_, group + "/values",
            std::to_string(data.values.size()) + " values for " +
                std::to_string(data.time.size()) + " times x " +
                std::to_string(data.cells.size()) + " cells");
  return data;
}

std::size_t ResultReader::snapshot_count() const {
  return names_in(result_layout::snapshots).size();
}

SnapshotData ResultReader::snapshot(std::size_t k) const {
  const std::string group = result_layout::snapshot_group(k);
  SnapshotData s;
  s.time = file_.attribute_double(group, "time");
  s.position = file_.read_vec3(group + "/position");
  s.velocity = file_.read_vec3(group + "/velocity");
  s.angular_velocity = file_.read_vec3(group + "/angular_velocity");
  s.radius = file_.read<double>(group + "/radius");
  for (const auto code : file_.read<std::uint8_t>(group + "/type")) {
    if (code > last_type_code)
      corrupt(file_, group + "/type", "unknown particle type code " + std::to_string(code));
    s.type.push_back(static_cast<ParticleType>(code));
  }
  if (file_.exists(group + "/index")) s.index = file_.read<std::int32_t>(group + "/index");
  return s;
}

bool ResultReader::has_final_state() const { return file_.exists(result_layout::final_state); }

RestartState ResultReader::final_state() const {
  RestartState state;
  state.time = file_.attribute_double(result_layout::final_state, "time");
  state.step = file_.attribute_int(result_layout::final_state, "step");
  const std::string f = result_layout::final_particles;
  auto& p = state.particles;
  p.radius = file_.read<double>(f + "/radius");
  const std::size_t n = p.radius.size();
  const auto expect_n = [&](const std::string& field, std::size_t size) {
    if (size != n)
      corrupt(file_, f + "/" + field,
              std::to_string(size) + " entries, radius has " + std::to_string(n));
  };
  const auto vectors = [&](const std::string& field, std::vector<Vec3>& into) {
    into = file_.read_vec3(f + "/" + field);
    expect_n(field, into.size());
  };
  const auto scalars = [&](const std::string& field, std::vector<double>& into) {
    into = file_.read<double>(f + "/" + field);
    expect_n(field, into.size());
  };
  vectors("position", p.position);
  vectors("velocity", p.velocity);
  vectors("angular_velocity", p.angular_velocity);
  vectors("force", p.force);
  vectors("torque", p.torque);
  scalars("mass", p.mass);
  scalars("inv_mass", p.inv_mass);
  scalars("inv_inertia", p.inv_inertia);
  const auto codes = file_.read<std::uint8_t>(f + "/type");
  expect_n("type", codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) {
    if (codes[i] > last_type_code)
      corrupt(file_, f + "/type",
              "unknown particle type code " + std::to_string(codes[i]) + " at particle " +
                  std::to_string(i));
    p.type.push_back(static_cast<ParticleType>(codes[i]));
  }
  p.group = file_.read<std::int32_t>(f + "/group");
  expect_n("group", p.group.size());
  // The file holds the particles in id order (a simulation that reorders them writes them so).
  p.id.resize(n);
  std::iota(p.id.begin(), p.id.end(), 0u);

  const std::string root = result_layout::final_arrays;
  std::function<void(const std::string&)> collect = [&](const std::string& relative) {
    const std::string group = relative.empty() ? root : root + "/" + relative;
    for (const auto& child : file_.children(group)) {
      const std::string name = relative.empty() ? child : relative + "/" + child;
      const std::string path = root + "/" + name;
      if (file_.is_group(path)) {
        collect(name);
        continue;
      }
      StateArray array;
      const auto shape = file_.dims(path);
      array.columns = shape.size() == 2 ? shape[1] : 1;
      array.units = file_.attribute_string(path, "units");
      if (file_.holds<double>(path))
        array.values = file_.read<double>(path);
      else if (file_.holds<std::int32_t>(path))
        array.values = file_.read<std::int32_t>(path);
      else if (file_.holds<std::uint8_t>(path))
        array.values = file_.read<std::uint8_t>(path);
      else
        corrupt(file_, path, "a state array must hold float64, int32 or uint8");
      state.arrays.emplace(name, std::move(array));
    }
  };
  collect("");
  for (const auto& name : file_.attribute_names(root)) state.values[name] = file_.attribute(root, name);
  return state;
}

std::map<std::string, AttributeValue> ResultReader::diagnostics() const {
  std::map<std::string, AttributeValue> values;
  if (!file_.exists(result_layout::diagnostics)) return values;
  for (const auto& name : file_.attribute_names(result_layout::diagnostics))
    values[name] = file_.attribute(result_layout::diagnostics, name);
  return values;
}

}  // namespace liqdem
