#include "server/Daemon.hpp"

#include <chrono>

#include "server/EventLog.hpp"
#include "server/workers/SlurmExecutor.hpp"
#include "server/workers/WorkerPool.hpp"

namespace liqdem::service {

namespace {

DaemonConfig checked(const DaemonConfig& config) {
  check_daemon_config(config);
  return config;
}

ApiSettings api_settings(const DaemonConfig& config) {
  ApiSettings settings;
  settings.max_body_bytes = config.max_body_bytes;
  settings.token = config.token;
  settings.web_dir = web_folder(config);
  settings.script_libraries = config.script_libraries;
  settings.checks.loopback_hosts_only = is_loopback_address(config.listen);
  return settings;
}

std::filesystem::path created_folder(const std::filesystem::path& folder) {
  std::filesystem::create_directories(folder);
  return folder;
}

std::unique_ptr<JobExecutor> make_executor(const DaemonConfig& config, JobQueue& queue,
                                           CaseRunner& runner, const ResultFolder& results) {
  if (config.executor == "slurm") {
    SlurmSettings settings;
    settings.partition = config.slurm_partition;
    settings.account = config.slurm_account;
    settings.time_limit = config.slurm_time;
    settings.cpus_per_job = config.slurm_cpus_per_job;
    settings.liqdem = slurm_liqdem(config);
    const auto milliseconds = [](double seconds) {
      return std::chrono::milliseconds(static_cast<long long>(seconds * 1000));
    };
    settings.poll_interval = milliseconds(config.slurm_poll_seconds);
    settings.command_timeout = milliseconds(config.slurm_command_timeout);
    settings.submit_tries = config.slurm_submit_tries;
    return std::make_unique<SlurmExecutor>(queue, results, config.data_dir, settings, config.workers);
  }
  return std::make_unique<WorkerPool>(queue, runner, results,
                                      WorkerSettings{config.workers, threads_per_job(config)});
}

}  // namespace

Daemon::Daemon(const DaemonConfig& config, CaseRunner& runner, SeriesReader series_reader,
               ResultViewReaders view_readers, DiagnosticsReader diagnostics_reader)
    : config_(checked(config)),
      data_dir_(created_folder(config_.data_dir)),
      data_lock_(data_dir_ / "liqdemd.lock", "data folder " + data_dir_.string()),
      // The database file itself is locked (its inode, whatever path or link names it), so no
      // second daemon can reach the same queue through another name.
      db_lock_(database_file(config_), "job database " + database_file(config_).string()),
      queue_(database_file(config_)),
      results_(data_dir_),
      executor_(make_executor(config_, queue_, runner, results_)),
      api_(queue_, *executor_, results_, runner, std::move(series_reader),
           api_settings(config_), std::move(view_readers)),
      sweeps_(database_file(config_)),
      sweep_routes_(api_, queue_, sweeps_, *executor_, results_, runner, std::move(diagnostics_reader)) {
  if (const auto recovered = executor_->recover(config_.max_attempts); !recovered.empty()) {
    log_event(recovered);
  }
  port_ = api_.bind(config_.listen, config_.port);
  executor_->start();
  http_thread_ = std::thread([this] { api_.serve(); });
  // Until listen_after_bind has started, stop() could be lost; the constructor returns only
  // once requests are being served.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!api_.is_running()) {
    if (std::chrono::steady_clock::now() > deadline) {
      stop();
      throw std::runtime_error("the HTTP server did not start within 5 s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto web = web_folder(config_);
  log_event(web.empty() ? "no web view: no web folder found (--web DIR)"
                        : "web view at / from " + web.string());
  log_event("listening on " + config_.listen + ":" + std::to_string(port_) + " with " +
            (config_.executor == "slurm"
                 ? "the Slurm executor (up to " + std::to_string(config_.workers) + " jobs in Slurm)"
                 : std::to_string(config_.workers) + " workers"));
}

Daemon::~Daemon() { stop(); }

void Daemon::stop() {
  if (stopped_) return;
  stopped_ = true;
  api_.stop();
  http_thread_.join();
  executor_->stop();
  log_event("stopped");
}

}  // namespace liqdem::service
