// Fuzzes the HDF5 result reader on mutated files: every reader call either returns or throws a
// std::exception, never crashes. The bytes go to a scratch file because the reader opens a path
// (its superblock gate reads the file before libhdf5 does; docs/fuzzing.md on a file image).
//
// Built twice. liqdem_fuzz_result is the production reader: a mutation of a checksummed
// structure is refused, as accidental damage is. liqdem_fuzz_result_sealed (LIQDEM_FUZZ_SEALED)
// stands for a crafted file whose checksums were recomputed after the mutation: it replaces the
// two functions through which libhdf5 1.10 checks a stored checksum against its bytes, so that
// every stored checksum matches, and libhdf5 parses whatever the mutation made (docs/fuzzing.md).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <hdf5.h>

#include "core/output/Hdf5Superblock.hpp"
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

#ifdef LIQDEM_FUZZ_SEALED
// libhdf5 (H5Fio.c) gives a metadata structure's stored checksum, its last 4 bytes, and the
// lookup3 of the bytes before them; the caller refuses the structure when they differ. Here the
// computed one is the stored one. Exported from the executable (fuzz/CMakeLists.txt), so that
// libhdf5's calls, which go through its PLT, reach it.
extern "C" herr_t H5F_get_checksums(const std::uint8_t* image, std::size_t bytes,
                                    std::uint32_t* stored, std::uint32_t* computed) {
  const std::uint8_t* at = image + bytes - 4;
  const std::uint32_t value = at[0] | at[1] << 8 | at[2] << 16 | static_cast<std::uint32_t>(at[3]) << 24;
  if (stored) *stored = value;
  if (computed) *computed = value;
  return 0;
}

// The Fletcher32 filter reads a chunk's checksum from the 4 bytes after the `bytes` it checks
// (H5Zfletcher32.c); only reading happens in this target, so those 4 bytes are always there.
extern "C" std::uint32_t H5_checksum_fletcher32(const void* data, std::size_t bytes) {
  const auto* at = static_cast<const std::uint8_t*>(data) + bytes;
  return at[0] | at[1] << 8 | at[2] << 16 | static_cast<std::uint32_t>(at[3]) << 24;
}
#endif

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
#ifdef LIQDEM_FUZZ_SEALED
    // liqdem's own gate checks the superblock's checksum before libhdf5 does: re-seal it.
    std::vector<std::uint8_t> sealed(data, data + size);
    if (size >= 48 && (sealed[8] == 2 || sealed[8] == 3)) {
      const std::uint32_t sum = liqdem::hdf5_metadata_checksum(std::span(sealed).first(44));
      for (int i = 0; i < 4; ++i) sealed[44 + i] = static_cast<std::uint8_t>(sum >> (8 * i));
    }
    out.write(reinterpret_cast<const char*>(sealed.data()), static_cast<std::streamsize>(size));
#else
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
#endif
  }
  try {
    const liqdem::ResultReader reader(scratch_file());
    read_everything(reader);
  } catch (const std::exception&) {
    // A damaged file is refused with a message; that is the expected outcome.
  }
  return 0;
}
