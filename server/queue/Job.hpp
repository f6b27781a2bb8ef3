#pragma once
// A job as the queue stores it: the case, where it is in its life, and what its run reported.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace liqdem::service {

using JobId = std::int64_t;

enum class JobState { queued, running, succeeded, failed, cancelled };

std::string_view to_string(JobState state);
// Throws std::invalid_argument naming the accepted states.
JobState parse_job_state(std::string_view text);
bool is_finished(JobState state);

struct JobRecord {
  JobId id = 0;
  JobState state = JobState::queued;
  double progress = 0.0;         // fraction of the case, 0..1
  double simulated_time = 0.0;   // s
  std::string stage;
  double particle_steps_per_second = 0.0;
  std::optional<double> eta_seconds;
  std::string error;             // why it failed; empty otherwise
  std::optional<JobId> depends_on;
  std::optional<std::int64_t> sweep_id;  // the sweep the job belongs to, if any
  int attempts = 0;              // how many times a worker claimed it
  bool cancel_requested = false;
  std::string created_at;        // ISO 8601 UTC; empty until the event happened
  std::string started_at;
  std::string finished_at;
  nlohmann::json summary;        // RunSummary of a succeeded job, null otherwise
};

// What a worker needs to run a job it claimed.
struct ClaimedJob {
  JobId id = 0;
  nlohmann::json case_json;
  std::optional<JobId> depends_on;
  int attempts = 0;
};

}  // namespace liqdem::service
