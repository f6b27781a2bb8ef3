#pragma once
// liqdemd's settings: command-line flags, each also settable from a JSON file (--config FILE)
// under the flag's name without the dashes; a flag given on the command line wins.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace liqdem::service {

struct DaemonConfig {
  std::string listen = "127.0.0.1";
  int port = 7431;
  std::filesystem::path data_dir = "liqdem-data";
  std::filesystem::path db_file;  // empty: <data_dir>/jobs.sqlite
  int workers = 1;
  int threads_per_job = 0;        // 0: hardware threads / workers
  std::size_t max_body_bytes = 1u << 20;
  std::size_t max_particles = 200000;
  std::size_t max_cells = 2000000;
  int max_attempts = 3;           // crashed runs (not clean shutdowns) before a job is failed
  std::string token;
  std::filesystem::path web_dir;  // the web view's files; empty: found as web_folder() says
  std::filesystem::path script_libraries = "/usr/share/javascript";  // where libjs-* install
  // What runs the jobs: "workers" (threads in this process) or "slurm" (docs/cluster.md).
  std::string executor = "workers";
  std::string slurm_partition;     // empty: the cluster's default
  std::string slurm_account;       // empty: the user's default
  std::string slurm_time;          // sbatch --time; empty: the partition's default
  int slurm_cpus_per_job = 1;
  std::filesystem::path slurm_liqdem;  // empty: liqdem beside liqdemd
  double slurm_poll_seconds = 2.0;
  double slurm_command_timeout = 30.0;  // s, for each sbatch/squeue/sacct/scancel
  int slurm_submit_tries = 8;          // sbatch failures of one job before it is failed
};

// Registers the flags on app; after app.parse(), call finish() to apply --config and check.
class DaemonCommandLine {
 public:
  explicit DaemonCommandLine(CLI::App& app);
  DaemonCommandLine(const DaemonCommandLine&) = delete;  // the flags point into this object
  DaemonCommandLine& operator=(const DaemonCommandLine&) = delete;
  // Throws std::invalid_argument naming the setting (and the file) that is wrong.
  DaemonConfig finish();

 private:
  template <class T>
  CLI::Option* add_setting(const std::string& name, T& target, const std::string& help);
  void apply_config_file();
  CLI::App& app_;
  std::map<std::string, std::function<void(const nlohmann::json&, const std::string&)>>
      assigners_;
  DaemonConfig config_;
  std::filesystem::path config_file_;
};

bool is_loopback_address(const std::string& address);
// Throws std::invalid_argument naming the setting, what it must be and what it was.
void check_daemon_config(const DaemonConfig& config);
std::filesystem::path database_file(const DaemonConfig& config);
int threads_per_job(const DaemonConfig& config);
// slurm_liqdem, or the liqdem executable beside this liqdemd (an installed pair), or the build
// tree's cli/liqdem beside server/liqdemd.
std::filesystem::path slurm_liqdem(const DaemonConfig& config);
// The web view's folder: web_dir if set, else the first holding index.html of
// <executable's folder>/../share/liqdem/web (an installed liqdemd) and the source tree's web/
// (a liqdemd run from its build folder); empty when neither does.
std::filesystem::path web_folder(const DaemonConfig& config);

}  // namespace liqdem::service
