#pragma once
// What a run leaves in /final so that a later case can continue from it exactly.
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/geometry/ParticleArrays.hpp"
#include "core/output/Hdf5File.hpp"

namespace liqdem {

// A caller-supplied array of the state (contact history, pore pressures, wall positions, ...).
// values are row-major rows x columns; columns == 1 stores a 1-D dataset.
struct StateArray {
  std::variant<std::vector<double>, std::vector<std::int32_t>, std::vector<std::uint8_t>> values;
  std::size_t columns = 1;
  std::string units;

  bool operator==(const StateArray&) const = default;

  // An N x 3 array of vectors (e.g. the shear springs of the contact history) and back.
  static StateArray from_vectors(const std::vector<Vec3>& vectors, std::string units);
  std::vector<Vec3> to_vectors(const std::string& name) const;  // name only for the error
};

struct RestartState {
  double time = 0.0;       // s, simulated
  std::int64_t step = 0;   // steps taken so far
  ParticleArrays particles;
  std::map<std::string, StateArray> arrays;      // /final/state/<name>; a name may contain '/'
  std::map<std::string, AttributeValue> values;  // attributes of /final/state

  // The array a stage needs to continue; throws std::out_of_range naming it when absent.
  const StateArray& array(const std::string& name) const;
};

}  // namespace liqdem
