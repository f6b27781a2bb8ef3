#pragma once
// Writes one run's result file in the layout documented in docs/results.md: /case, /series,
// /cells, /snapshots (with an XDMF file beside the .h5), /final and /diagnostics.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/output/Hdf5File.hpp"
#include "core/output/RestartState.hpp"
#include "core/output/XdmfWriter.hpp"

namespace liqdem {

struct SeriesColumn {
  std::string name;   // dataset name under /series/<series>/, e.g. "shear_stress"
  std::string units;  // e.g. "Pa"; "1" for dimensionless
};

using CellIndex = std::array<std::int32_t, 3>;  // (j, k, l) as the water grid numbers its cells

struct ResultOptions {
  std::size_t series_chunk_rows = 256;  // rows kept in memory per series before they are written
  int gzip_level = 4;                   // series and snapshots; 0 stores them uncompressed
  bool write_xdmf = true;               // <result>.xmf beside the file once a snapshot exists
};

class ResultWriter {
 public:
  // Creates (truncates) the file.
  explicit ResultWriter(std::filesystem::path file, ResultOptions options = {});
  // Writes buffered rows; an error at that point cannot be reported, so call close() first.
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  const std::filesystem::path& path() const { return file_.path(); }
  void flush();  // buffered rows to the file, then the file to disk
  void close();  // flush and release the file; the writer is unusable afterwards

  void write_case(const std::string& case_json_text);  // /case, the case as submitted

  // /series/<name>: a "time" dataset (s) and one dataset per column, grown row by row.
  void declare_series(const std::string& name, const std::vector<SeriesColumn>& columns);
  void append_series(const std::string& name, double time, std::span<const double> values);

  // /cells/<name>: "time" (T), "cells" (C x 3) and "values" (T x C) in the given units.
  void declare_cell_series(const std::string& name, const std::vector<CellIndex>& cells,
                           const std::string& units);
  void append_cell_series(const std::string& name, double time, std::span<const double> values);

  // /snapshots/<k> with k = 000000, 000001, ...; selection (particle indices) writes only those
  // particles and an "index" dataset naming them; a stage name goes in the "stage"
  // attribute. Returns k.
  std::size_t write_snapshot(double time, const ParticleArrays& particles,
                             std::span<const std::size_t> selection = {},
                             const std::string& stage = {});

  // /final; a second call replaces the first (a checkpoint), the file does not shrink.
  void write_final_state(const RestartState& state);

  // Attributes of /diagnostics; a key written again is replaced.
  void write_diagnostics(const std::map<std::string, AttributeValue>& values);

 private:
  struct SeriesBuffer;
  SeriesBuffer& series_buffer(const std::string& path, std::size_t width);
  void write_buffer(SeriesBuffer& buffer);

  Hdf5File file_;
  ResultOptions options_;
  std::map<std::string, std::unique_ptr<SeriesBuffer>> series_;  // by group path
  std::unique_ptr<XdmfWriter> xdmf_;
  std::size_t snapshots_ = 0;
  bool open_ = true;
};

}  // namespace liqdem
