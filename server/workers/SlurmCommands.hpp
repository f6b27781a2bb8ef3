#pragma once
// The Slurm commands the Slurm executor uses (sbatch, squeue, sacct, scancel), each run with an
// argument vector and a time limit; a failed command is a value carrying the command's message.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace liqdem::service {

using SlurmJobId = std::int64_t;

struct SlurmSettings {
  std::string partition;     // empty: the cluster's default partition
  std::string account;       // empty: the user's default account
  std::string time_limit;    // Slurm's --time (e.g. "2:00:00"); empty: the partition's default
  int cpus_per_job = 1;      // --cpus-per-task, and the run's --threads
  std::filesystem::path liqdem;  // the liqdem executable as the compute nodes see it
  std::chrono::milliseconds poll_interval{2000};
  std::chrono::milliseconds command_timeout{30000};
  int submit_tries = 8;  // sbatch failures of one job (pauses doubling from poll_interval) before it fails
};

// What the executor makes of a Slurm job state.
enum class SlurmPhase {
  active,     // pending, running, requeued, suspended ...: Slurm still owns it
  completed,  // the batch script exited 0
  failed,     // it exited non-zero, ran out of time or memory
  cancelled,  // scancel
  lost,       // node failure, boot failure, preemption: the run was cut off, not wrong
};

SlurmPhase slurm_phase(const std::string& state);

struct SlurmJobState {
  SlurmJobId id = 0;
  std::string name;
  std::string state;  // Slurm's word, e.g. RUNNING, COMPLETED, NODE_FAIL
};

// A command's answer, or why there is none.
template <class T>
struct SlurmReply {
  std::optional<T> value;
  std::string error;  // the command and its message when value is empty
};

struct BatchJob {
  std::string name;
  std::filesystem::path folder;  // working folder, and where stdout/stderr go
  std::filesystem::path script;
};

class SlurmCommands {
 public:
  explicit SlurmCommands(SlurmSettings settings);
  SlurmReply<SlurmJobId> submit(const BatchJob& job) const;
  // The user's jobs Slurm still remembers (squeue --states=all: also those that ended within
  // its MinJobAge), by Slurm job id.
  SlurmReply<std::map<SlurmJobId, SlurmJobState>> list_jobs() const;
  // The accounting's record of jobs squeue no longer shows; an error where accounting is off.
  SlurmReply<std::map<SlurmJobId, SlurmJobState>> accounting(const std::vector<SlurmJobId>& ids) const;
  SlurmReply<bool> cancel(SlurmJobId id) const;
  // sbatch --test-only with the settings: whether Slurm would take a job (partition, account,
  // time limit, CPUs), without submitting one.
  SlurmReply<bool> check_settings() const;
  const SlurmSettings& settings() const { return settings_; }

 private:
  std::vector<std::string> sbatch_options() const;
  SlurmSettings settings_;
  std::string user_;
};

// "12345" or "12345;cluster" (sbatch --parsable); nullopt for anything else.
std::optional<SlurmJobId> parse_sbatch_reply(const std::string& text);
// Lines "id|name|state" (squeue -o %i|%j|%T, sacct -P -o JobIDRaw,JobName,State); array
// elements and steps (ids with _ or .) are skipped, and sacct's "CANCELLED by 0" keeps its first word.
std::map<SlurmJobId, SlurmJobState> parse_job_lines(const std::string& text);

}  // namespace liqdem::service
