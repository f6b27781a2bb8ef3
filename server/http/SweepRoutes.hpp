#pragma once
// The sweep routes of the API: POST /v1/sweeps expands and validates a sweep document and
// queues its jobs (shared preparations first, the children chained to them); GET gives the
// state counts, progress and ETA, and the table of per-child diagnostics (JSON or CSV); cancel
// cancels every job of the sweep.
#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "core/run/CaseRunner.hpp"
#include "server/ResultFolder.hpp"
#include "server/http/ApiServer.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/queue/SweepStore.hpp"
#include "server/workers/JobExecutor.hpp"

namespace liqdem::service {

// The /diagnostics attributes of a result file as a JSON object (read_result_diagnostics in
// production; tests with scripted results pass a stand-in).
using DiagnosticsReader = std::function<nlohmann::json(const std::filesystem::path& result_file)>;

class SweepRoutes {
 public:
  // Registers its routes on api.
  SweepRoutes(ApiServer& api, JobQueue& queue, SweepStore& sweeps, JobExecutor& workers,
              const ResultFolder& results, CaseRunner& runner, DiagnosticsReader diagnostics_reader);

 private:
  void submit(const httplib::Request& request, httplib::Response& response);
  void list(const httplib::Request& request, httplib::Response& response);
  void status(const httplib::Request& request, httplib::Response& response);
  void table(const httplib::Request& request, httplib::Response& response);
  void cancel(const httplib::Request& request, httplib::Response& response);
  // Sends 404 when the route's {id} names no sweep.
  std::optional<SweepRecord> find_sweep(const httplib::Request& request, httplib::Response& response);
  nlohmann::json status_json(const SweepRecord& sweep);

  JobQueue& queue_;
  SweepStore& sweeps_;
  JobExecutor& workers_;
  const ResultFolder& results_;
  CaseRunner& runner_;
  DiagnosticsReader diagnostics_reader_;
};

}  // namespace liqdem::service
