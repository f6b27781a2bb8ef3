#include "server/ResultFolder.hpp"

#include <stdexcept>
#include <string>

namespace liqdem::service {

namespace fs = std::filesystem;

ResultFolder::ResultFolder(const fs::path& data_dir) {
  const auto folder = data_dir / "results";
  fs::create_directories(folder);
  folder_ = fs::canonical(folder);
}

fs::path ResultFolder::final_file(JobId id) const { return folder_ / (std::to_string(id) + ".h5"); }

fs::path ResultFolder::partial_file(JobId id) const {
  return folder_ / (std::to_string(id) + ".h5.partial");
}

void ResultFolder::publish(JobId id) const {
  const auto partial = partial_file(id);
  if (!fs::exists(partial)) {
    throw std::runtime_error("the run of job " + std::to_string(id) + " wrote no result file " +
                             partial.string());
  }
  fs::rename(partial, final_file(id));
}

void ResultFolder::discard_partial(JobId id) const {
  std::error_code ignored;
  fs::remove(partial_file(id), ignored);
}

std::optional<fs::path> ResultFolder::existing_result(JobId id) const {
  const auto file = final_file(id);
  std::error_code error;
  const auto resolved = fs::canonical(file, error);
  if (error) {
    if (!fs::exists(fs::symlink_status(file))) return std::nullopt;
    throw std::runtime_error("result of job " + std::to_string(id) + " cannot be resolved: " +
                             error.message());
  }
  if (resolved.parent_path() != folder_ || !fs::is_regular_file(resolved)) {
    throw std::runtime_error("result of job " + std::to_string(id) + " resolves to " +
                             resolved.string() + ", not a file in the results folder " +
                             folder_.string());
  }
  return resolved;
}

}  // namespace liqdem::service
