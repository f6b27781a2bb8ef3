#include "server/http/ApiServer.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>

#include "server/EventLog.hpp"
#include "server/http/BearerToken.hpp"
#include "server/http/JobJson.hpp"
#include "server/http/JsonResponses.hpp"
#include "server/http/OpenApiDocument.hpp"
#include "server/http/StartFromJob.hpp"

namespace liqdem::service {

namespace {

constexpr int kDefaultListLimit = 50;
constexpr int kMaxListLimit = 1000;
// Result files are streamed in pieces of this size, so a large HDF5 never sits in memory.
constexpr std::size_t kDownloadChunkBytes = 1u << 20;
// A body somewhat over the limit is read to its end and dropped, so the client reads the 413
// instead of a connection reset; a body this much over it is cut off.
constexpr std::size_t kDrainBytes = 1u << 20;

std::optional<std::int64_t> parse_integer(const std::string& text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// Deepest nesting of arrays and objects in a JSON text, counted without parsing it, so a deeply
// nested body is refused before the parser builds it.
int json_nesting_depth(std::string_view text) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// An Idempotency-Key is 1 to 200 visible ASCII characters.
bool is_valid_idempotency_key(const std::string& key) {
  return !key.empty() && key.size() <= 200 &&
         std::all_of(key.begin(), key.end(), [](char c) { return c > ' ' && c < 127; });
}

std::string path_pattern(const std::string& openapi_path) {
  return std::regex_replace(openapi_path, std::regex(R"(\{id\})"), R"((\d+))");
}

}  // namespace

std::optional<std::int64_t> route_id(const httplib::Request& request) {
  return parse_integer(request.matches[1]);
}

std::optional<int> integer_parameter(const httplib::Request& request, httplib::Response& response,
                                     const std::string& name, int fallback, int low, int high) {
  if (!request.has_param(name.c_str())) return fallback;
  const auto text = request.get_param_value(name.c_str());
  const auto value = parse_integer(text);
  if (!value || *value < low || *value > high) {
    send_error(response, 400,
               "query parameter " + name + "=" + text + " must be an integer from " +
                   std::to_string(low) + " to " + std::to_string(high));
    return std::nullopt;
  }
  return static_cast<int>(*value);
}

ApiServer::ApiServer(JobQueue& queue, JobExecutor& workers, const ResultFolder& results,
                     CaseRunner& runner, SeriesReader series_reader, ApiSettings settings,
                     ResultViewReaders view_readers)
    : queue_(queue),
      workers_(workers),
      results_(results),
      runner_(runner),
      series_reader_(std::move(series_reader)),
      settings_(std::move(settings)),
      view_readers_(std::move(view_readers)),
      server_(settings_.connections) {
  if (!series_reader_) throw std::logic_error("ApiServer needs a SeriesReader");
  install_guards();
  install_routes();
  install_web_routes();
}

void ApiServer::add_route(const std::string& method, const std::string& path, Handler handler,
                          Access access) {
  routes_.push_back({method, path});
  const auto pattern = path_pattern(path);
  if (access == Access::token && !settings_.token.empty()) {
    handler = [this, handler = std::move(handler)](const httplib::Request& request,
                                                   httplib::Response& response) {
      if (bearer_token_matches(request.get_header_value("Authorization"), settings_.token)) {
        handler(request, response);
        return;
      }
      send_error(response, 401, "this daemon needs \"Authorization: Bearer <token>\"");
      response.set_header("WWW-Authenticate", "Bearer");
    };
  }
  if (method == "GET") {
    server_.Get(pattern, std::move(handler));
  } else if (method == "POST") {
    // The body is read here, counted, so that a chunked body (which announces no length)
    // cannot grow past the limit either.
    server_.Post(pattern, [this, handler = std::move(handler)](
                              const httplib::Request& request, httplib::Response& response,
                              const httplib::ContentReader& read_content) {
      std::string body;
      std::size_t received = 0;
      const bool complete = read_content([&](const char* data, std::size_t length) {
        received += length;
        if (received <= settings_.max_body_bytes) body.append(data, length);
        return received <= settings_.max_body_bytes + kDrainBytes;
      });
      // httplib answers an announced oversize body with 413 itself, after skipping it.
      if (received > settings_.max_body_bytes || response.status == 413) {
        send_too_large(response, complete);
        return;
      }
      if (!complete) return;  // the client went away mid-body
      auto with_body = request;
      with_body.body = std::move(body);
      handler(with_body, response);
    });
  } else {
    throw std::logic_error("ApiServer: no registration for method " + method);
  }
}

void ApiServer::send_too_large(httplib::Response& response, bool body_drained) const {
  send_error(response, 413,
             "request body exceeds the limit of " + std::to_string(settings_.max_body_bytes) +
                 " bytes (--max-body-bytes)");
  // Whatever is left of the body is still in the connection, so it cannot carry another request.
  if (!body_drained) response.set_header("Connection", "close");
}

ApiServer::Handler ApiServer::bound(Member member) {
  return [this, member](const httplib::Request& request, httplib::Response& response) {
    (this->*member)(request, response);
  };
}

void ApiServer::install_routes() {
  add_route("POST", "/v1/jobs", bound(&ApiServer::submit));
  add_route("GET", "/v1/jobs", bound(&ApiServer::list));
  add_route("GET", "/v1/jobs/{id}", bound(&ApiServer::status));
  add_route("GET", "/v1/jobs/{id}/result", bound(&ApiServer::result));
  add_route("GET", "/v1/jobs/{id}/series", bound(&ApiServer::series));
  add_route("POST", "/v1/jobs/{id}/cancel", bound(&ApiServer::cancel));
  add_route("GET", "/v1/health", bound(&ApiServer::health), Access::open);
  add_route("GET", "/v1/openapi.json", bound(&ApiServer::openapi));
}

void ApiServer::install_guards() {
  server_.set_payload_max_length(settings_.max_body_bytes);
  // Without it a response written in two pieces waits ~40 ms for the client's delayed ACK.
  server_.set_tcp_nodelay(true);
  server_.set_pre_routing_handler([this](const httplib::Request& request,
                                         httplib::Response& response) {
    if (const auto refusal = check_request(request, settings_.checks)) {
      send_error(response, refusal->status, refusal->message);
      // The body, if any, is not read; it cannot stay in the connection as a next request.
      response.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    // A body far over the limit is refused without reading it.
    if (request.has_header("Content-Length")) {
      const auto length = parse_integer(request.get_header_value("Content-Length"));
      if (!length || static_cast<std::uint64_t>(*length) > settings_.max_body_bytes + kDrainBytes) {
        send_too_large(response, false);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server_.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request& request, httplib::Response& response) {
    if (!response.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    if (response.status == 404) {
      send_error(response, 404, "no route " + request.method + " " + request.path);
    } else if (response.status == 413) {
      send_too_large(response, true);
    } else {
      send_error(response, response.status, "HTTP status " + std::to_string(response.status));
    }
    return httplib::Server::HandlerResponse::Handled;
  }));
  // The log gets the whole story; the client gets what it can act on, with no SQL and no
  // server paths in it.
  server_.set_exception_handler(
      [](const httplib::Request& request, httplib::Response& response, std::exception_ptr thrown) {
        try {
          std::rethrow_exception(thrown);
        } catch (const SqliteError& error) {
          log_event(request.method + " " + request.path + ": " + error.what());
          if (error.is_busy()) {
            send_error(response, 503, "the job database is busy (another connection holds its "
                                      "lock); try again");
            response.set_header("Retry-After", "1");
          } else {
            send_error(response, 500, "the job database failed: " + error.sqlite_message() +
                                          " (liqdemd's log has the details)");
          }
        } catch (const std::exception& error) {
          log_event(request.method + " " + request.path + ": internal error: " + error.what());
          send_error(response, 500, "internal error (liqdemd's log has the details)");
        } catch (...) {
          log_event(request.method + " " + request.path + ": internal error");
          send_error(response, 500, "internal error (liqdemd's log has the details)");
        }
      });
}

int ApiServer::bind(const std::string& host, int port) {
  const int bound = server_.bind(host, port);
  if (bound < 0) {
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) +
                             " (address in use or not local?)");
  }
  return bound;
}

void ApiServer::serve() { server_.listen_after_bind(); }

void ApiServer::stop() { server_.stop(); }

void ApiServer::submit(const httplib::Request& request, httplib::Response& response) {
  const auto key = request.get_header_value("Idempotency-Key");
  if (request.has_header("Idempotency-Key") && !is_valid_idempotency_key(key)) {
    send_error(response, 400, "header Idempotency-Key must be 1 to 200 visible ASCII characters");
    return;
  }
  if (const int depth = json_nesting_depth(request.body); depth > settings_.max_json_depth) {
    send_case_errors(response, {{"", "the body nests arrays and objects " + std::to_string(depth) +
                                         " deep; the limit is " +
                                         std::to_string(settings_.max_json_depth)}});
    return;
  }
  nlohmann::json case_json;
  try {
    case_json = nlohmann::json::parse(request.body);
  } catch (const nlohmann::json::exception& error) {
    // parse_error for bad syntax or UTF-8, out_of_range for a number beyond a double (1e999).
    // The message quotes what the parser last read, which can be most of the body: cut short.
    constexpr std::size_t kLongestMessage = 300;
    std::string message = std::string("the body is not valid JSON: ") + error.what();
    if (message.size() > kLongestMessage) message = message.substr(0, kLongestMessage) + "...";
    send_case_errors(response, {{"", message}});
    return;
  }
  if (!case_json.is_object()) {
    send_case_errors(response, {{"", "a case is a JSON object"}});
    return;
  }
  auto start_from = read_start_from_job(case_json, queue_);
  auto errors = std::move(start_from.errors);
  for (auto& error : runner_.validate(case_json)) errors.push_back(std::move(error));
  if (!errors.empty()) {
    send_case_errors(response, errors, settings_.max_listed_errors);
    return;
  }
  SubmitOutcome submitted;
  try {
    submitted = queue_.submit(case_json, start_from.job, key);
  } catch (const IdempotencyKeyReused& error) {
    send_error(response, 422, error.what());
    return;
  }
  const JobId id = submitted.id;
  if (submitted.created) workers_.wake();
  response.set_header("Location", job_url(id));
  // 200: the key named an earlier submission of this case, whose job this is.
  send_json(response, submitted.created ? 201 : 200, {{"id", id}, {"url", job_url(id)}});
}

void ApiServer::list(const httplib::Request& request, httplib::Response& response) {
  std::optional<JobState> state;
  if (request.has_param("state")) {
    try {
      state = parse_job_state(request.get_param_value("state"));
    } catch (const std::invalid_argument& error) {
      send_error(response, 400, std::string("query parameter state: ") + error.what());
      return;
    }
  }
  const auto limit = integer_parameter(request, response, "limit", kDefaultListLimit, 1,
                                       kMaxListLimit);
  if (!limit) return;
  const auto offset = integer_parameter(request, response, "offset", 0, 0,
                                        std::numeric_limits<int>::max());
  if (!offset) return;
  auto jobs = nlohmann::json::array();
  for (const auto& job : queue_.list(state, *limit, *offset)) jobs.push_back(job_json(job));
  send_json(response, 200,
            {{"jobs", jobs}, {"total", queue_.count(state)}, {"limit", *limit}, {"offset", *offset}});
}

std::optional<JobRecord> ApiServer::find_job(const httplib::Request& request,
                                             httplib::Response& response) {
  const auto id = route_id(request);
  auto job = id ? queue_.find(*id) : std::nullopt;
  if (!job) send_error(response, 404, "no job " + request.matches[1].str());
  return job;
}

std::optional<std::filesystem::path> ApiServer::result_file(const JobRecord& job,
                                                            httplib::Response& response) {
  if (job.state != JobState::succeeded) {
    send_error(response, 409,
               "job " + std::to_string(job.id) + " is " + std::string(to_string(job.state)) +
                   "; its results exist once it succeeded");
    return std::nullopt;
  }
  try {
    if (auto file = results_.existing_result(job.id)) return file;
  } catch (const std::runtime_error& error) {
    send_error(response, 403, error.what());
    return std::nullopt;
  }
  send_error(response, 410,
             "job " + std::to_string(job.id) +
                 " succeeded, but its result file is no longer in the daemon's data folder "
                 "(deleted there); submit the case again to compute it anew");
  return std::nullopt;
}

void ApiServer::status(const httplib::Request& request, httplib::Response& response) {
  if (const auto job = find_job(request, response)) send_json(response, 200, job_json(*job));
}

void ApiServer::result(const httplib::Request& request, httplib::Response& response) {
  const auto job = find_job(request, response);
  if (!job) return;
  const auto file = result_file(*job, response);
  if (!file) return;
  auto stream = std::make_shared<std::ifstream>(*file, std::ios::binary);
  const auto size = std::filesystem::file_size(*file);
  response.set_header("Content-Disposition",
                      "attachment; filename=\"job-" + std::to_string(job->id) + ".h5\"");
  response.set_content_provider(
      size, "application/x-hdf5",
      [stream](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        std::vector<char> buffer(std::min(length, kDownloadChunkBytes));
        stream->seekg(static_cast<std::streamoff>(offset));
        stream->read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
        if (stream->gcount() <= 0) return false;
        return sink.write(buffer.data(), static_cast<std::size_t>(stream->gcount()));
      });
}

void ApiServer::series(const httplib::Request& request, httplib::Response& response) {
  if (!request.has_param("name")) {
    send_error(response, 400, "query parameter name is required (the series to read)");
    return;
  }
  const auto name = request.get_param_value("name");
  send_result_view(request, response,
                   [&](const std::filesystem::path& file) { return series_reader_(file, name); });
}

void ApiServer::cancel(const httplib::Request& request, httplib::Response& response) {
  const auto id = route_id(request);
  const auto outcome = id ? queue_.request_cancel(*id) : CancelOutcome::not_found;
  if (outcome == CancelOutcome::not_found) {
    send_error(response, 404, "no job " + request.matches[1].str());
    return;
  }
  if (outcome == CancelOutcome::cancelling) workers_.interrupt(*id);
  const auto job = queue_.find(*id);
  if (outcome == CancelOutcome::already_finished) {
    send_error(response, 409,
               "job " + std::to_string(*id) + " already " + std::string(to_string(job->state)));
    return;
  }
  send_json(response, outcome == CancelOutcome::cancelled ? 200 : 202, job_json(*job));
}

void ApiServer::health(const httplib::Request&, httplib::Response& response) {
  nlohmann::json jobs = nlohmann::json::object();
  try {
    for (const auto& [state, count] : queue_.count_by_state()) {
      jobs[std::string(to_string(state))] = count;
    }
  } catch (const SqliteError& error) {
    log_event(std::string("health: ") + error.what());
    send_json(response, 503, {{"status", "unhealthy"},
                              {"error", "the job database cannot be read: " + error.sqlite_message()}});
    return;
  }
  send_json(response, 200,
            {{"status", "ok"}, {"workers", workers_.capacity()}, {"jobs", jobs}});
}

void ApiServer::openapi(const httplib::Request&, httplib::Response& response) {
  response.status = 200;
  response.set_content(std::string(openapi_document()), "application/json");
}

}  // namespace liqdem::service
