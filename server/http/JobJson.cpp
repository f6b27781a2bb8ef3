#include "server/http/JobJson.hpp"

namespace liqdem::service {

namespace {
nlohmann::json text_or_null(const std::string& text) {
  return text.empty() ? nlohmann::json() : nlohmann::json(text);
}
}  // namespace

std::string job_url(JobId id) { return "/v1/jobs/" + std::to_string(id); }

nlohmann::json job_json(const JobRecord& job) {
  nlohmann::json body{
      {"id", job.id},
      {"url", job_url(job.id)},
      {"state", to_string(job.state)},
      {"progress", job.progress},
      {"simulated_time", job.simulated_time},
      {"stage", text_or_null(job.stage)},
      {"particle_steps_per_second", job.particle_steps_per_second},
      {"eta_seconds", job.eta_seconds ? nlohmann::json(*job.eta_seconds) : nlohmann::json()},
      {"error", text_or_null(job.error)},
      {"depends_on", job.depends_on ? nlohmann::json(*job.depends_on) : nlohmann::json()},
      {"sweep_id", job.sweep_id ? nlohmann::json(*job.sweep_id) : nlohmann::json()},
      {"attempts", job.attempts},
      {"cancel_requested", job.cancel_requested},
      {"created_at", job.created_at},
      {"started_at", text_or_null(job.started_at)},
      {"finished_at", text_or_null(job.finished_at)},
      {"summary", job.summary},
      {"result_url", job.state == JobState::succeeded ? nlohmann::json(job_url(job.id) + "/result")
                                                      : nlohmann::json()},
  };
  return body;
}

}  // namespace liqdem::service
