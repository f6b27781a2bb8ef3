#include "server/http/StartFromJob.hpp"

#include <charconv>

namespace liqdem::service {

StartFromJob read_start_from_job(const nlohmann::json& case_json, JobQueue& queue) {
  StartFromJob result;
  const auto start_from = case_json.find("start_from");
  if (start_from == case_json.end() || !start_from->is_object()) return result;
  if (start_from->contains("result")) {
    result.errors.push_back(
        {"/start_from/result",
         "the daemon starts a case only from an earlier job: use {\"job\": \"<id>\"}"});
  }
  const auto job = start_from->find("job");
  if (job == start_from->end() || !job->is_string()) return result;
  const auto& text = job->get_ref<const std::string&>();
  JobId id = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (error != std::errc() || end != text.data() + text.size() || id < 1 || !queue.find(id)) {
    result.errors.push_back({"/start_from/job", "no job \"" + text + "\""});
    return result;
  }
  result.job = id;
  return result;
}

}  // namespace liqdem::service
