#include "server/DaemonConfig.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace liqdem::service {

namespace {

template <class T>
void assign_from_json(T& target, const nlohmann::json& value, const std::string& where) {
  try {
    if constexpr (std::is_same_v<T, std::filesystem::path>) {
      target = value.get<std::string>();
    } else {
      target = value.get<T>();
    }
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(where + ": expected " +
                                (std::is_arithmetic_v<T> ? "a number" : "a string") + ", got " +
                                value.dump());
  }
}

}  // namespace

template <class T>
CLI::Option* DaemonCommandLine::add_setting(const std::string& name, T& target,
                                            const std::string& help) {
  assigners_[name] = [&target](const nlohmann::json& value, const std::string& where) {
    assign_from_json(target, value, where);
  };
  return app_.add_option("--" + name, target, help);
}

DaemonCommandLine::DaemonCommandLine(CLI::App& app) : app_(app) {
  add_setting("listen", config_.listen,
              "address to listen on; beyond loopback a --token is required")
      ->capture_default_str();
  add_setting("port", config_.port, "TCP port (0 picks a free one)")->capture_default_str();
  add_setting("data", config_.data_dir, "folder for result files")->capture_default_str();
  add_setting("db", config_.db_file, "SQLite job database (default DATA/jobs.sqlite)");
  add_setting("workers", config_.workers, "jobs run at once")->capture_default_str();
  add_setting("threads-per-job", config_.threads_per_job,
              "threads of each run (0: hardware threads / workers)")
      ->capture_default_str();
  add_setting("max-body-bytes", config_.max_body_bytes, "largest accepted request body")
      ->capture_default_str();
  add_setting("max-particles", config_.max_particles, "most particles a case may have")
      ->capture_default_str();
  add_setting("max-cells", config_.max_cells, "most pore-water cells a case may have")
      ->capture_default_str();
  add_setting("max-attempts", config_.max_attempts,
              "runs of a job cut off by a crash or kill (clean shutdowns do not count) after "
              "which it is failed, not rerun")
      ->capture_default_str();
  add_setting("token", config_.token, "bearer token every request must carry")
      ->envname("LIQDEMD_TOKEN");
  add_setting("web", config_.web_dir,
              "folder of the web view's files (default: ../share/liqdem/web beside the "
              "executable, else the source tree's web/)");
  add_setting("script-libraries", config_.script_libraries,
              "folder of Debian's browser libraries (libjs-chart.js, libjs-three)")
      ->capture_default_str();
  add_setting("executor", config_.executor,
              "what runs the jobs: workers (threads here) or slurm (Slurm batch jobs, "
              "docs/cluster.md); with slurm, --workers is how many jobs are in Slurm at once")
      ->capture_default_str();
  add_setting("slurm-partition", config_.slurm_partition, "Slurm partition (default: the cluster's)");
  add_setting("slurm-account", config_.slurm_account, "Slurm account (default: the user's)");
  add_setting("slurm-time", config_.slurm_time,
              "time limit of each batch job, as sbatch --time takes it (default: the partition's)");
  add_setting("slurm-cpus-per-job", config_.slurm_cpus_per_job,
              "CPUs of each batch job, also its run's threads")
      ->capture_default_str();
  add_setting("slurm-liqdem", config_.slurm_liqdem,
              "the liqdem executable as the compute nodes see it (default: beside liqdemd)");
  add_setting("slurm-poll-seconds", config_.slurm_poll_seconds,
              "how often Slurm is asked for the jobs' states")
      ->capture_default_str();
  add_setting("slurm-command-timeout", config_.slurm_command_timeout,
              "seconds a Slurm command may take before it is killed and counted as failed")
      ->capture_default_str();
  add_setting("slurm-submit-tries", config_.slurm_submit_tries,
              "sbatch failures of one job (the pauses between them doubling from the poll "
              "interval up to 5 minutes) after which the job is failed with sbatch's message")
      ->capture_default_str();
  app.add_option("--config", config_file_, "JSON file with any of the settings above")
      ->check(CLI::ExistingFile);
}

void DaemonCommandLine::apply_config_file() {
  std::ifstream in(config_file_);
  nlohmann::json settings;
  try {
    settings = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& error) {
    throw std::invalid_argument("config " + config_file_.string() + ": not JSON: " + error.what());
  }
  if (!settings.is_object()) {
    throw std::invalid_argument("config " + config_file_.string() + ": expected a JSON object");
  }
  for (const auto& [key, value] : settings.items()) {
    const auto where = "config " + config_file_.string() + ": " + key;
    const auto assigner = assigners_.find(key);
    if (assigner == assigners_.end()) throw std::invalid_argument(where + ": unknown setting");
    if (app_.get_option("--" + key)->count() > 0) continue;  // the command line wins
    assigner->second(value, where);
  }
}

