#pragma once
// The HTTP API under /v1 (described by server/openapi.json). Every route is registered from
// one table, which routes() exposes so a test can hold it against the OpenAPI document.
#include <cstddef>
#include <filesystem>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <httplib.h>

#include "core/run/CaseRunner.hpp"
#include "server/ResultFolder.hpp"
#include "server/ResultSeriesJson.hpp"
#include "server/ResultViewJson.hpp"
#include "server/http/PolledHttpServer.hpp"
#include "server/http/RequestChecks.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/workers/JobExecutor.hpp"

namespace liqdem::service {

struct ApiSettings {
  std::size_t max_body_bytes = 1u << 20;
  std::string token;  // when set, every route except GET /v1/health needs "Bearer <token>"
  std::filesystem::path web_dir;           // the web view's files, served at /; empty: none
  std::filesystem::path script_libraries;  // Debian's browser libraries, served at /lib/
  RequestCheckSettings checks;
  ConnectionLimits connections;
  int max_json_depth = 64;             // arrays and objects inside each other in a body
  std::size_t max_listed_errors = 100; // case errors listed in one answer (the count is exact)
};

struct Route {
  std::string method;  // "GET", "POST"
  std::string path;    // OpenAPI form, e.g. "/v1/jobs/{id}"
};

// The {id} of a route as a number; nullopt when it is too large for an id.
std::optional<std::int64_t> route_id(const httplib::Request& request);
// An optional integer query parameter in [low, high]; sends 400 and returns nullopt if it is
// malformed or out of range.
std::optional<int> integer_parameter(const httplib::Request& request, httplib::Response& response,
                                     const std::string& name, int fallback, int low, int high);

class ApiServer {
 public:
  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  enum class Access { token, open };  // open: served without the token (health checks)

  ApiServer(JobQueue& queue, JobExecutor& workers, const ResultFolder& results, CaseRunner& runner,
            SeriesReader series_reader, ApiSettings settings,
            ResultViewReaders view_readers = {});

  const std::vector<Route>& routes() const { return routes_; }
  // Port 0 picks a free port; returns the bound port. Throws if the address cannot be bound.
  int bind(const std::string& host, int port);
  // Serves until stop(); call after bind().
  void serve();
  void stop();
  bool is_running() const { return server_.is_running(); }
  // One request as raw bytes in, the raw response out, with no socket (fuzzing).
  std::string answer(const std::string& request_bytes) { return server_.answer(request_bytes); }
  // Registers a route (before bind()); other route groups (SweepRoutes) add theirs here, so
  // every route gets the same guards and appears in routes().
  void add_route(const std::string& method, const std::string& path, Handler handler,
                 Access access = Access::token);

 private:
  using Member = void (ApiServer::*)(const httplib::Request&, httplib::Response&);
  Handler bound(Member member);  // the member as a handler on this server
  void install_routes();
  void install_guards();
  // The web view's routes (server/http/WebRoutes.cpp): its files, the libraries and the API
  // routes only it needs.
  void install_web_routes();
  void send_too_large(httplib::Response& response, bool body_drained) const;

  // Sends 404 when the route's {id} names no job.
  std::optional<JobRecord> find_job(const httplib::Request& request, httplib::Response& response);
  // Sends 409 / 403 / 410 when the job has no result file to serve.
  std::optional<std::filesystem::path> result_file(const JobRecord& job,
                                                   httplib::Response& response);
  // The file a view can read: a succeeded job's result or the one a running job is writing.
  // Sends 409 (nothing to read yet) / 403 / 500 otherwise.
  std::optional<std::filesystem::path> readable_result(const JobRecord& job,
                                                       httplib::Response& response);
  // Answers with read(file) for a readable result; a running job that finishes meanwhile is
  // read again from its final file.
  void send_result_view(const httplib::Request& request, httplib::Response& response,
                        const std::function<nlohmann::json(const std::filesystem::path&)>& read);

  void submit(const httplib::Request& request, httplib::Response& response);
  void list(const httplib::Request& request, httplib::Response& response);
  void status(const httplib::Request& request, httplib::Response& response);
  void result(const httplib::Request& request, httplib::Response& response);
  void series(const httplib::Request& request, httplib::Response& response);
  void cancel(const httplib::Request& request, httplib::Response& response);
  void health(const httplib::Request& request, httplib::Response& response);
  void openapi(const httplib::Request& request, httplib::Response& response);
  void contents(const httplib::Request& request, httplib::Response& response);
  void particles(const httplib::Request& request, httplib::Response& response);
  void web_page(const httplib::Request& request, httplib::Response& response);

  JobQueue& queue_;
  JobExecutor& workers_;
  const ResultFolder& results_;
  CaseRunner& runner_;
  SeriesReader series_reader_;
  ApiSettings settings_;
  ResultViewReaders view_readers_;
  std::vector<Route> routes_;
  PolledHttpServer server_;
};

}  // namespace liqdem::service
