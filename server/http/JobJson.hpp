#pragma once
// The API's representation of a job (schema "Job" in server/openapi.json).
#include <string>

#include <nlohmann/json.hpp>

#include "server/queue/Job.hpp"

namespace liqdem::service {

std::string job_url(JobId id);
nlohmann::json job_json(const JobRecord& job);

}  // namespace liqdem::service
