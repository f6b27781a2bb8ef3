#pragma once
// Shared pieces of the service tests: a scratch folder, bounded waiting, JSON over loopback
// HTTP, and a daemon child process (fork + liqdemd_main) that can be killed with SIGKILL.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server/DaemonConfig.hpp"
#include "server/DaemonMain.hpp"
#include "server/queue/Job.hpp"

namespace liqdem::service::testing {

class TemporaryFolder {
 public:
  TemporaryFolder() {
    auto pattern = (std::filesystem::temp_directory_path() / "liqdem-service-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Polls predicate every 10 ms until it holds or timeout passes; returns whether it held.
inline bool wait_until(const std::function<bool()>& predicate,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

inline DaemonConfig loopback_config(const std::filesystem::path& data_dir, int workers) {
  DaemonConfig config;
  config.port = 0;
  config.data_dir = data_dir;
  config.workers = workers;
  config.threads_per_job = 1;
  return config;
}

struct JsonResponse {
  int status = 0;
  nlohmann::json body;
};

inline JsonResponse to_json_response(const httplib::Result& result) {
  if (!result) throw std::runtime_error("HTTP request failed: " + httplib::to_string(result.error()));
  JsonResponse response{result->status, nlohmann::json()};
  if (!result->body.empty()) response.body = nlohmann::json::parse(result->body);
  return response;
}

inline JsonResponse get_json(httplib::Client& client, const std::string& path) {
  return to_json_response(client.Get(path.c_str()));
}

inline JsonResponse post_json(httplib::Client& client, const std::string& path,
                              const nlohmann::json& body) {
  return to_json_response(client.Post(path.c_str(), body.dump(), "application/json"));
}

inline std::int64_t submit_ok(httplib::Client& client, const nlohmann::json& case_json) {
  const auto response = post_json(client, "/v1/jobs", case_json);
  if (response.status != 201) {
    throw std::runtime_error("submit returned " + std::to_string(response.status) + ": " +
                             response.body.dump());
  }
  return response.body.at("id").get<std::int64_t>();
}

inline std::string job_state(httplib::Client& client, std::int64_t id) {
  return get_json(client, "/v1/jobs/" + std::to_string(id)).body.at("state");
}

inline bool is_finished_state(const std::string& state) {
  return is_finished(parse_job_state(state));
}

// liqdemd_main in a forked child. The parent must not have other threads when it forks (the
// child would inherit their locks); the service tests fork before they start any.
class DaemonProcess {
 public:
  DaemonProcess(std::vector<std::string> args, CaseRunnerFactory make_runner) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      dup2(pipe_fds[1], STDOUT_FILENO);
      close(pipe_fds[0]);
      close(pipe_fds[1]);
      args.insert(args.begin(), "liqdemd");
      std::vector<const char*> argv;
      for (const auto& arg : args) argv.push_back(arg.c_str());
      _exit(liqdemd_main(static_cast<int>(argv.size()), argv.data(), make_runner));
    }
    close(pipe_fds[1]);
    stdout_fd_ = pipe_fds[0];
    port_ = read_port();
  }
  ~DaemonProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(stdout_fd_);
  }
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;

  int port() const { return port_; }
  void signal(int number) { ::kill(pid_, number); }
  // Waits (bounded) for the child to exit; returns its wait status.
  int wait_exit(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    int status = 0;
    const bool exited = wait_until(
        [&] { return waitpid(pid_, &status, WNOHANG) == pid_; }, timeout);
    if (!exited) throw std::runtime_error("the daemon process did not exit in time");
    pid_ = -1;
    return status;
  }

 private:
  int read_port() {
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (line.find('\n') == std::string::npos) {
      pollfd ready{stdout_fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || poll(&ready, 1, static_cast<int>(left.count())) <= 0) {
        throw std::runtime_error("the daemon process printed no listening line in 10 s");
      }
      char buffer[256];
      const auto got = read(stdout_fd_, buffer, sizeof buffer);
      if (got <= 0) throw std::runtime_error("the daemon process exited before listening");
      line.append(buffer, static_cast<std::size_t>(got));
    }
    const auto colon = line.rfind(':', line.find('\n'));
    return std::stoi(line.substr(colon + 1));
  }

  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  int port_ = 0;
};

}  // namespace liqdem::service::testing
