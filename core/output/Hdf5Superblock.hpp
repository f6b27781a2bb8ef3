#pragma once
// The gate before libhdf5 parses a result file. liqdem writes the HDF5 1.10 format (superblock
// version 3), in which every structure libhdf5 parses carries a checksum it verifies on load;
// libhdf5 1.10 believes the lengths and offsets of an unchecked file and has misread damaged
// ones (docs/fuzzing.md). So a file is opened only if its superblock, read here first, is that
// format, intact (its Jenkins lookup3 checksum), not shorter than the end of file it records,
// and closed by its writer.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace liqdem {

// Bob Jenkins' lookup3 hashlittle() with seed 0, as HDF5 checksums its metadata.
std::uint32_t hdf5_metadata_checksum(std::span<const unsigned char> bytes);

// Why the file at `path` must not be given to libhdf5, or nothing if it may. `written_here`: this
// process has the file open for writing (the daemon reads a running job's result), so libhdf5
// reads the writer's own state, not the bytes on disk, and the superblock there may lag behind.
std::optional<std::string> superblock_refusal(const std::filesystem::path& path, bool written_here);

}  // namespace liqdem
