// Service benchmark (a program, not a test): a liqdemd process with a runner that does no
// simulation, one process submitting N tiny jobs over loopback as fast as it can, and a second
// process polling a job's status at a steady rate meanwhile. Prints submissions per second,
// the status latency percentiles and the error count.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <httplib.h>

#include "server/DaemonMain.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using liqdem::service::CaseRunner;

// Tiny jobs: accept any case, write a few bytes as the result.
class InstantCaseRunner final : public CaseRunner {
 public:
  std::vector<liqdem::CaseError> validate(const nlohmann::json&) override { return {}; }
  liqdem::RunSummary run(const nlohmann::json&, const liqdem::RunOptions& options) override {
    std::ofstream(options.result_file) << "tiny";
    return {};
  }
};

struct Daemon {
  pid_t pid = -1;
  int port = 0;
};

Daemon spawn_daemon(const std::filesystem::path& data, int workers) {
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    const std::string data_arg = data.string(), workers_arg = std::to_string(workers);
    const char* argv[] = {"liqdemd", "--port", "0", "--data", data_arg.c_str(), "--workers",
                          workers_arg.c_str()};
    _exit(liqdem::service::liqdemd_main(7, argv, [](const liqdem::service::DaemonConfig&) {
      return std::make_unique<InstantCaseRunner>();
    }));
  }
  close(out[1]);
  std::string line;
  char buffer[256];
  pollfd ready{out[0], POLLIN, 0};
  while (line.find('\n') == std::string::npos) {
    if (poll(&ready, 1, 10000) <= 0) throw std::runtime_error("liqdemd did not start in 10 s");
    const auto got = read(out[0], buffer, sizeof buffer);
    if (got <= 0) throw std::runtime_error("liqdemd exited before listening");
    line.append(buffer, static_cast<std::size_t>(got));
  }
  close(out[0]);
  return {pid, std::stoi(line.substr(line.rfind(':', line.find('\n')) + 1))};
}

struct PollReport {
  std::size_t polls = 0;
  std::size_t errors = 0;
  double p50_ms = 0;
  double p99_ms = 0;
};

// Polls GET /v1/jobs/1 at rate_hz until a byte arrives on stop_fd; returns the report on
// report_fd as "polls errors p50 p99".
[[noreturn]] void poll_status(int port, double rate_hz, int stop_fd, int report_fd) {
  httplib::Client client("127.0.0.1", port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  std::vector<double> latencies_ms;
  std::size_t errors = 0;
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = Clock::now();
  for (std::size_t i = 0;; ++i) {
    const auto due = start + std::chrono::duration_cast<Clock::duration>(period * static_cast<double>(i));
    std::this_thread::sleep_until(due);
    pollfd stop{stop_fd, POLLIN, 0};
    if (poll(&stop, 1, 0) > 0) break;
    const auto sent = Clock::now();
    const auto result = client.Get("/v1/jobs/1");
    latencies_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - sent).count());
    if (!result || result->status != 200) ++errors;
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  const auto at = [&](double q) {
    return latencies_ms.empty() ? 0.0 : latencies_ms[static_cast<std::size_t>(q * (latencies_ms.size() - 1))];
  };
  const auto text = std::to_string(latencies_ms.size()) + " " + std::to_string(errors) + " " +
                    std::to_string(at(0.5)) + " " + std::to_string(at(0.99)) + "\n";
  const auto written = write(report_fd, text.data(), text.size());
  _exit(written == static_cast<ssize_t>(text.size()) ? 0 : 1);
}

}  // namespace

int main(int argc, char** argv) {
  int jobs = 500;
  int workers = 2;
  double rate_hz = 200;
  CLI::App app("liqdem service benchmark: submissions/s and status latency over loopback");
  app.add_option("--jobs", jobs, "jobs to submit")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--workers", workers, "daemon workers")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_option("--poll-rate", rate_hz, "status polls per second")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto folder = (std::filesystem::temp_directory_path() / "liqdem-service-bench-XXXXXX").string();
  if (!mkdtemp(folder.data())) throw std::runtime_error("mkdtemp failed");
  const auto daemon = spawn_daemon(std::filesystem::path(folder) / "data", workers);

  httplib::Client client("127.0.0.1", daemon.port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  const std::string tiny_case = R"({"name": "tiny"})";
  std::size_t submit_errors = 0;
  const auto submit = [&] {
    const auto result = client.Post("/v1/jobs", tiny_case, "application/json");
    if (!result || result->status != 201) ++submit_errors;
  };
  submit();  // job 1 exists before the poller starts

  int stop_pipe[2], report_pipe[2];
  if (pipe(stop_pipe) != 0 || pipe(report_pipe) != 0) throw std::runtime_error("pipe failed");
  const pid_t poller = fork();
  if (poller == 0) poll_status(daemon.port, rate_hz, stop_pipe[0], report_pipe[1]);

  const auto started = Clock::now();
  for (int i = 1; i < jobs; ++i) submit();
  const double submit_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  const auto stop_byte = write(stop_pipe[1], "x", 1);
  char report[128] = {};
  const auto got = stop_byte == 1 ? read(report_pipe[0], report, sizeof report - 1) : -1;
  waitpid(poller, nullptr, 0);

  // Bounded wait for the workers to drain the queue.
  double drained_seconds = -1;
  for (int i = 0; i < 6000; ++i) {
    const auto health = client.Get("/v1/health");
    if (health && health->status == 200 &&
        nlohmann::json::parse(health->body).at("jobs").at("succeeded") == jobs) {
      drained_seconds = std::chrono::duration<double>(Clock::now() - started).count();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(daemon.pid, SIGTERM);
  waitpid(daemon.pid, nullptr, 0);
  std::filesystem::remove_all(folder);

  std::size_t polls = 0, poll_errors = 0;
  double p50 = 0, p99 = 0;
  if (got <= 0 || std::sscanf(report, "%zu %zu %lf %lf", &polls, &poll_errors, &p50, &p99) != 4) {
    std::cerr << "service_bench: the poller reported nothing\n";
    return 1;
  }
  std::printf("submitted %d tiny jobs in %.3f s: %.0f submissions/s (%d workers, %zu errors)\n",
              jobs, submit_seconds, (jobs - 1) / submit_seconds, workers, submit_errors);
  std::printf("status polls from a second process: %zu at %.0f/s, p50 %.3f ms, p99 %.3f ms, %zu errors\n",
              polls, rate_hz, p50, p99, poll_errors);
  if (drained_seconds < 0) {
    std::printf("the queue did not drain within 60 s\n");
    return 1;
  }
  std::printf("all %d jobs succeeded %.3f s after the submissions began\n", jobs, drained_seconds);
  return submit_errors + poll_errors == 0 ? 0 : 1;
}
