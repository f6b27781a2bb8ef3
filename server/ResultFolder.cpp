#include "server/ResultFolder.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace liqdem::service {

namespace fs = std::filesystem;

namespace {

// <id>.h5, <id>.xmf, <id>.xmf.partial, ...: every file of a run starts with its job id and a dot.
std::vector<fs::path> files_of(const fs::path& folder, JobId id) {
  std::vector<fs::path> files;
  const auto prefix = std::to_string(id) + ".";
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().filename().string().starts_with(prefix)) files.push_back(entry.path());
  }
  return files;
}

}  // namespace

ResultFolder::ResultFolder(const fs::path& data_dir) {
  fs::create_directories(data_dir / "results" / "running");
  folder_ = fs::canonical(data_dir / "results");
  running_ = folder_ / "running";
}

fs::path ResultFolder::final_file(JobId id) const { return folder_ / (std::to_string(id) + ".h5"); }

fs::path ResultFolder::running_file(JobId id) const {
  return running_ / (std::to_string(id) + ".h5");
}

void ResultFolder::publish(JobId id) const { publish_from(id, running_); }

void ResultFolder::publish_from(JobId id, const fs::path& folder) const {
  if (!fs::exists(folder / (std::to_string(id) + ".h5"))) {
    throw std::runtime_error("the run of job " + std::to_string(id) + " wrote no result file");
  }
  for (const auto& file : files_of(folder, id)) fs::rename(file, folder_ / file.filename());
}

void ResultFolder::discard_running(JobId id) const {
  for (const auto& file : files_of(running_, id)) {
    std::error_code ignored;
    fs::remove(file, ignored);
  }
}

void ResultFolder::clear_running() const {
  for (const auto& entry : fs::directory_iterator(running_)) fs::remove_all(entry.path());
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
    throw std::runtime_error("result of job " + std::to_string(id) +
                             " resolves to something other than a file in the results folder");
  }
  return resolved;
}

}  // namespace liqdem::service
