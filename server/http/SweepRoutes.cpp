#include "server/http/SweepRoutes.hpp"

#include <algorithm>
#include <limits>

#include "core/sweep/SweepTable.hpp"
#include "server/http/JsonResponses.hpp"
#include "server/http/StartFromJob.hpp"

namespace liqdem::service {

namespace {

constexpr int kDefaultListLimit = 50;
constexpr int kMaxListLimit = 1000;

std::string sweep_url(SweepId id) { return "/v1/sweeps/" + std::to_string(id); }

nlohmann::json state_counts() {
  nlohmann::json counts = nlohmann::json::object();
  for (auto state : {JobState::queued, JobState::running, JobState::succeeded, JobState::failed,
                     JobState::cancelled}) {
    counts[std::string(to_string(state))] = 0;
  }
  return counts;
}

}  // namespace

SweepRoutes::SweepRoutes(ApiServer& api, JobQueue& queue, SweepStore& sweeps, JobExecutor& workers,
                         const ResultFolder& results, CaseRunner& runner, DiagnosticsReader diagnostics_reader)
    : queue_(queue),
      sweeps_(sweeps),
      workers_(workers),
      results_(results),
      runner_(runner),
      diagnostics_reader_(std::move(diagnostics_reader)) {
  if (!diagnostics_reader_) throw std::logic_error("SweepRoutes needs a DiagnosticsReader");
  const auto bound = [this](void (SweepRoutes::*member)(const httplib::Request&, httplib::Response&)) {
    return [this, member](const httplib::Request& request, httplib::Response& response) {
      (this->*member)(request, response);
    };
  };
  api.add_route("POST", "/v1/sweeps", bound(&SweepRoutes::submit));
  api.add_route("GET", "/v1/sweeps", bound(&SweepRoutes::list));
  api.add_route("GET", "/v1/sweeps/{id}", bound(&SweepRoutes::status));
  api.add_route("GET", "/v1/sweeps/{id}/table", bound(&SweepRoutes::table));
  api.add_route("POST", "/v1/sweeps/{id}/cancel", bound(&SweepRoutes::cancel));
}

void SweepRoutes::submit(const httplib::Request& request, httplib::Response& response) {
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(request.body);
  } catch (const nlohmann::json::parse_error& error) {
    send_case_errors(response, {{"", std::string("the body is not JSON: ") + error.what()}});
    return;
  }
  SweepOptions options;
  options.validate_case = [this](const nlohmann::json& c) { return runner_.validate(c); };
  SweepPlan plan;
  try {
    plan = plan_sweep(document, options);
  } catch (const SweepInvalid& invalid) {
    send_case_errors(response, invalid.errors());
    return;
  }
  // Without shared preparations every child has the base's start_from; it names a job here.
  std::optional<JobId> start_from;
  if (plan.preparations.empty()) {
    auto resolved = read_start_from_job(plan.children.front().case_json, queue_);
    if (!resolved.errors.empty()) {
      const std::string prefix = document.contains("start_from") ? "" : "/base";
      for (auto& error : resolved.errors) error.path = prefix + error.path;
      send_case_errors(response, resolved.errors);
      return;
    }
    start_from = resolved.job;
  }
  const auto created = sweeps_.create(document, plan, start_from);
  workers_.wake();
  response.set_header("Location", sweep_url(created.id));
  send_json(response, 201,
            {{"id", created.id},
             {"url", sweep_url(created.id)},
             {"children", created.children.size()},
             {"preparations", created.preparations.size()},
             {"jobs", {{"preparations", created.preparations}, {"children", created.children}}}});
}

