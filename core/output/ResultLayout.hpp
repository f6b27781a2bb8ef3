#pragma once
// Object paths of a result file, shared by its writer, reader and XDMF index (docs/results.md).
#include <cstdio>
#include <string>

namespace liqdem::result_layout {

inline constexpr const char* case_text = "/case";
inline constexpr const char* series = "/series";
inline constexpr const char* cells = "/cells";
inline constexpr const char* snapshots = "/snapshots";
inline constexpr const char* final_state = "/final";
inline constexpr const char* final_particles = "/final/particles";
inline constexpr const char* final_arrays = "/final/state";
inline constexpr const char* diagnostics = "/diagnostics";

// Zero-padded so that h5dump and h5py list snapshots in time order.
inline std::string snapshot_group(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "/snapshots/%06zu", k);
  return name;
}

}  // namespace liqdem::result_layout
