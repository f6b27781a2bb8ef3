// Fuzzes the HDF5 result reader on mutated files: every reader call either returns or throws a
// std::exception, never crashes. The bytes go to a scratch file because the reader opens a path
// (its stored-string checks read the file as well as libhdf5; docs/fuzzing.md on a file image).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <hdf5.h>

#include "core/output/ResultReader.hpp"

namespace {

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("liqdem-fuzz-result-" + std::to_string(getpid()) + ".h5");
  return file;
}

void read_everything(const liqdem::ResultReader& reader) {
  reader.case_text();
  for (const auto& name : reader.series_names()) reader.series(name);
  for (const auto& name : reader.cell_series_names()) reader.cell_series(name);
  for (std::size_t k = 0; k < reader.snapshot_count() && k < 4; ++k) reader.snapshot(k);
  if (reader.has_final_state()) reader.final_state();
  reader.diagnostics();
}

}  // namespace

// libhdf5 frees a free-list block back to malloc once its list holds over 64 KiB (its default),
// so the metadata cache of every H5Fopen (an H5C_t of over 512 KiB, calloc'd) came from fresh
// pages each execution: page faults and the clearing took over half the CPU. Keeping each
// regular list up to 8 MiB lets the next open reuse that block, as small blocks already are.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Regular lists raised; array and block lists at libhdf5's defaults (4 MiB and 256 KiB, 16 MiB
  // and 1 MiB, H5FL.c).
  H5set_free_list_limits(16 << 20, 8 << 20, 4 << 20, 256 << 10, 16 << 20, 1 << 20);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const liqdem::ResultReader reader(scratch_file());
    read_everything(reader);
  } catch (const std::exception&) {
    // A damaged file is refused with a message; that is the expected outcome.
  }
  return 0;
}
