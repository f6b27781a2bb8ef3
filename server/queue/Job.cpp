#include "server/queue/Job.hpp"

#include <array>
#include <stdexcept>

namespace liqdem::service {

namespace {
constexpr std::array<std::pair<JobState, std::string_view>, 5> kStateNames{{
    {JobState::queued, "queued"},
    {JobState::running, "running"},
    {JobState::succeeded, "succeeded"},
    {JobState::failed, "failed"},
    {JobState::cancelled, "cancelled"},
}};
}  // namespace

std::string_view to_string(JobState state) {
  for (const auto& [value, name] : kStateNames) {
    if (value == state) return name;
  }
  throw std::logic_error("JobState out of range");
}

JobState parse_job_state(std::string_view text) {
  for (const auto& [value, name] : kStateNames) {
    if (name == text) return value;
  }
  throw std::invalid_argument("unknown job state '" + std::string(text) +
                              "', expected queued, running, succeeded, failed or cancelled");
}

bool is_finished(JobState state) {
  return state == JobState::succeeded || state == JobState::failed ||
         state == JobState::cancelled;
}

}  // namespace liqdem::service
