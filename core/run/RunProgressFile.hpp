#pragma once
// A run's latest progress as a small JSON file that another process reads: `liqdem run
// --progress-file` writes it, liqdemd's Slurm executor reads it from the batch folder the nodes
// share, so a batch job reports progress and ETA like an in-process run.
#include <filesystem>
#include <optional>

#include "core/stages/RunOptions.hpp"

namespace liqdem {

// Replaces the file whole (written beside it, then renamed), so a reader never sees half of it.
// Throws std::runtime_error naming the file when it cannot be written.
void write_progress_file(const std::filesystem::path& file, const RunProgress& progress);

// The progress in the file; nullopt when there is no file yet or it is not a progress file.
std::optional<RunProgress> read_progress_file(const std::filesystem::path& file);

}  // namespace liqdem
