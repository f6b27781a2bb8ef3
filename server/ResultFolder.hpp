#pragma once
// Where job results live: <data>/results/<id>.h5 (and whatever the core writes beside it, such
// as <id>.xmf). A run writes into <data>/results/running/ and its files move up on success, so
// a crash never leaves a half-written file where finished results are, and the names the
// files use for each other (the XDMF names its HDF5) stay right.
#include <filesystem>
#include <optional>

#include "server/queue/Job.hpp"

namespace liqdem::service {

class ResultFolder {
 public:
  // Creates <data_dir>/results/running if needed.
  explicit ResultFolder(const std::filesystem::path& data_dir);

  std::filesystem::path running_file(JobId id) const;
  // Moves the files of a finished run into place; throws if the run wrote no result file.
  void publish(JobId id) const;
  // The same for a run that wrote into another folder (a Slurm batch job's).
  void publish_from(JobId id, const std::filesystem::path& folder) const;
  // Removes what an unfinished run wrote.
  void discard_running(JobId id) const;
  // Removes everything in running/: at start-up, what runs cut off by a crash left there.
  void clear_running() const;
  // The result of a job if it exists, with symlinks resolved. Throws std::runtime_error if it
  // resolves outside the results folder, so a planted link cannot serve other files.
  std::optional<std::filesystem::path> existing_result(JobId id) const;

 private:
  std::filesystem::path final_file(JobId id) const;
  std::filesystem::path folder_;   // canonical
  std::filesystem::path running_;  // folder_/running
};

}  // namespace liqdem::service
