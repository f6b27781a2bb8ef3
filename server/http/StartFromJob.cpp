#include "server/http/StartFromJob.hpp"

namespace liqdem::service {

StartFromJob read_start_from_job(const nlohmann::json& case_json, JobQueue& queue) {
  StartFromJob result;
  const auto found = case_json.find("start_from");
  if (found == case_json.end()) return result;
  const auto& start_from = *found;
  if (!start_from.is_object()) {
    result.errors.push_back({"/start_from", "expected {\"job\": id} naming an earlier job"});
    return result;
  }
  for (const auto& [key, value] : start_from.items()) {
    if (key == "job") continue;
    result.errors.push_back(
        {"/start_from/" + key,
         key == "file" ? "the daemon starts a case only from an earlier job: use {\"job\": id}"
                       : "unknown key; expected only \"job\""});
  }
  const auto job = start_from.find("job");
  if (job == start_from.end() || !job->is_number_integer() || job->get<std::int64_t>() < 1) {
    result.errors.push_back({"/start_from/job", "expected the id of an earlier job (an integer >= 1)"});
    return result;
  }
  const auto id = job->get<JobId>();
  if (!queue.find(id)) {
    result.errors.push_back({"/start_from/job", "no job " + std::to_string(id)});
    return result;
  }
  result.job = id;
  return result;
}

}  // namespace liqdem::service
