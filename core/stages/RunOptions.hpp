#pragma once
// What a caller hands a run and gets back: the result file, progress, cancellation, threads.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace liqdem {

struct RunProgress {
  double fraction = 0.0;        // of the whole case, 0..1
  double simulated_time = 0.0;  // s, summed over stages
  std::string stage;            // name of the running stage
  double particle_steps_per_second = 0.0;
  double eta_seconds = 0.0;     // wall-clock estimate to finish
};

struct RunOptions {
  std::filesystem::path result_file;                  // HDF5 written by the run
  std::optional<std::filesystem::path> start_from;    // result file whose final state seeds the case
  std::function<void(const RunProgress&)> on_progress;  // called at most a few times per second
  const std::atomic<bool>* cancel = nullptr;          // set to stop; the run then throws RunCancelled
  int threads = 0;                                    // 0: OpenMP default
};

// What one stage took: its steps and their wall time, set-up and finish included.
struct StageTiming {
  std::string name;
  long long steps = 0;
  double wall_seconds = 0.0;
  std::size_t particles = 0;
  double particle_steps_per_second() const {
    return wall_seconds > 0 ? static_cast<double>(steps) * static_cast<double>(particles) / wall_seconds : 0.0;
  }
};

struct RunSummary {
  double wall_seconds = 0.0;
  long long steps = 0;
  double particle_steps_per_second = 0.0;
  bool liquefied = false;
  std::vector<StageTiming> stages;  // in the case's order (a staged case; empty for an analytical one)
};

// Thrown by a run when RunOptions::cancel was set.
struct RunCancelled : std::runtime_error {
  RunCancelled() : std::runtime_error("run cancelled") {}
};

}  // namespace liqdem