DaemonConfig DaemonCommandLine::finish() {
  if (!config_file_.empty()) apply_config_file();
  check_daemon_config(config_);
  return config_;
}

bool is_loopback_address(const std::string& address) {
  if (address == "localhost" || address == "::1") return true;
  in_addr ipv4{};
  return inet_pton(AF_INET, address.c_str(), &ipv4) == 1 && (ntohl(ipv4.s_addr) >> 24) == 127;
}

void check_daemon_config(const DaemonConfig& config) {
  const auto require = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
  };
  require(config.port >= 0 && config.port <= 65535,
          "port must be 0..65535, got " + std::to_string(config.port));
  require(config.executor == "workers" || config.executor == "slurm",
          "executor must be workers or slurm, got " + config.executor);
  // Worker threads are bounded by the machine; batch jobs in Slurm only by the cluster.
  const int most_workers = config.executor == "slurm" ? 100000 : 256;
  require(config.workers >= 1 && config.workers <= most_workers,
          "workers must be 1.." + std::to_string(most_workers) + ", got " +
              std::to_string(config.workers));
  require(config.slurm_cpus_per_job >= 1 && config.slurm_cpus_per_job <= 4096,
          "slurm-cpus-per-job must be 1..4096, got " + std::to_string(config.slurm_cpus_per_job));
  require(config.slurm_poll_seconds >= 0.05 && config.slurm_poll_seconds <= 3600,
          "slurm-poll-seconds must be 0.05..3600, got " + std::to_string(config.slurm_poll_seconds));
  require(config.slurm_command_timeout >= 1 && config.slurm_command_timeout <= 3600,
          "slurm-command-timeout must be 1..3600 s, got " +
              std::to_string(config.slurm_command_timeout));
  require(config.slurm_submit_tries >= 1 && config.slurm_submit_tries <= 100,
          "slurm-submit-tries must be 1..100, got " + std::to_string(config.slurm_submit_tries));
  require(config.threads_per_job >= 0,
          "threads-per-job must be >= 0, got " + std::to_string(config.threads_per_job));
  require(config.max_body_bytes >= 1024,
          "max-body-bytes must be >= 1024, got " + std::to_string(config.max_body_bytes));
  require(config.max_particles >= 1, "max-particles must be >= 1");
  require(config.max_cells >= 1, "max-cells must be >= 1");
  require(config.max_attempts >= 1,
          "max-attempts must be >= 1, got " + std::to_string(config.max_attempts));
  require(!config.data_dir.empty(), "data must name a folder");
  require(config.web_dir.empty() || std::filesystem::is_directory(config.web_dir),
          "web must name a folder, got " + config.web_dir.string());
  require(is_loopback_address(config.listen) || !config.token.empty(),
          "listening on " + config.listen +
              " reaches beyond loopback, so a --token (or LIQDEMD_TOKEN) is required");
}

std::filesystem::path database_file(const DaemonConfig& config) {
  return config.db_file.empty() ? config.data_dir / "jobs.sqlite" : config.db_file;
}

int threads_per_job(const DaemonConfig& config) {
  if (config.threads_per_job > 0) return config.threads_per_job;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, hardware / config.workers);
}

std::filesystem::path slurm_liqdem(const DaemonConfig& config) {
  // Absolute: the batch script runs in its own folder on the node.
  if (!config.slurm_liqdem.empty()) return std::filesystem::absolute(config.slurm_liqdem);
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return "liqdem";
  const auto folder = executable.parent_path();
  for (const auto& candidate : {folder / "liqdem", folder / ".." / "cli" / "liqdem"}) {
    if (std::filesystem::exists(candidate)) return candidate.lexically_normal();
  }
  return folder / "liqdem";
}

std::filesystem::path web_folder(const DaemonConfig& config) {
  if (!config.web_dir.empty()) return config.web_dir;
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  std::vector<std::filesystem::path> candidates;
  if (!error) candidates.push_back(executable.parent_path() / ".." / "share" / "liqdem" / "web");
  candidates.emplace_back(LIQDEM_SOURCE_WEB_DIR);
  for (const auto& folder : candidates) {
    if (std::filesystem::exists(folder / "index.html")) return folder.lexically_normal();
  }
  return {};
}

}  // namespace liqdem::service
