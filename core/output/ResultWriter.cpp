#include "core/output/ResultWriter.hpp"

#include <set>
#include <stdexcept>
#include <type_traits>

#include "core/output/ResultLayout.hpp"

namespace liqdem {

// Rows of one series kept in memory until a whole chunk can be written.
struct ResultWriter::SeriesBuffer {
  std::string group;                  // "/series/<name>" or "/cells/<name>"
  std::vector<std::string> columns;   // series: one 1-D dataset per column; cells: empty
  std::size_t width = 0;              // values per record
  std::vector<double> times;
  std::vector<double> values;         // row-major, width per record
};

namespace {

// A name is one or more '/'-separated parts (a stage's series are "<stage>/<series>"); ','
// separates the names in a series' "columns" attribute.
void check_name(const std::string& what, const std::string& name) {
  bool ok = !name.empty() && name.find(',') == std::string::npos;
  for (std::size_t begin = 0; ok && begin <= name.size();) {
    const std::size_t end = std::min(name.find('/', begin), name.size());
    const std::string part = name.substr(begin, end - begin);
    ok = !part.empty() && part != "." && part != "..";
    begin = end + 1;
  }
  if (!ok)
    throw std::invalid_argument(what + " name '" + name +
                                "' must be non-empty '/'-separated parts without ',', '.' or '..'");
}

static_assert(std::is_same_v<std::underlying_type_t<ParticleType>, std::uint8_t>,
              "type datasets store ParticleType codes as uint8");

std::vector<std::uint8_t> type_codes(const std::vector<ParticleType>& types) {
  return {reinterpret_cast<const std::uint8_t*>(types.data()),
          reinterpret_cast<const std::uint8_t*>(types.data() + types.size())};
}

template <class T>
std::vector<T> gather(const std::vector<T>& all, std::span<const std::size_t> selection) {
  if (selection.empty()) return all;
  std::vector<T> picked;
  picked.reserve(selection.size());
  for (const auto i : selection) picked.push_back(all[i]);
  return picked;
}

template <class Data>
void write_with_units(Hdf5File& file, const std::string& path, const Data& data,
                      const std::string& units, int gzip_level) {
  file.write(path, data, gzip_level);
  file.set_attribute(path, "units", units);
}

}  // namespace

ResultWriter::ResultWriter(std::filesystem::path file, ResultOptions options)
    : file_(std::move(file), Hdf5File::Access::Create), options_(options) {
  if (options_.series_chunk_rows == 0)
    throw std::invalid_argument("ResultOptions::series_chunk_rows must be at least 1");
  file_.set_attribute("/", "layout", std::string("liqdem result 2 (docs/results.md)"));
}

ResultWriter::~ResultWriter() {
  if (!open_) return;
  try {
    flush();
  } catch (...) {  // a destructor cannot report; close() is the way to see the error
  }
}

void ResultWriter::flush() {
  for (auto& [path, buffer] : series_) write_buffer(*buffer);
  file_.flush();
}

void ResultWriter::close() {
  flush();
  open_ = false;
  file_.close();
}

void ResultWriter::write_case(const std::string& case_json_text) {
  file_.write_string(result_layout::case_text, case_json_text);
  file_.set_attribute(result_layout::case_text, "format", std::string("json"));
}

ResultWriter::SeriesBuffer& ResultWriter::series_buffer(const std::string& path,
                                                        std::size_t width) {
  const auto found = series_.find(path);
  if (found == series_.end())
    throw std::invalid_argument("result series '" + path + "' was not declared");
  auto& buffer = *found->second;
  if (width != buffer.width)
    throw std::invalid_argument("result series '" + path + "' takes " +
                                std::to_string(buffer.width) + " values per record, got " +
                                std::to_string(width));
  return buffer;
}

void ResultWriter::write_buffer(SeriesBuffer& buffer) {
  if (buffer.times.empty()) return;
  file_.append<double>(buffer.group + "/time", buffer.times);
  if (buffer.columns.empty()) {
    file_.append<double>(buffer.group + "/values", buffer.values);
  } else {
    std::vector<double> column(buffer.times.size());
    for (std::size_t c = 0; c < buffer.width; ++c) {
      for (std::size_t r = 0; r < column.size(); ++r) column[r] = buffer.values[r * buffer.width + c];
      file_.append<double>(buffer.group + "/" + buffer.columns[c], column);
    }
  }
  buffer.times.clear();
  buffer.values.clear();
}

void ResultWriter::declare_series(const std::string& name,
                                  const std::vector<SeriesColumn>& columns) {
  check_name("series", name);
  const std::string group = std::string(result_layout::series) + "/" + name;
  if (series_.contains(group)) throw std::invalid_argument("series '" + name + "' declared twice");
  if (columns.empty()) throw std::invalid_argument("series '" + name + "' has no columns");
  std::set<std::string> seen{"time"};
  std::string listed;
  for (const auto& c : columns) {
    check_name("series '" + name + "' column", c.name);
    if (!seen.insert(c.name).second)
      throw std::invalid_argument("series '" + name + "': column '" + c.name +
                                  "' is repeated or named 'time'");
    listed += (listed.empty() ? "" : ",") + c.name;
  }
  const ExtendibleLayout layout{0, options_.series_chunk_rows, options_.gzip_level};
  file_.create_group(group);
  file_.set_attribute(group, "columns", listed);
  file_.create_extendible<double>(group + "/time", layout);
  file_.set_attribute(group + "/time", "units", std::string("s"));
  auto buffer = std::make_unique<SeriesBuffer>();
  buffer->group = group;
  for (const auto& c : columns) {
    file_.create_extendible<double>(group + "/" + c.name, layout);
    file_.set_attribute(group + "/" + c.name, "units", c.units);
    buffer->columns.push_back(c.name);
  }
  buffer->width = columns.size();
  series_.emplace(group, std::move(buffer));
}

void ResultWriter::append_series(const std::string& name, double time,
                                 std::span<const double> values) {
  auto& buffer = series_buffer(std::string(result_layout::series) + "/" + name, values.size());
  buffer.times.push_back(time);
  buffer.values.insert(buffer.values.end(), values.begin(), values.end());
  if (buffer.times.size() >= options_.series_chunk_rows) write_buffer(buffer);
}

void ResultWriter::declare_cell_series(const std::string& name,
                                       const std::vector<CellIndex>& cells,
                                       const std::string& units) {
  check_name("cell series", name);
  const std::string group = std::string(result_layout::cells) + "/" + name;
  if (series_.contains(group))
    throw std::invalid_argument("cell series '" + name + "' declared twice");
  if (cells.empty()) throw std::invalid_argument("cell series '" + name + "' has no cells");
  std::vector<std::int32_t> flat;
  for (const auto& c : cells) flat.insert(flat.end(), c.begin(), c.end());
  file_.write<std::int32_t>(group + "/cells", std::span<const std::int32_t>(flat),
                            {cells.size(), 3});
  file_.set_attribute(group + "/cells", "meaning", std::string("(j, k, l) index of each column"));
  file_.create_extendible<double>(group + "/time",
                                  {0, options_.series_chunk_rows, options_.gzip_level});
  file_.set_attribute(group + "/time", "units", std::string("s"));
  file_.create_extendible<double>(group + "/values",
                                  {cells.size(), options_.series_chunk_rows, options_.gzip_level});
  file_.set_attribute(group + "/values", "units", units);
  auto buffer = std::make_unique<SeriesBuffer>();
  buffer->group = group;
  buffer->width = cells.size();
  series_.emplace(group, std::move(buffer));
}

void ResultWriter::append_cell_series(const std::string& name, double time,
                                      std::span<const double> values) {
  auto& buffer = series_buffer(std::string(result_layout::cells) + "/" + name, values.size());
  buffer.times.push_back(time);
  buffer.values.insert(buffer.values.end(), values.begin(), values.end());
  if (buffer.times.size() >= options_.series_chunk_rows) write_buffer(buffer);
}

std::size_t ResultWriter::write_snapshot(double time, const ParticleArrays& particles,
                                         std::span<const std::size_t> selection,
                                         const std::string& stage) {
  for (const auto i : selection)
    if (i >= particles.size())
      throw std::invalid_argument("snapshot selection names particle " + std::to_string(i) +
                                  " of " + std::to_string(particles.size()));
  const std::size_t k = snapshots_;
  const std::string group = result_layout::snapshot_group(k);
  const int z = options_.gzip_level;
  file_.create_group(group);
  write_with_units(file_, group + "/position", gather(particles.position, selection), "m", z);
  write_with_units(file_, group + "/radius", gather(particles.radius, selection), "m", z);
  write_with_units(file_, group + "/velocity", gather(particles.velocity, selection), "m/s", z);
  write_with_units(file_, group + "/angular_velocity",
                   gather(particles.angular_velocity, selection), "rad/s", z);
  write_with_units(file_, group + "/type", type_codes(gather(particles.type, selection)), "1", z);
  const std::size_t count = selection.empty() ? particles.size() : selection.size();
  if (!selection.empty()) {
    std::vector<std::int32_t> index(selection.begin(), selection.end());
    write_with_units(file_, group + "/index", index, "1", z);
  }
  file_.set_attribute(group, "time", time);
  file_.set_attribute(group, "count", static_cast<std::int64_t>(count));
  if (!stage.empty()) file_.set_attribute(group, "stage", stage);
  ++snapshots_;
  if (options_.write_xdmf) {
    if (!xdmf_)
      xdmf_ = std::make_unique<XdmfWriter>(XdmfWriter::beside(path()),
                                           path().filename().string());
    xdmf_->add({group, time, count, !selection.empty()});
    xdmf_->write();
  }
  return k;
}

void ResultWriter::write_final_state(const RestartState& state) {
  const auto& p = state.particles;
  const std::size_t n = p.size();
  const std::pair<const char*, std::size_t> sizes[] = {
      {"position", p.position.size()},   {"velocity", p.velocity.size()},
      {"angular_velocity", p.angular_velocity.size()}, {"force", p.force.size()},
      {"torque", p.torque.size()},       {"mass", p.mass.size()},
      {"inv_mass", p.inv_mass.size()},   {"inv_inertia", p.inv_inertia.size()},
      {"type", p.type.size()},           {"group", p.group.size()}};
  for (const auto& [field, size] : sizes)
    if (size != n)
      throw std::invalid_argument("final state: particles." + std::string(field) + " has " +
                                  std::to_string(size) + " entries, radius has " +
                                  std::to_string(n));
  for (const auto& [name, array] : state.arrays) {
    const std::size_t size = std::visit([](const auto& v) { return v.size(); }, array.values);
    if (name.empty() || array.columns == 0 || size % array.columns != 0)
      throw std::invalid_argument("final state array '" + name + "': " + std::to_string(size) +
                                  " values are not whole rows of " +
                                  std::to_string(array.columns) + " (and a name is needed)");
  }
  if (file_.exists(result_layout::final_state)) file_.remove(result_layout::final_state);
  const std::string f = result_layout::final_particles;
  file_.create_group(f);
  write_with_units(file_, f + "/position", p.position, "m", 0);
  write_with_units(file_, f + "/velocity", p.velocity, "m/s", 0);
  write_with_units(file_, f + "/angular_velocity", p.angular_velocity, "rad/s", 0);
  write_with_units(file_, f + "/force", p.force, "N", 0);
  write_with_units(file_, f + "/torque", p.torque, "N*m", 0);
  write_with_units(file_, f + "/radius", p.radius, "m", 0);
  write_with_units(file_, f + "/mass", p.mass, "kg", 0);
  write_with_units(file_, f + "/inv_mass", p.inv_mass, "1/kg", 0);
  write_with_units(file_, f + "/inv_inertia", p.inv_inertia, "1/(kg*m^2)", 0);
  write_with_units(file_, f + "/type", type_codes(p.type), "1", 0);
  write_with_units(file_, f + "/group", p.group, "1", 0);
  const std::string s = result_layout::final_arrays;
  file_.create_group(s);
  for (const auto& [name, array] : state.arrays) {
    const std::string path = s + "/" + name;
    const std::size_t columns = array.columns;  // clang 14 cannot capture a structured binding
    std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          const std::size_t rows = values.size() / columns;
          const std::vector<std::size_t> dims =
              columns == 1 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, columns};
          file_.write<T>(path, std::span<const T>(values), dims);
        },
        array.values);
    file_.set_attribute(path, "units", array.units);
  }
  for (const auto& [name, value] : state.values) file_.set_attribute(s, name, value);
  file_.set_attribute(result_layout::final_state, "time", state.time);
  file_.set_attribute(result_layout::final_state, "step", state.step);
  file_.set_attribute(result_layout::final_state, "count", static_cast<std::int64_t>(n));
  file_.flush();
}

void ResultWriter::write_diagnostics(const std::map<std::string, AttributeValue>& values) {
  file_.create_group(result_layout::diagnostics);
  for (const auto& [name, value] : values)
    file_.set_attribute(result_layout::diagnostics, name, value);
}

}  // namespace liqdem
