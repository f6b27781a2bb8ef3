#include "core/output/RestartState.hpp"

#include <stdexcept>

namespace liqdem {

StateArray StateArray::from_vectors(const std::vector<Vec3>& vectors, std::string units) {
  std::vector<double> flat;
  flat.reserve(3 * vectors.size());
  for (const auto& v : vectors) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  return {std::move(flat), 3, std::move(units)};
}

std::vector<Vec3> StateArray::to_vectors(const std::string& name) const {
  const auto* flat = std::get_if<std::vector<double>>(&values);
  if (!flat || columns != 3)
    throw std::invalid_argument("state array '" + name + "' is not an N x 3 float64 array");
  std::vector<Vec3> vectors(flat->size() / 3);
  for (std::size_t i = 0; i < vectors.size(); ++i)
    vectors[i] = Vec3((*flat)[3 * i], (*flat)[3 * i + 1], (*flat)[3 * i + 2]);
  return vectors;
}

const StateArray& RestartState::array(const std::string& name) const {
  const auto found = arrays.find(name);
  if (found == arrays.end())
    throw std::out_of_range("the final state has no array '" + name + "' (/final/state/" + name +
                            ")");
  return found->second;
}

}  // namespace liqdem
