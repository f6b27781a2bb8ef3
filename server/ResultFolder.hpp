#pragma once
// Where job results live: <data>/results/<id>.h5. A run writes <id>.h5.partial and the file is
// renamed on success, so a crash never leaves a half-written file that looks finished.
#include <filesystem>
#include <optional>

#include "server/queue/Job.hpp"

namespace liqdem::service {

class ResultFolder {
 public:
  // Creates <data_dir>/results if needed.
  explicit ResultFolder(const std::filesystem::path& data_dir);

  std::filesystem::path partial_file(JobId id) const;
  // Renames the partial file of a finished run into place; throws if the run wrote none.
  void publish(JobId id) const;
  void discard_partial(JobId id) const;
  // The result of a job if it exists, with symlinks resolved. Throws std::runtime_error if it
  // resolves outside the results folder, so a planted link cannot serve other files.
  std::optional<std::filesystem::path> existing_result(JobId id) const;

 private:
  std::filesystem::path final_file(JobId id) const;
  std::filesystem::path folder_;  // canonical
};

}  // namespace liqdem::service
