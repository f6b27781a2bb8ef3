// The web view: its files at / and /web/, Debian's browser libraries at /lib/, and the API
// routes that read a result for it (also while the job runs).
#include <charconv>
#include <fstream>
#include <stdexcept>

#include "server/http/ApiServer.hpp"
#include "server/http/JsonResponses.hpp"

namespace liqdem::service {

void ApiServer::install_web_routes() {
  add_route("GET", "/v1/jobs/{id}/contents", bound(&ApiServer::contents));
  add_route("GET", "/v1/jobs/{id}/particles", bound(&ApiServer::particles));
  // The files hold no job data, so they are served without the token; the page asks for it
  // and sends it with every API request.
  server_.Get("/", bound(&ApiServer::web_page));
  if (!settings_.web_dir.empty() && !server_.set_mount_point("/web", settings_.web_dir.string())) {
    throw std::runtime_error("web folder " + settings_.web_dir.string() + " is not a folder");
  }
  // A missing library folder is not an error: the page says which package to install.
  if (!settings_.script_libraries.empty()) {
    server_.set_mount_point("/lib", settings_.script_libraries.string());
  }
}

void ApiServer::web_page(const httplib::Request&, httplib::Response& response) {
  std::ifstream page(settings_.web_dir / "index.html", std::ios::binary);
  if (settings_.web_dir.empty() || !page) {
    send_error(response, 404,
               "this liqdemd has no web view: no index.html in the web folder '" +
                   settings_.web_dir.string() + "' (start it with --web DIR)");
    return;
  }
  response.set_content(std::string(std::istreambuf_iterator<char>(page), {}),
                       "text/html; charset=utf-8");
}

std::optional<std::filesystem::path> ApiServer::readable_result(const JobRecord& job,
                                                                httplib::Response& response) {
  if (job.state != JobState::running) return result_file(job, response);
  auto file = results_.running_file(job.id);
  if (std::filesystem::exists(file)) return file;
  // The run may have ended since the job was looked up: its file is published before the job's
  // state says succeeded, so for a moment a running job's result is already the finished one.
  try {
    if (auto finished = results_.existing_result(job.id)) return finished;
  } catch (const std::runtime_error& error) {
    send_error(response, 403, error.what());
    return std::nullopt;
  }
  send_error(response, 409,
             "job " + std::to_string(job.id) + " is running and has not written its result yet");
  return std::nullopt;
}

void ApiServer::send_result_view(
    const httplib::Request& request, httplib::Response& response,
    const std::function<nlohmann::json(const std::filesystem::path&)>& read) {
  auto job = find_job(request, response);
  if (!job) return;
  for (bool first_try = true;; first_try = false) {
    const auto file = readable_result(*job, response);
    if (!file) return;
    try {
      send_json(response, 200, read(*file));
      return;
    } catch (const std::invalid_argument& error) {
      send_error(response, 404, error.what());
      return;
    } catch (const std::out_of_range& error) {
      send_error(response, 404, error.what());
      return;
    } catch (const std::exception&) {
      // The run may have finished between the look-up and the read, moving its file.
      if (job->state != JobState::running || !first_try) throw;
      job = queue_.find(job->id);
      if (!job || job->state == JobState::running) throw;
    }
  }
}

// The case always; the records and diagnostics once the run has a file.
void ApiServer::contents(const httplib::Request& request, httplib::Response& response) {
  const auto job = find_job(request, response);
  if (!job) return;
  const auto case_json = queue_.case_of(job->id).value_or(nlohmann::json());
  // A running job's file is the one it writes or, for a moment as it ends, the one it published.
  const auto running_file_exists = [&] {
    if (std::filesystem::exists(results_.running_file(job->id))) return true;
    try {
      return results_.existing_result(job->id).has_value();
    } catch (const std::runtime_error&) {
      return true;  // readable_result answers with the refusal
    }
  };
  const bool has_file = job->state == JobState::succeeded ||
                        (job->state == JobState::running && running_file_exists());
  if (!has_file) {
    send_json(response, 200,
              {{"case", case_json},
               {"series", nlohmann::json::array()},
               {"cell_series", nlohmann::json::array()},
               {"snapshots", nlohmann::json::array()},
               {"diagnostics", nlohmann::json::object()}});
    return;
  }
  send_result_view(request, response, [&](const std::filesystem::path& file) {
    auto body = view_readers_.contents(file);
    body["case"] = case_json;
    return body;
  });
}

void ApiServer::particles(const httplib::Request& request, httplib::Response& response) {
  std::optional<std::size_t> snapshot;
  if (request.has_param("snapshot")) {
    const auto text = request.get_param_value("snapshot");
    std::size_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size()) {
      send_error(response, 400,
                 "query parameter snapshot=" + text + " must be a snapshot number (0, 1, ...)");
      return;
    }
    snapshot = value;
  }
  send_result_view(request, response, [&](const std::filesystem::path& file) {
    return view_readers_.particles(file, snapshot);
  });
}

}  // namespace liqdem::service