nlohmann::json SweepRoutes::status_json(const SweepRecord& sweep) {
  const auto members = sweeps_.members(sweep.id);
  auto children = state_counts(), preparations = state_counts();
  double done = 0.0;
  bool unfinished = false, started = false;
  std::string finished_at;
  std::size_t child_count = 0;
  for (const auto& m : members) {
    if (m.child) ++child_count;
    auto& counts = m.child ? children : preparations;
    counts[std::string(to_string(m.state))] = counts[std::string(to_string(m.state))].get<int>() + 1;
    done += is_finished(m.state) ? 1.0 : m.state == JobState::running ? m.progress : 0.0;
    unfinished = unfinished || !is_finished(m.state);
    started = started || m.state != JobState::queued;
    finished_at = std::max(finished_at, m.finished_at);
  }
  const double progress = members.empty() ? 1.0 : done / static_cast<double>(members.size());
  std::string state;
  if (unfinished) state = started ? "running" : "queued";
  else if (children["succeeded"].get<std::size_t>() == child_count) state = "succeeded";
  else state = sweep.cancel_requested ? "cancelled" : "failed";
  nlohmann::json eta;
  // The rate so far, extrapolated: with every worker busy on the sweep it is the rate to come.
  if (unfinished && progress > 0.0 && sweep.seconds_since_first_start) {
    eta = *sweep.seconds_since_first_start * (1.0 - progress) / progress;
  }
  return {{"id", sweep.id},
          {"url", sweep_url(sweep.id)},
          {"name", sweep.name},
          {"state", state},
          {"children", children},
          {"preparations", preparations},
          {"progress", progress},
          {"eta_seconds", eta},
          {"cancel_requested", sweep.cancel_requested},
          {"created_at", sweep.created_at},
          {"finished_at", unfinished || finished_at.empty() ? nlohmann::json() : nlohmann::json(finished_at)},
          {"axes", sweep.axes},
          {"table_url", sweep_url(sweep.id) + "/table"}};
}

std::optional<SweepRecord> SweepRoutes::find_sweep(const httplib::Request& request, httplib::Response& response) {
  const auto id = route_id(request);
  auto sweep = id ? sweeps_.find(*id) : std::nullopt;
  if (!sweep) send_error(response, 404, "no sweep " + request.matches[1].str());
  return sweep;
}

void SweepRoutes::list(const httplib::Request& request, httplib::Response& response) {
  const auto limit = integer_parameter(request, response, "limit", kDefaultListLimit, 1, kMaxListLimit);
  if (!limit) return;
  const auto offset = integer_parameter(request, response, "offset", 0, 0, std::numeric_limits<int>::max());
  if (!offset) return;
  auto list = nlohmann::json::array();
  for (const auto& sweep : sweeps_.list(*limit, *offset)) list.push_back(status_json(sweep));
  send_json(response, 200, {{"sweeps", list}, {"total", sweeps_.count()}, {"limit", *limit}, {"offset", *offset}});
}

void SweepRoutes::status(const httplib::Request& request, httplib::Response& response) {
  if (const auto sweep = find_sweep(request, response)) send_json(response, 200, status_json(*sweep));
}

void SweepRoutes::table(const httplib::Request& request, httplib::Response& response) {
  const auto sweep = find_sweep(request, response);
  if (!sweep) return;
  const auto format = request.has_param("format") ? request.get_param_value("format") : std::string("json");
  if (format != "json" && format != "csv") {
    send_error(response, 400, "query parameter format=" + format + " must be json or csv");
    return;
  }
  std::vector<SweepAxis> axes;
  for (const auto& axis : sweep->axes) axes.push_back({axis.at("name"), axis.at("pointer"), {}});
  std::vector<SweepRow> rows;
  for (const auto& m : sweeps_.members(sweep->id)) {
    if (!m.child) continue;
    SweepRow row{static_cast<std::size_t>(*m.child), m.values.get<std::vector<nlohmann::json>>(), m.job,
                 std::string(to_string(m.state)), m.error, m.case_json, nullptr};
    if (m.state == JobState::succeeded) {
      try {
        const auto file = results_.existing_result(m.job);
        if (!file) throw std::runtime_error("the result file is missing from the data folder");
        row.diagnostics = diagnostics_reader_(*file);
      } catch (const std::exception& error) {
        row.error = std::string("result unreadable: ") + error.what();
      }
    }
    rows.push_back(std::move(row));
  }
  auto table = sweep_table_json(axes, rows);
  table["id"] = sweep->id;
  if (format == "csv") {
    response.status = 200;
    response.set_content(sweep_table_csv(table), "text/csv");
    return;
  }
  send_json(response, 200, table);
}

void SweepRoutes::cancel(const httplib::Request& request, httplib::Response& response) {
  const auto sweep = find_sweep(request, response);
  if (!sweep) return;
  sweeps_.mark_cancel_requested(sweep->id);
  auto members = sweeps_.members(sweep->id);
  // Children before their preparations, so a child is cancelled, not failed for its specimen.
  std::sort(members.begin(), members.end(), [](const SweepMember& a, const SweepMember& b) { return a.job > b.job; });
  for (const auto& m : members) {
    if (queue_.request_cancel(m.job) == CancelOutcome::cancelling) workers_.interrupt(m.job);
  }
  const auto updated = sweeps_.find(sweep->id);
  send_json(response, 202, status_json(*updated));
}

}  // namespace liqdem::service
