#pragma once
// A submitted case may name an earlier job whose final state it starts from:
// "start_from": {"job": 12}. The daemon accepts only that form; a file path would let a client
// read any file the daemon can.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scene/CaseRun.hpp"
#include "server/queue/JobQueue.hpp"

namespace liqdem::service {

struct StartFromJob {
  std::optional<JobId> job;
  std::vector<CaseError> errors;
};

StartFromJob read_start_from_job(const nlohmann::json& case_json, JobQueue& queue);

}  // namespace liqdem::service
